#include "picking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/render/scene_builder.hpp"

namespace prehensile::gui {

namespace {

constexpr int kGrid = 48;  // parameter grid per patch for the first guess

// Newton on F(t, g) = o + t d - s(g) = 0, from a grid hit. Returns false when it does not
// converge inside the domain (a grazing ray).
bool refineHit(const ParametricSurface& object, int patch, const Ray& ray, double& t,
               Eigen::Vector2d& g) {
  const ParameterBox box = object.domain(patch);
  const double size = std::max(object.boundingRadius(), 1e-300);
  for (int it = 0; it < 30; ++it) {
    const SurfacePoint sp = object.evaluate(patch, g);
    const Eigen::Vector3d F = ray.origin + t * ray.direction - sp.p;
    if (F.norm() < 1e-12 * size) return true;
    Eigen::Matrix3d J;
    J.col(0) = ray.direction;
    J.col(1) = -sp.dp.col(0);
    J.col(2) = -sp.dp.col(1);
    const Eigen::Vector3d step = J.colPivHouseholderQr().solve(-F);
    if (!step.allFinite()) return false;
    t += step[0];
    g += step.tail<2>();
    g = g.cwiseMax(box.lower).cwiseMin(box.upper);
  }
  const SurfacePoint sp = object.evaluate(patch, g);
  return (ray.origin + t * ray.direction - sp.p).norm() < 1e-6 * size;
}

std::optional<SurfaceHit> pickMesh(const MeshSurface& mesh, const Ray& ray) {
  const Mesh& m = mesh.field()->mesh();
  const auto hit = intersectTriangles(ray, m.vertices, m.triangles);
  if (!hit) return std::nullopt;
  SurfaceHit out;
  out.t = hit->t;
  out.point = ray.origin + hit->t * ray.direction;
  out.normal = mesh.field()->faceNormal(hit->triangle);
  return out;
}

std::optional<SurfaceHit> pickPlanar(const ParametricSurface& object, const Ray& ray) {
  if (std::abs(ray.direction.z()) < 1e-9) return std::nullopt;
  const double t = -ray.origin.z() / ray.direction.z();
  if (t <= 0.0) return std::nullopt;
  const Eigen::Vector3d x = ray.origin + t * ray.direction;
  std::optional<SurfaceHit> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int patch = 0; patch < object.patchCount(); ++patch) {
    const ParameterBox box = object.domain(patch);
    const int n = 720;
    double g_best = box.lower[0];
    double d_best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i) {
      const double g = box.lower[0] + (box.upper[0] - box.lower[0]) * i / n;
      const double d = (object.evaluate(patch, Eigen::Vector2d(g, 0)).p - x).norm();
      if (d < d_best) {
        d_best = d;
        g_best = g;
      }
    }
    // Golden-section refinement between the neighbouring samples.
    const double h = (box.upper[0] - box.lower[0]) / n;
    double lo = std::max(box.lower[0], g_best - h), hi = std::min(box.upper[0], g_best + h);
    const auto dist = [&](double g) {
      return (object.evaluate(patch, Eigen::Vector2d(g, 0)).p - x).norm();
    };
    for (int it = 0; it < 40; ++it) {
      const double a = hi - 0.618 * (hi - lo), b = lo + 0.618 * (hi - lo);
      (dist(a) < dist(b) ? hi : lo) = dist(a) < dist(b) ? b : a;
    }
    const double g = 0.5 * (lo + hi);
    const double d = dist(g);
    if (d < best_distance) {
      best_distance = d;
      const SurfacePoint sp = object.evaluate(patch, Eigen::Vector2d(g, 0));
      best = SurfaceHit{sp.p, sp.n, t, patch, Eigen::Vector2d(g, 0)};
    }
  }
  if (!best || best_distance > 0.15 * object.boundingRadius()) return std::nullopt;
  return best;
}

}  // namespace

std::optional<SurfaceHit> pickSurface(const ParametricSurface& object, const Ray& ray) {
  if (const auto* mesh = dynamic_cast<const MeshSurface*>(&object)) return pickMesh(*mesh, ray);
  if (object.planar() || object.parameterCount() == 1) return pickPlanar(object, ray);
  std::optional<SurfaceHit> best;
  for (int patch = 0; patch < object.patchCount(); ++patch) {
    const ParameterBox box = object.domain(patch);
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector2d> params;
    points.reserve((kGrid + 1) * (kGrid + 1));
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; j <= kGrid; ++j) {
        const Eigen::Vector2d g(box.lower[0] + (box.upper[0] - box.lower[0]) * i / kGrid,
                                box.lower[1] + (box.upper[1] - box.lower[1]) * j / kGrid);
        points.push_back(object.evaluate(patch, g).p);
        params.push_back(g);
      }
    }
    std::vector<Eigen::Vector3i> triangles;
    for (int i = 0; i < kGrid; ++i) {
      for (int j = 0; j < kGrid; ++j) {
        const int a = i * (kGrid + 1) + j, b = a + kGrid + 1;
        triangles.emplace_back(a, b, a + 1);
        triangles.emplace_back(a + 1, b, b + 1);
      }
    }
    const auto hit = intersectTriangles(ray, points, triangles);
    if (!hit || (best && hit->t >= best->t)) continue;
    const Eigen::Vector3i& tri = triangles[static_cast<std::size_t>(hit->triangle)];
    const Eigen::Vector2d& w = hit->barycentric;
    Eigen::Vector2d g = (1.0 - w.x() - w.y()) * params[static_cast<std::size_t>(tri[0])] +
                        w.x() * params[static_cast<std::size_t>(tri[1])] +
                        w.y() * params[static_cast<std::size_t>(tri[2])];
    double t = hit->t;
    if (!refineHit(object, patch, ray, t, g)) {
      // Keep the grid hit: the facet is within the tessellation error of the surface.
      t = hit->t;
    }
    const SurfacePoint sp = object.evaluate(patch, g);
    best = SurfaceHit{sp.p, sp.n, t, patch, g};
  }
  return best;
}

std::optional<LinkHit> pickLink(const render::Scene& scene, const Ray& ray) {
  std::optional<LinkHit> best;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  for (const render::MeshInstance& instance : scene.instances) {
    if (instance.link < 0 || instance.mesh < 0 ||
        instance.mesh >= static_cast<int>(scene.meshes.size()))
      continue;
    const render::Mesh& mesh = scene.meshes[static_cast<std::size_t>(instance.mesh)];
    vertices.clear();
    triangles.clear();
    for (const Eigen::Vector3f& p : mesh.positions)
      vertices.push_back(instance.X_WM * p.cast<double>());
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
      triangles.emplace_back(int(mesh.indices[i]), int(mesh.indices[i + 1]),
                             int(mesh.indices[i + 2]));
    const auto hit = intersectTriangles(ray, vertices, triangles);
    if (hit && (!best || hit->t < best->t)) best = LinkHit{instance.link, hit->t};
  }
  return best;
}

ParameterBox regionAround(const ParametricSurface& object, int patch, const Eigen::Vector2d& gamma,
                          double radius) {
  const ParameterBox domain = object.domain(patch);
  const SurfacePoint sp = object.evaluate(patch, gamma);
  ParameterBox box = domain;
  for (int i = 0; i < object.parameterCount(); ++i) {
    const double speed = sp.dp.col(i).norm();
    // A pole (|ds/dg| = 0) constrains nothing along that parameter: keep its whole range.
    const double half = speed > 1e-12 ? radius / speed : domain.upper[i] - domain.lower[i];
    box.lower[i] = std::max(domain.lower[i], gamma[i] - half);
    box.upper[i] = std::min(domain.upper[i], gamma[i] + half);
  }
  return box;
}

bool isWholePatch(const ParametricSurface& object, int patch, const ParameterBox& box) {
  const ParameterBox domain = object.domain(patch);
  for (int i = 0; i < object.parameterCount(); ++i) {
    if (std::abs(box.lower[i] - domain.lower[i]) > 1e-9 ||
        std::abs(box.upper[i] - domain.upper[i]) > 1e-9)
      return false;
  }
  return true;
}

void addMeshPatchRegions(render::Scene& scene, const GraspProblem& problem, float alpha) {
  const auto* mesh = dynamic_cast<const MeshSurface*>(problem.object.get());
  if (!mesh || !problem.hand) return;
  const double lift = 0.006 * mesh->boundingRadius();
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSpec& spec = problem.contacts[c];
    if (spec.patch < 0 || spec.patch >= mesh->patchCount()) continue;
    if (!isWholePatch(*mesh, spec.patch, spec.region)) continue;  // drawn by the scene builder
    const ParameterBox box = spec.region;
    render::Mesh sheet;
    const int n = 32;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Eigen::Vector2d g(box.lower(0) + (box.upper(0) - box.lower(0)) * i / n,
                                box.lower(1) + (box.upper(1) - box.lower(1)) * j / n);
        const SurfacePoint sp = mesh->evaluate(spec.patch, g);
        sheet.positions.push_back((sp.p + lift * sp.n).cast<float>());
        sheet.normals.push_back(sp.n.cast<float>());
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const auto a = static_cast<std::uint32_t>(i * (n + 1) + j), b = a + n + 1;
        sheet.indices.insert(sheet.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        sheet.indices.insert(sheet.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
      }
    }
    render::MeshInstance instance;
    instance.mesh = scene.addMesh(std::move(sheet));
    instance.color = render::regionColor(static_cast<int>(c));
    instance.color.a = alpha;
    const bool named = spec.site >= 0
                           ? spec.site < static_cast<int>(problem.hand->sites.size())
                           : spec.finger >= 0 && spec.finger < problem.hand->fingerCount();
    const std::string name = named ? contactName(*problem.hand, spec) : std::to_string(c);
    instance.group = "region " + name;
    scene.instances.push_back(instance);
    scene.legend.push_back({"region " + name, instance.color});
  }
}

}  // namespace prehensile::gui
