#include "prehensile/render/scene_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/object/mesh.hpp"
#include "prehensile/render/primitives.hpp"
#include "prehensile/render/view_choice.hpp"

namespace prehensile::render {

namespace {

// Radius of the contact markers, times the object's bounding radius.
constexpr double kContactMarkerRadius = 0.035;

constexpr std::array<std::string_view, 3> kConfigurationNames = {"touching", "grasping",
                                                                 "reference"};

// Scene meshes of one hand's link shapes, made once and placed per configuration.
struct HandGeometry {
  struct Part {
    int link = -1;
    int mesh = -1;
    Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  };
  std::vector<Part> parts;
  int skipped_meshes = 0;
};

/// A link's mesh file, scale applied, shaded flat (three vertices a triangle); empty when
/// the file cannot be read (the loader already refused unreadable collision meshes).
Mesh fileMesh(const LinkShape& shape) {
  Mesh out;
  prehensile::Mesh m;
  try {
    m = loadMesh(shape.mesh_path);
  } catch (const std::exception&) {
    return out;
  }
  out.positions.reserve(3 * m.triangles.size());
  out.normals.reserve(3 * m.triangles.size());
  out.indices.reserve(3 * m.triangles.size());
  for (const Eigen::Vector3i& t : m.triangles) {
    std::array<Eigen::Vector3f, 3> p;
    for (int k = 0; k < 3; ++k)
      p[static_cast<std::size_t>(k)] =
          m.vertices[static_cast<std::size_t>(t[k])].cwiseProduct(shape.mesh_scale).cast<float>();
    Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]);
    if (n.norm() > 0) n.normalize();
    for (const Eigen::Vector3f& q : p) {
      out.indices.push_back(static_cast<std::uint32_t>(out.positions.size()));
      out.positions.push_back(q);
      out.normals.push_back(n);
    }
  }
  return out;
}

bool drawable(const LinkShape& shape) {
  return shape.kind != LinkShape::Kind::kMesh || !shape.mesh_path.empty();
}

Mesh shapeMesh(const LinkShape& shape, int segments) {
  switch (shape.kind) {
    case LinkShape::Kind::kBox:
      return makeBox(shape.size);
    case LinkShape::Kind::kCylinder:
      return makeCylinder(shape.size[0], shape.size[1], segments);
    case LinkShape::Kind::kSphere:
      return makeSphere(shape.size[0], segments);
    case LinkShape::Kind::kCapsule:
      return makeCapsule(shape.size[0], shape.size[1], segments);
    case LinkShape::Kind::kMesh:
      return fileMesh(shape);
  }
  return {};
}

HandGeometry makeHandGeometry(Scene& scene, const HandModel& hand, int segments) {
  HandGeometry geometry;
  for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
    const Link& link = hand.links[l];
    // Visuals when the link has any we can draw; otherwise its collision shapes.
    const bool use_visuals = std::any_of(link.visuals.begin(), link.visuals.end(), drawable);
    const auto& shapes = use_visuals ? link.visuals : link.collisions;
    for (const LinkShape& shape : shapes) {
      Mesh mesh = drawable(shape) ? shapeMesh(shape, segments) : Mesh{};
      if (mesh.positions.empty()) {
        ++geometry.skipped_meshes;
        continue;
      }
      geometry.parts.push_back({l, scene.addMesh(std::move(mesh)), shape.X_LS});
    }
  }
  return geometry;
}

// Link poses in the world at dof values q.
std::vector<Eigen::Isometry3d> linkPoses(const HandModel& hand, const Eigen::Isometry3d& X_WP,
                                         const Eigen::VectorXd& q, const std::string& group) {
  if (q.size() != hand.dofCount()) {
    throw std::invalid_argument("hand configuration '" + group + "' has " +
                                std::to_string(q.size()) + " values, the hand " + hand.name +
                                " has " + std::to_string(hand.dofCount()) + " dofs");
  }
  HandState state(hand);
  forwardKinematics(hand, q, state);
  std::vector<Eigen::Isometry3d> X_WL;
  X_WL.reserve(state.X_PL.size());
  for (const auto& X_PL : state.X_PL) X_WL.push_back(X_WP * X_PL);
  return X_WL;
}

// `skip[l]`: link l is already drawn at this very pose by an earlier configuration.
// `shrink[l]` (empty: 1 for all): link l's shapes drawn that much smaller about their own
// centres.
void placeHand(Scene& scene, const HandGeometry& geometry,
               const std::vector<Eigen::Isometry3d>& X_WL, const std::vector<bool>& skip,
               const Color& color, const std::string& group, const std::vector<double>& shrink = {},
               std::vector<int>* palm_instances = nullptr) {
  for (const auto& part : geometry.parts) {
    if (!skip.empty() && skip[part.link]) continue;
    if (palm_instances && part.link == 0) {
      palm_instances->push_back(static_cast<int>(scene.instances.size()));
    }
    MeshInstance instance;
    instance.mesh = part.mesh;
    instance.X_WM = (X_WL[part.link] * part.X_LS).matrix();
    const double k = shrink.empty() ? 1.0 : shrink[part.link];
    if (k != 1.0) {
      Bounds box;
      for (const Eigen::Vector3f& p : scene.meshes[part.mesh].positions)
        box.extend(p.cast<double>());
      if (!box.empty()) {
        const Eigen::Vector3d c = box.center();
        instance.X_WM =
            instance.X_WM * Eigen::Translation3d(c) * Eigen::Scaling(k) * Eigen::Translation3d(-c);
      }
    }
    instance.color = color;
    instance.group = group;
    instance.link = part.link;
    scene.instances.push_back(std::move(instance));
  }
}

// 1, 2 or 5 times a power of ten, close to `raw`.
double roundSpacing(double raw) {
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double step : {1.0, 2.0, 5.0}) {
    if (raw <= step * decade * 1.5) return step * decade;
  }
  return 10.0 * decade;
}

}  // namespace

std::string_view toString(HandConfiguration configuration) {
  return kConfigurationNames[static_cast<int>(configuration)];
}

HandConfiguration parseHandConfiguration(std::string_view name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kConfigurationNames[i]) return static_cast<HandConfiguration>(i);
  }
  throw std::invalid_argument("unknown hand configuration '" + std::string(name) +
                              "' (known: touching, grasping, reference)");
}

Color configurationColor(HandConfiguration configuration) {
  switch (configuration) {
    case HandConfiguration::kTouching:
      return {0.13f, 0.13f, 0.14f, 1.0f};
    case HandConfiguration::kGrasping:
      return {0.16f, 0.66f, 0.26f, 1.0f};
    case HandConfiguration::kReference:
      return {0.18f, 0.38f, 0.88f, 1.0f};
  }
  return {};
}

int addHand(Scene& scene, const HandModel& hand, const Eigen::Isometry3d& X_WP,
            const Eigen::VectorXd& q, const Color& color, const std::string& group,
            int shape_segments) {
  const HandGeometry geometry = makeHandGeometry(scene, hand, shape_segments);
  placeHand(scene, geometry, linkPoses(hand, X_WP, q, group), {}, color, group);
  return geometry.skipped_meshes;
}

LineSet makeGroundGrid(const Bounds& bounds, double z, const Color& color) {
  LineSet grid;
  grid.color = color;
  grid.affects_framing = false;
  if (bounds.empty()) return grid;
  const Eigen::Vector3d c = bounds.center();
  const double half = 0.65 * std::max({bounds.upper.x() - bounds.lower.x(),
                                       bounds.upper.y() - bounds.lower.y(), 1e-9});
  const double spacing = roundSpacing(2.0 * half / 10.0);
  // Lines on multiples of the spacing, so the grid reads as world coordinates.
  const double x0 = std::floor((c.x() - half) / spacing) * spacing;
  const double x1 = std::ceil((c.x() + half) / spacing) * spacing;
  const double y0 = std::floor((c.y() - half) / spacing) * spacing;
  const double y1 = std::ceil((c.y() + half) / spacing) * spacing;
  for (double x = x0; x <= x1 + 1e-9 * spacing; x += spacing) {
    grid.points.emplace_back(x, y0, z);
    grid.points.emplace_back(x, y1, z);
  }
  for (double y = y0; y <= y1 + 1e-9 * spacing; y += spacing) {
    grid.points.emplace_back(x0, y, z);
    grid.points.emplace_back(x1, y, z);
  }
  return grid;
}

namespace {

/// Where the palm is, for the grasp view: the centre of its shapes, or its frame's origin.
Eigen::Vector3d palmCentre(const HandModel& hand, const Eigen::Isometry3d& X_WP) {
  if (hand.links.empty()) return X_WP.translation();
  const Link& palm = hand.links.front();
  const auto& shapes = palm.visuals.empty() ? palm.collisions : palm.visuals;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const LinkShape& shape : shapes) sum += shape.X_LS.translation();
  return X_WP * (shapes.empty() ? sum : Eigen::Vector3d(sum / double(shapes.size())));
}

/// What the hand holds: the centre of the contact points, or the world origin, where the
/// object is.
Eigen::Vector3d graspCentre(const GraspSolution& solution) {
  if (solution.contacts.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& contact : solution.contacts) sum += contact.point;
  return sum / double(solution.contacts.size());
}

/// The centre of a link's shapes in its own frame (its origin when it has none).
Eigen::Vector3d linkShapeCentre(const Link& link) {
  const auto& shapes = link.visuals.empty() ? link.collisions : link.visuals;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const LinkShape& shape : shapes) sum += shape.X_LS.translation();
  return shapes.empty() ? sum : Eigen::Vector3d(sum / double(shapes.size()));
}

/// What frames the scene, coarsely and on the safe side: the corners of each instance's box
/// and the arrows' and markers' extents. Cheap for big meshes, for scoring many directions.
std::vector<Eigen::Vector3d> framingCorners(const Scene& scene) {
  std::vector<Bounds> boxes(scene.meshes.size());
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    for (const Eigen::Vector3f& p : scene.meshes[m].positions) boxes[m].extend(p.cast<double>());
  }
  std::vector<Eigen::Vector3d> points;
  for (const MeshInstance& instance : scene.instances) {
    if (instance.mesh < 0 || instance.mesh >= static_cast<int>(boxes.size())) continue;
    const Bounds& box = boxes[static_cast<std::size_t>(instance.mesh)];
    if (box.empty()) continue;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1) ? box.upper.x() : box.lower.x(),
                                   (i & 2) ? box.upper.y() : box.lower.y(),
                                   (i & 4) ? box.upper.z() : box.lower.z());
      points.push_back(instance.X_WM * corner);
    }
  }
  for (const Arrow& arrow : scene.arrows) {
    points.push_back(arrow.from);
    points.push_back(arrow.to);
  }
  for (const PointMarker& point : scene.points) {
    for (int k = 0; k < 3; ++k) {
      points.push_back(point.position + point.radius * Eigen::Vector3d::Unit(k));
      points.push_back(point.position - point.radius * Eigen::Vector3d::Unit(k));
    }
  }
  return points;
}

}  // namespace

Scene buildGraspScene(const HandModel& hand, const ParametricSurface* object,
                      const GraspSolution& solution, const std::vector<double>& friction,
                      const GraspSceneOptions& options) {
  Scene scene;
  scene.camera = options.camera;

  // Hands first: their extent sets the scale when there is no object.
  const HandGeometry geometry = makeHandGeometry(scene, hand, options.shape_segments);
  std::array<bool, 3> shown = {false, false, false};
  // For the grasp view: the fingertips of the first configuration drawn.
  std::vector<Eigen::Vector3d> fingertips;
  // Links that do not move between configurations (the palm, fingers out of contact) are
  // drawn once, in the first configuration's colour, instead of as a muddle of blended copies.
  std::vector<std::vector<Eigen::Isometry3d>> drawn(hand.links.size());
  const double same_tolerance = 1e-9 * std::max(1.0, solution.X_WP.translation().norm());
  const auto same = [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() <= same_tolerance;
  };
  // The touching and grasping hands nearly coincide: a slightly smaller touching copy sits
  // inside the grasping one instead of fighting it for depth pixel by pixel. Only links that
  // move between the two shrink (one drawn once, the palm, keeps its size).
  std::vector<double> touching_shrink;
  const bool both = std::find(options.configurations.begin(), options.configurations.end(),
                              HandConfiguration::kGrasping) != options.configurations.end() &&
                    std::find(options.configurations.begin(), options.configurations.end(),
                              HandConfiguration::kTouching) != options.configurations.end();
  if (both && options.touching_scale != 1.0 && solution.q_grasping.size() == hand.dofCount() &&
      solution.q_touching.size() == hand.dofCount()) {
    const auto touching = linkPoses(hand, solution.X_WP, solution.q_touching, "touching");
    const auto grasping = linkPoses(hand, solution.X_WP, solution.q_grasping, "grasping");
    touching_shrink.assign(touching.size(), 1.0);
    for (std::size_t l = 0; l < touching.size(); ++l) {
      if (!same(touching[l], grasping[l])) touching_shrink[l] = options.touching_scale;
    }
  }
  for (HandConfiguration configuration : options.configurations) {
    const int index = static_cast<int>(configuration);
    if (shown[index]) continue;
    shown[index] = true;
    const Eigen::VectorXd& q = configuration == HandConfiguration::kTouching ? solution.q_touching
                               : configuration == HandConfiguration::kGrasping
                                   ? solution.q_grasping
                                   : solution.q_reference;
    const std::string group(toString(configuration));
    const auto X_WL = linkPoses(hand, solution.X_WP, q, group);
    std::vector<bool> skip(X_WL.size(), false);
    for (std::size_t l = 0; l < X_WL.size(); ++l) {
      for (const auto& earlier : drawn[l]) skip[l] = skip[l] || same(earlier, X_WL[l]);
      if (!skip[l]) drawn[l].push_back(X_WL[l]);
    }
    Color color = configurationColor(configuration);
    color.a = options.configuration_alpha[index];
    placeHand(
        scene, geometry, X_WL, skip, color, group,
        configuration == HandConfiguration::kTouching ? touching_shrink : std::vector<double>{});
    if (fingertips.empty()) {
      for (const Finger& finger : hand.fingers) {
        if (finger.tip_link < 0 || finger.tip_link >= static_cast<int>(X_WL.size())) continue;
        fingertips.push_back(
            X_WL[static_cast<std::size_t>(finger.tip_link)] *
            linkShapeCentre(hand.links[static_cast<std::size_t>(finger.tip_link)]));
      }
    }
    scene.legend.push_back({group, color});
  }

  double scale = object ? object->boundingRadius() : sceneBounds(scene).radius();
  if (!(scale > 0.0)) scale = 1.0;

  if (object && options.show_object) {
    MeshInstance instance;
    instance.mesh = scene.addMesh(toMesh(object->tessellate(options.object_resolution)));
    instance.color = options.object_color;
    instance.color.a = options.object_alpha;
    instance.group = "object";
    scene.instances.push_back(instance);
    scene.legend.push_back({"object", instance.color});
  }

  const double cone_height = options.cone_height > 0.0 ? options.cone_height : 0.45 * scale;
  const Color contact_color{0.80f, 0.08f, 0.10f, 1.0f};
  const Color normal_color{0.50f, 0.22f, 0.62f, 1.0f};
  const Color force_color{0.90f, 0.30f, 0.05f, 1.0f};
  const Color cone_color{1.00f, 0.82f, 0.15f, 0.30f};

  if (options.show_contacts && !solution.contacts.empty()) {
    for (const auto& contact : solution.contacts) {
      scene.points.push_back({contact.point, kContactMarkerRadius * scale, contact_color});
      if (contact.normal.norm() > 0.0) {
        scene.arrows.push_back({contact.point,
                                contact.point + 1.3 * cone_height * contact.normal.normalized(),
                                0.008 * scale, normal_color});
      }
    }
    scene.legend.push_back({"contact, normal", normal_color});
  }

  // Inside: arrows start at the contact and point along the force on the object, cones open
  // along -n. Outside: both mirrored through the contact point.
  const double side = options.wrench_inside ? 1.0 : -1.0;
  if (options.show_forces) {
    double largest = 0.0;
    for (const auto& contact : solution.contacts) largest = std::max(largest, contact.force.norm());
    if (largest > 0.0) {
      const double max_length =
          options.max_force_length > 0.0 ? options.max_force_length : 0.7 * scale;
      for (const auto& contact : solution.contacts) {
        if (contact.force.norm() <= 0.0) continue;
        const Eigen::Vector3d length = contact.force / largest * max_length;
        if (options.wrench_inside) {
          scene.arrows.push_back(
              {contact.point, contact.point + length, 0.016 * scale, force_color});
        } else {
          scene.arrows.push_back(
              {contact.point - length, contact.point, 0.016 * scale, force_color});
        }
      }
      char label[64];
      std::snprintf(label, sizeof label, "contact force (max %.3g N)", largest);
      scene.legend.push_back({label, force_color});
    }
  }

  if (options.show_cones) {
    int cone_mesh = -1;
    for (std::size_t c = 0; c < solution.contacts.size(); ++c) {
      const auto& contact = solution.contacts[c];
      if (c >= friction.size() || !(friction[c] > 0.0) || contact.normal.norm() == 0.0) continue;
      if (cone_mesh < 0) cone_mesh = scene.addMesh(makeCone(1.0, 1.0, 48));
      const Eigen::Vector3d axis = -side * contact.normal.normalized();
      const double radius = cone_height * friction[c];
      // The unit cone's apex (z = 1) goes to the contact point, its base out along `axis`.
      Eigen::Affine3d X = Eigen::Affine3d::Identity();
      X.linear() =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -axis).toRotationMatrix();
      X.translation() = contact.point + cone_height * axis;
      MeshInstance instance;
      instance.mesh = cone_mesh;
      instance.X_WM = X * Eigen::Scaling(radius, radius, cone_height);
      instance.color = cone_color;
      instance.group = "cone";
      scene.instances.push_back(instance);
    }
    if (cone_mesh >= 0) scene.legend.push_back({"friction cone", cone_color});
  }

  if (options.show_palm_axes) {
    const Eigen::Vector3d o = solution.X_WP.translation();
    const Eigen::Matrix3d R = solution.X_WP.linear();
    const Color axis_colors[3] = {
        {0.85f, 0.15f, 0.15f, 1.0f}, {0.15f, 0.70f, 0.20f, 1.0f}, {0.15f, 0.30f, 0.85f, 1.0f}};
    for (int k = 0; k < 3; ++k) {
      scene.arrows.push_back({o, o + 0.4 * scale * R.col(k), 0.012 * scale, axis_colors[k]});
    }
  }

  if (options.show_grid) {
    const Bounds bounds = sceneBounds(scene);
    if (!bounds.empty()) {
      scene.lines.push_back(
          makeGroundGrid(bounds, bounds.lower.z() - 0.02 * scale, {0.80f, 0.80f, 0.82f, 1.0f}));
    }
  }
  if (!options.show_legend) scene.legend.clear();
  if (!options.configurations.empty()) {
    if (hand.planar) {
      // A planar hand's grasp is seen best in its plane: from above, as the top preset.
      scene.camera.grasp_forward = Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    } else {
      const Eigen::Vector3d preferred =
          graspViewDirection(palmCentre(hand, solution.X_WP), graspCentre(solution));
      scene.camera.grasp_forward = preferred;
      if (options.choose_grasp_view) {
        // A contact (its marker) counts more than all the fingertips together.
        std::vector<ViewTarget> targets;
        const double contact_weight = 1.0 + static_cast<double>(fingertips.size());
        for (const auto& contact : solution.contacts) {
          targets.push_back({contact.point, contact_weight, kContactMarkerRadius * scale});
        }
        for (const Eigen::Vector3d& tip : fingertips) targets.push_back({tip, 1.0, 0.0});
        const std::vector<Eigen::Vector3d> framing = framingCorners(scene);
        if (!targets.empty() && !framing.empty()) {
          ViewChoiceOptions choice;
          choice.fov_y_deg = scene.camera.fov_y_deg;
          choice.margin = scene.camera.margin;
          scene.camera.grasp_forward =
              chooseViewDirection(targets,
                                  TriangleTree::fromInstances(scene, graspOccluders(scene)),
                                  framing, preferred, choice)
                  .forward;
        }
      }
    }
  }
  return scene;
}

std::vector<int> graspOccluders(const Scene& scene) {
  std::vector<int> instances;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const MeshInstance& instance = scene.instances[i];
    if (instance.link == 0 || instance.group == "object") instances.push_back(static_cast<int>(i));
  }
  return instances;
}

Color regionColor(int contact) {
  static const Color palette[] = {{0.85f, 0.15f, 0.55f, 1.0f},
                                  {0.10f, 0.65f, 0.70f, 1.0f},
                                  {0.95f, 0.80f, 0.10f, 1.0f},
                                  {0.55f, 0.30f, 0.85f, 1.0f},
                                  {0.95f, 0.45f, 0.05f, 1.0f}};
  const int n = static_cast<int>(sizeof palette / sizeof palette[0]);
  return palette[((contact % n) + n) % n];
}

namespace {

/// A region of the object as a grid of surface points lifted a little along the normal, so
/// that it lies on top of the object's own tessellation. Planar objects: a band in z.
Mesh regionMesh(const ParametricSurface& object, int patch, const ParameterBox& box, double lift,
                double half_height) {
  Mesh mesh;
  const int n = 40;
  if (object.parameterCount() == 1) {
    for (int i = 0; i <= n; ++i) {
      const double g = box.lower(0) + (box.upper(0) - box.lower(0)) * i / n;
      const SurfacePoint sp = object.evaluate(patch, Eigen::Vector2d(g, 0.0));
      for (double z : {-half_height, half_height}) {
        mesh.positions.push_back((sp.p + lift * sp.n + Eigen::Vector3d(0, 0, z)).cast<float>());
        mesh.normals.push_back(sp.n.cast<float>());
      }
    }
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(2 * i);
      mesh.indices.insert(mesh.indices.end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
    }
    return mesh;
  }
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Eigen::Vector2d g(box.lower(0) + (box.upper(0) - box.lower(0)) * i / n,
                              box.lower(1) + (box.upper(1) - box.lower(1)) * j / n);
      const SurfacePoint sp = object.evaluate(patch, g);
      mesh.positions.push_back((sp.p + lift * sp.n).cast<float>());
      mesh.normals.push_back(sp.n.cast<float>());
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (n + 1) + j), b = a + n + 1;
      // Both windings: the parametrisation's orientation varies between objects.
      mesh.indices.insert(mesh.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
      mesh.indices.insert(mesh.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  return mesh;
}

// The legend bars of a grasp's synergy coordinates: named and ranged by the problem's basis
// (solution files record it), else (an older file) by the first synergies of the hand's
// sidecar, which a problem's {"count": k} takes; else "z1", "z2"... over +-max |z|.
void addSynergyBars(Scene& scene, const GraspProblem& problem, const GraspSolution& solution) {
  const auto k = static_cast<int>(solution.synergy_z.size());
  const auto fits = [k](const SynergyBasis& b) {
    return b.count() == k && b.z_lower.size() == k && b.z_upper.size() == k;
  };
  SynergyBasis basis = problem.synergies;
  if (!fits(basis) && problem.hand->synergies.count() >= k)
    basis = problem.hand->synergies.first(k);
  const double largest = std::max(solution.synergy_z.cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < k; ++i) {
    const bool named = fits(basis);
    const double z = solution.synergy_z[i];
    const double lo = named ? basis.z_lower[i] : -largest, hi = named ? basis.z_upper[i] : largest;
    char label[160];
    if (named) {
      std::snprintf(label, sizeof label, "%s = %.3g (%.3g to %.3g)",
                    basis.names[static_cast<std::size_t>(i)].c_str(), z, lo, hi);
    } else {
      std::snprintf(label, sizeof label, "z%d = %.3g (%.3g to %.3g)", i + 1, z, lo, hi);
    }
    // In the reference hand's colour: the synergies move it.
    scene.legend_bars.push_back(
        {label, z, lo, hi, configurationColor(HandConfiguration::kReference)});
  }
}

}  // namespace

Scene buildGraspScene(const GraspProblem& problem, const GraspSolution& solution,
                      const GraspSceneOptions& options) {
  if (!problem.hand) throw std::invalid_argument("the grasp problem has no hand");
  std::vector<double> friction;
  for (const auto& contact : problem.contacts) friction.push_back(contact.friction);
  Scene scene = buildGraspScene(*problem.hand, problem.object.get(), solution, friction, options);
  if (options.show_legend && solution.synergy_z.size() > 0)
    addSynergyBars(scene, problem, solution);
  if (!options.show_regions || !problem.object) return scene;
  const ParametricSurface& object = *problem.object;
  const double r = object.boundingRadius();
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSpec& spec = problem.contacts[c];
    if (spec.patch < 0 || spec.patch >= object.patchCount()) continue;
    // The whole patch is the default "anywhere": drawing it would only repaint the object.
    const ParameterBox domain = object.domain(spec.patch);
    bool whole = true;
    for (int a = 0; a < object.parameterCount(); ++a)
      whole = whole && std::abs(spec.region.lower(a) - domain.lower(a)) < 1e-9 &&
              std::abs(spec.region.upper(a) - domain.upper(a)) < 1e-9;
    if (whole) continue;
    MeshInstance instance;
    instance.mesh = scene.addMesh(regionMesh(object, spec.patch, spec.region, 0.006 * r, 0.03 * r));
    instance.color = regionColor(static_cast<int>(c));
    instance.color.a = options.region_alpha;
    const bool named = spec.site >= 0
                           ? spec.site < static_cast<int>(problem.hand->sites.size())
                           : spec.finger >= 0 && spec.finger < problem.hand->fingerCount();
    const std::string name = named ? contactName(*problem.hand, spec) : std::to_string(c);
    instance.group = "region " + name;
    scene.instances.push_back(instance);
    scene.legend.push_back({"region " + name, instance.color});
  }
  return scene;
}

}  // namespace prehensile::render
