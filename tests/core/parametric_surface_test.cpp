#include "prehensile/core/object/parametric_surface.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "prehensile/core/object/superquadric.hpp"

namespace prehensile {
namespace {

using Parameters = std::vector<std::pair<std::string, std::vector<double>>>;
constexpr double kPi = std::numbers::pi;

struct Case {
  std::string type;
  Parameters parameters;
  double volume;  ///< Analytic volume of the solid (the band for planar objects).
};

std::vector<Case> cases() {
  auto superquadricVolume = [](double a, double b, double c, double e1, double e2) {
    return Superquadric(Eigen::Vector3d(a, b, c), e1, e2).volume();
  };
  return {
      {"ellipse", {{"semi_axes", {0.8, 0.7}}}, kPi * 0.8 * 0.7 * 0.05 * 0.8},
      {"ellipsoid", {{"semi_axes", {60, 40, 20}}}, 4.0 / 3.0 * kPi * 60 * 40 * 20},
      {"sphere", {{"radius", {1.5}}}, 4.0 / 3.0 * kPi * 1.5 * 1.5 * 1.5},
      {"cylinder", {{"radius", {0.5}}, {"length", {2.0}}}, kPi * 0.25 * 2.0},
      {"superquadric",
       {{"semi_axes", {3, 2, 1}}, {"exponents", {0.5, 0.8}}},
       superquadricVolume(3, 2, 1, 0.5, 0.8)},
      {"superquadric",
       {{"semi_axes", {1, 2, 1.5}}, {"exponents", {1.6, 1.2}}},
       superquadricVolume(1, 2, 1.5, 1.6, 1.2)},
      {"superquadric", {{"semi_axes", {1, 1, 1}}, {"exponents", {1.0, 1.0}}}, 4.0 / 3.0 * kPi},
  };
}

std::string label(const Case& c) {
  std::ostringstream s;
  s << c.type;
  for (const auto& [name, values] : c.parameters) {
    s << ' ' << name;
    for (double v : values) s << ' ' << v;
  }
  return s.str();
}

/// Random parameters strictly inside the patch domain.
Eigen::Vector2d randomGamma(const ParametricSurface& surface, int patch, std::mt19937& rng) {
  const ParameterBox box = surface.domain(patch);
  std::uniform_real_distribution<double> unit(0.01, 0.99);
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (int i = 0; i < surface.parameterCount(); ++i) {
    g[i] = box.lower[i] + unit(rng) * (box.upper[i] - box.lower[i]);
  }
  return g;
}

TEST(ParametricSurface, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(12345);
  for (const Case& c : cases()) {
    const auto surface = makeParametricSurface(c.type, c.parameters);
    const double scale = surface->boundingRadius();
    for (int patch = 0; patch < surface->patchCount(); ++patch) {
      for (int k = 0; k < 50; ++k) {
        const Eigen::Vector2d g = randomGamma(*surface, patch, rng);
        const SurfacePoint sp = surface->evaluate(patch, g);
        SCOPED_TRACE(label(c) + " patch " + std::to_string(patch) + " gamma " +
                     std::to_string(g.x()) + ", " + std::to_string(g.y()));
        EXPECT_NEAR(sp.n.norm(), 1.0, 1e-12);
        for (int i = 0; i < 2; ++i) {
          if (i >= surface->parameterCount()) {
            EXPECT_EQ(sp.dp.col(i).norm(), 0.0);
            EXPECT_EQ(sp.dn.col(i).norm(), 0.0);
            continue;
          }
          const double h = 1e-6;
          Eigen::Vector2d gp = g, gm = g;
          gp[i] += h;
          gm[i] -= h;
          const SurfacePoint a = surface->evaluate(patch, gp), b = surface->evaluate(patch, gm);
          const Eigen::Vector3d dp_fd = (a.p - b.p) / (2 * h);
          const Eigen::Vector3d dn_fd = (a.n - b.n) / (2 * h);
          EXPECT_LT((dp_fd - sp.dp.col(i)).norm(), 1e-6 * (sp.dp.col(i).norm() + scale));
          EXPECT_LT((dn_fd - sp.dn.col(i)).norm(), 1e-5 * (sp.dn.col(i).norm() + 1.0));
        }
        if (surface->planar()) {
          EXPECT_EQ(sp.p.z(), 0.0);
          EXPECT_EQ(sp.n.z(), 0.0);
        }
      }
    }
  }
}

TEST(ParametricSurface, InsideOutsideAgreesWithSurface) {
  std::mt19937 rng(777);
  for (const Case& c : cases()) {
    const auto surface = makeParametricSurface(c.type, c.parameters);
    const double scale = surface->boundingRadius();
    for (int patch = 0; patch < surface->patchCount(); ++patch) {
      for (int k = 0; k < 50; ++k) {
        const Eigen::Vector2d g = randomGamma(*surface, patch, rng);
        const SurfacePoint sp = surface->evaluate(patch, g);
        SCOPED_TRACE(label(c) + " patch " + std::to_string(patch));
        const InsideOutside io = surface->insideOutside(sp.p);
        EXPECT_NEAR(io.value, 0.0, 1e-9 * scale);
        // On the surface the gradient is the unit outward normal.
        EXPECT_NEAR(io.gradient.norm(), 1.0, 1e-6);
        EXPECT_GT(io.gradient.normalized().dot(sp.n), 1.0 - 1e-9);
        const double eps = 1e-4 * scale;
        EXPECT_GT(surface->insideOutside(sp.p + eps * sp.n).value, 0.0);
        EXPECT_LT(surface->insideOutside(sp.p - eps * sp.n).value, 0.0);
      }
    }
  }
}

TEST(ParametricSurface, InsideOutsideGradientMatchesFiniteDifferences) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> offset(-0.4, 0.4);
  for (const Case& c : cases()) {
    const auto surface = makeParametricSurface(c.type, c.parameters);
    const double scale = surface->boundingRadius();
    for (int k = 0; k < 50; ++k) {
      const int patch = k % surface->patchCount();
      const SurfacePoint sp = surface->evaluate(patch, randomGamma(*surface, patch, rng));
      Eigen::Vector3d x = sp.p + offset(rng) * scale * sp.n;
      x += 0.1 * scale * Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
      if (surface->planar()) x.z() = offset(rng);  // z is ignored: any value.
      const InsideOutside io = surface->insideOutside(x);
      Eigen::Vector3d fd;
      const double h = 1e-6 * scale;
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d xp = x, xm = x;
        xp[i] += h;
        xm[i] -= h;
        fd[i] = (surface->insideOutside(xp).value - surface->insideOutside(xm).value) / (2 * h);
      }
      SCOPED_TRACE(label(c));
      EXPECT_LT((fd - io.gradient).norm(), 1e-6 * (1.0 + io.gradient.norm()));
      if (surface->planar()) {
        EXPECT_EQ(io.gradient.z(), 0.0);
      }
    }
    // The centre is inside and the function is finite there.
    const InsideOutside centre = surface->insideOutside(Eigen::Vector3d::Zero());
    EXPECT_LT(centre.value, 0.0) << label(c);
    EXPECT_TRUE(centre.gradient.allFinite()) << label(c);
    // About a signed distance near the surface: the value 5 % out along the normal.
    const SurfacePoint sp = surface->evaluate(0, randomGamma(*surface, 0, rng));
    EXPECT_NEAR(surface->insideOutside(sp.p + 0.05 * scale * sp.n).value, 0.05 * scale,
                0.01 * scale)
        << label(c);
  }
}

TEST(ParametricSurface, EllipsoidPolesHaveUnitNormals) {
  const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {60, 40, 20}}});
  for (const double g1 : {0.0, 1.0, 4.0}) {
    for (const auto& [g2, nz] : {std::pair{0.0, 1.0}, std::pair{kPi, -1.0}}) {
      const SurfacePoint sp = ellipsoid->evaluate(0, Eigen::Vector2d(g1, g2));
      EXPECT_TRUE(sp.n.allFinite());
      EXPECT_LT((sp.n - Eigen::Vector3d(0, 0, nz)).norm(), 1e-12);
      EXPECT_TRUE(sp.dn.allFinite());
      // dn/dg2 through the pole still matches finite differences.
      const double h = 1e-6;
      const Eigen::Vector3d fd = (ellipsoid->evaluate(0, Eigen::Vector2d(g1, g2 + h)).n -
                                  ellipsoid->evaluate(0, Eigen::Vector2d(g1, g2 - h)).n) /
                                 (2 * h);
      EXPECT_LT((fd - sp.dn.col(1)).norm(), 1e-6);
      EXPECT_LT(sp.dn.col(0).norm(), 1e-12);
    }
  }
  const auto sphere = makeParametricSurface("sphere", {{"radius", {2.0}}});
  EXPECT_LT((sphere->evaluate(0, Eigen::Vector2d(0.3, 0.0)).n - Eigen::Vector3d::UnitZ()).norm(),
            1e-12);
}

/// Every undirected edge used by exactly two triangles, once in each direction, after
/// welding vertices with equal coordinates (rims duplicate vertices for sharp normals).
void expectClosedAndConsistent(const TriangleMesh& mesh, const std::string& what) {
  std::map<std::tuple<double, double, double>, int> welded;
  std::vector<int> id(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    id[i] = welded.emplace(std::tuple{v.x(), v.y(), v.z()}, static_cast<int>(welded.size()))
                .first->second;
  }
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = id[static_cast<std::size_t>(t[k])],
                b = id[static_cast<std::size_t>(t[(k + 1) % 3])];
      ASSERT_NE(a, b) << what << ": degenerate triangle";
      ++directed[{a, b}];
    }
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << what << ": directed edge used " << count << " times";
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << what << ": open edge";
  }
}

double signedVolume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    v += mesh.vertices[static_cast<std::size_t>(t[0])].dot(
             mesh.vertices[static_cast<std::size_t>(t[1])].cross(
                 mesh.vertices[static_cast<std::size_t>(t[2])])) /
         6.0;
  }
  return v;
}

TEST(ParametricSurface, TessellationIsClosedOutwardAndAccurate) {
  for (const Case& c : cases()) {
    const auto surface = makeParametricSurface(c.type, c.parameters);
    for (const int resolution : {3, 16, 256}) {
      const TriangleMesh mesh = surface->tessellate(resolution);
      const std::string what = label(c) + " resolution " + std::to_string(resolution);
      ASSERT_EQ(mesh.normals.size(), mesh.vertices.size()) << what;
      for (const Eigen::Vector3d& n : mesh.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-12) << what;
      expectClosedAndConsistent(mesh, what);
      const double volume = signedVolume(mesh);
      EXPECT_GT(volume, 0.0) << what;
      if (resolution == 256) {
        EXPECT_NEAR(volume / c.volume, 1.0, 0.01) << what;
      }
      for (const Eigen::Vector3d& v : mesh.vertices) {
        // The band of a planar object sticks out of its plane; the curve itself is bounded.
        const double r = surface->planar() ? v.head<2>().norm() : v.norm();
        EXPECT_LE(r, surface->boundingRadius() * (1.0 + 1e-12)) << what;
      }
    }
  }
}

TEST(ParametricSurface, DescribesItself) {
  for (const Case& c : cases()) {
    const auto surface = makeParametricSurface(c.type, c.parameters);
    EXPECT_EQ(surface->type(), c.type);
    EXPECT_EQ(surface->parameters(), c.parameters);
    EXPECT_EQ(surface->planar(), c.type == "ellipse");
    EXPECT_EQ(surface->parameterCount(), c.type == "ellipse" ? 1 : 2);
  }
  const auto cylinder = makeParametricSurface("cylinder", {{"radius", {1}}, {"length", {3}}});
  EXPECT_EQ(cylinder->patchCount(), 3);
  EXPECT_EQ(cylinder->patchName(0), "side");
  EXPECT_EQ(cylinder->patchName(1), "top");
  EXPECT_EQ(cylinder->patchName(2), "bottom");
  EXPECT_THROW(cylinder->domain(3), std::out_of_range);
  EXPECT_DOUBLE_EQ(cylinder->domain(0).upper.y(), 1.5);
  const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {0.8, 0.7}}});
  EXPECT_EQ(ellipse->patchName(0), "surface");
  EXPECT_DOUBLE_EQ(ellipse->domain(0).upper.x(), 2 * kPi);
  EXPECT_DOUBLE_EQ(ellipse->boundingRadius(), 0.8);
}

TEST(ParameterBox, Contains) {
  ParameterBox outer{Eigen::Vector2d(0, -1), Eigen::Vector2d(2, 1)};
  ParameterBox inner{Eigen::Vector2d(0.5, -0.5), Eigen::Vector2d(1.5, 0.5)};
  EXPECT_TRUE(outer.contains(inner, 2));
  EXPECT_TRUE(outer.contains(outer, 2));
  EXPECT_FALSE(inner.contains(outer, 2));
  inner.upper.y() = 3;
  EXPECT_FALSE(outer.contains(inner, 2));
  EXPECT_TRUE(outer.contains(inner, 1));  // Only the first dimension counts.
  ParameterBox nudged = outer;
  nudged.upper.x() += 1e-13;
  EXPECT_TRUE(outer.contains(nudged, 2));
  EXPECT_FALSE(outer.contains(nudged, 2, 0.0));
}

void expectInvalid(const std::string& type, const Parameters& parameters,
                   const std::string& message_part) {
  try {
    makeParametricSurface(type, parameters);
    ADD_FAILURE() << type << ": no exception, expected '" << message_part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos)
        << "message '" << e.what() << "' lacks '" << message_part << "'";
  }
}

TEST(ParametricSurface, FactoryRejectsBadDimensions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectInvalid("ellipsoid", {{"semi_axes", {1, 2}}},
                "ellipsoid: semi_axes must be 3 positive numbers, got 2");
  expectInvalid("ellipsoid", {}, "ellipsoid: missing semi_axes");
  expectInvalid("ellipsoid", {{"semi_axes", {1, -2, 3}}}, "ellipsoid: semi_axes[1]");
  expectInvalid("ellipsoid", {{"semi_axes", {1, 2, nan}}}, "ellipsoid: semi_axes[2]");
  expectInvalid("ellipsoid", {{"semi_axes", {1, 2, 3}}, {"radius", {1}}},
                "ellipsoid: unknown dimension 'radius'");
  expectInvalid("ellipse", {{"semi_axes", {0, 1}}}, "ellipse: semi_axes[0]");
  expectInvalid("ellipse", {{"semi_axes", {1, 2, 3}}}, "ellipse: semi_axes must be 2");
  expectInvalid("sphere", {{"radius", {inf}}}, "sphere: radius must be a positive finite");
  expectInvalid("sphere", {{"radius", {1}}, {"radius", {2}}}, "sphere: radius given twice");
  expectInvalid("cylinder", {{"radius", {1}}}, "cylinder: missing length");
  expectInvalid("cylinder", {{"radius", {1}}, {"length", {-inf}}}, "cylinder: length");
  expectInvalid("superquadric", {{"semi_axes", {1, 1, 1}}, {"exponents", {0.05, 1}}},
                "superquadric: exponents[0] must be in [0.1, 1.9]");
  expectInvalid("superquadric", {{"semi_axes", {1, 1, 1}}, {"exponents", {1, nan}}},
                "superquadric: exponents[1]");
  expectInvalid("superquadric", {{"semi_axes", {1, 1, 1}}}, "superquadric: missing exponents");
  expectInvalid("cube", {}, "unknown object type 'cube'; known types: ellipse, ellipsoid");
}

}  // namespace
}  // namespace prehensile

namespace prehensile {
namespace {

// The exact signed distance of the quadrics against the nearest of a dense sample of their
// surface points, inside and outside, and its gradient against central differences.
TEST(SignedDistance, EllipsoidEllipseAndSphereAreExact) {
  const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {50, 30, 95}}});
  const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {0.8, 0.7}}});
  const auto sphere = makeParametricSurface("sphere", {{"radius", {40}}});
  std::mt19937_64 rng(3);
  for (const auto* object : {ellipsoid.get(), ellipse.get(), sphere.get()}) {
    const TriangleMesh mesh = object->tessellate(400);
    const double R = object->boundingRadius();
    std::uniform_real_distribution<double> u(-1.6 * R, 1.6 * R);
    for (int k = 0; k < 40; ++k) {
      Eigen::Vector3d x(u(rng), u(rng), object->planar() ? 0.0 : u(rng));
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& v : mesh.vertices) {
        // The planar band's caps have a centre vertex, off the curve.
        if (std::abs(object->insideOutside(v).value) > 1e-6 * R) continue;
        Eigen::Vector3d d = v - x;
        if (object->planar()) d.z() = 0.0;
        nearest = std::min(nearest, d.norm());
      }
      const InsideOutside sd = object->signedDistance(x);
      const double sign = object->insideOutside(x).value < 0 ? -1.0 : 1.0;
      // The tessellation's vertices lie on the surface, a little apart.
      EXPECT_NEAR(sd.value, sign * nearest, 0.01 * R) << object->type() << " at " << x.transpose();
      EXPECT_LE(std::abs(sd.value), nearest + 1e-9 * R) << object->type();
      const double h = 1e-6 * R;
      for (int i = 0; i < (object->planar() ? 2 : 3); ++i) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e(i) = h;
        const double fd =
            (object->signedDistance(x + e).value - object->signedDistance(x - e).value) / (2 * h);
        EXPECT_NEAR(sd.gradient(i), fd, 1e-5) << object->type() << " at " << x.transpose();
      }
    }
  }
}

}  // namespace
}  // namespace prehensile
