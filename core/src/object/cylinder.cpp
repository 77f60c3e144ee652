#include "prehensile/core/object/cylinder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "object/surface_util.hpp"

namespace prehensile {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kSide = 0, kTop = 1;  // and the bottom cap, patch 2
}  // namespace

Cylinder::Cylinder(double radius, double length) : radius_(radius), length_(length) {
  internal::requirePositive("cylinder", "radius", -1, radius);
  internal::requirePositive("cylinder", "length", -1, length);
}

std::vector<std::pair<std::string, std::vector<double>>> Cylinder::parameters() const {
  return {{"radius", {radius_}}, {"length", {length_}}};
}

std::string Cylinder::patchName(int patch) const {
  internal::requirePatch(type(), patch, 3);
  static const char* const kNames[] = {"side", "top", "bottom"};
  return kNames[patch];
}

ParameterBox Cylinder::domain(int patch) const {
  internal::requirePatch(type(), patch, 3);
  ParameterBox box;
  if (patch == kSide) {
    box.lower = Eigen::Vector2d(0.0, -0.5 * length_);
    box.upper = Eigen::Vector2d(kTwoPi, 0.5 * length_);
  } else {
    box.lower = Eigen::Vector2d(-1.0, -1.0);
    box.upper = Eigen::Vector2d(1.0, 1.0);
  }
  return box;
}

SurfacePoint Cylinder::evaluate(int patch, const Eigen::Vector2d& gamma) const {
  SurfacePoint sp;
  if (patch == kSide) {
    const double c = std::cos(gamma.x()), s = std::sin(gamma.x());
    sp.p = Eigen::Vector3d(radius_ * c, radius_ * s, gamma.y());
    sp.n = Eigen::Vector3d(c, s, 0.0);
    sp.dp.col(0) = Eigen::Vector3d(-radius_ * s, radius_ * c, 0.0);
    sp.dp.col(1) = Eigen::Vector3d::UnitZ();
    sp.dn.col(0) = Eigen::Vector3d(-s, c, 0.0);
    return sp;
  }
  // Caps: elliptical square-to-disc map; flat, so dn = 0.
  const double u = gamma.x(), v = gamma.y();
  const double su = std::sqrt(1.0 - 0.5 * u * u), sv = std::sqrt(1.0 - 0.5 * v * v);
  const double side = patch == kTop ? 1.0 : -1.0;
  sp.p = Eigen::Vector3d(radius_ * u * sv, radius_ * v * su, side * 0.5 * length_);
  sp.n = Eigen::Vector3d(0.0, 0.0, side);
  sp.dp.col(0) = Eigen::Vector3d(radius_ * sv, -radius_ * u * v / (2.0 * su), 0.0);
  sp.dp.col(1) = Eigen::Vector3d(-radius_ * u * v / (2.0 * sv), radius_ * su, 0.0);
  return sp;
}

InsideOutside Cylinder::insideOutside(const Eigen::Vector3d& x) const {
  const double ir2 = 1.0 / (radius_ * radius_);
  const double h = 0.5 * length_, ih2 = 1.0 / (h * h);
  const InsideOutside fr = internal::normalisedInsideOutside(
      (x.x() * x.x() + x.y() * x.y()) * ir2,
      Eigen::Vector3d(2.0 * x.x() * ir2, 2.0 * x.y() * ir2, 0.0),
      Eigen::Vector3d(2.0 * ir2, 2.0 * ir2, 0.0).asDiagonal().toDenseMatrix(), radius_);
  const InsideOutside fz = internal::normalisedInsideOutside(
      x.z() * x.z() * ih2, Eigen::Vector3d(0.0, 0.0, 2.0 * x.z() * ih2),
      Eigen::Vector3d(0.0, 0.0, 2.0 * ih2).asDiagonal().toDenseMatrix(), h);
  const double root = std::hypot(fr.value, fz.value);
  InsideOutside r;
  r.value = fr.value + fz.value + root;
  if (root > 0.0) {
    r.gradient = (1.0 + fr.value / root) * fr.gradient + (1.0 + fz.value / root) * fz.gradient;
  } else {
    r.gradient = (fr.gradient + fz.gradient) * std::sqrt(0.5);  // On the rim: the bisector.
  }
  return r;
}

double Cylinder::boundingRadius() const { return std::hypot(radius_, 0.5 * length_); }

bool Cylinder::isSymmetry(const Eigen::Matrix3d& R, double tolerance) const {
  // Centred on the origin with two equal caps: the axis may map onto itself either way.
  const Eigen::Vector3d z = R.col(2);
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  return std::min((z - axis).norm(), (z + axis).norm()) <= tolerance;
}

TriangleMesh Cylinder::tessellate(int resolution) const {
  const int n = std::max(resolution, 8);
  const int nz = std::max(1, static_cast<int>(std::lround(n * length_ / (kTwoPi * radius_))));
  const double h = 0.5 * length_;
  TriangleMesh mesh;
  // Side: (nz + 1) rings of n vertices, ring k at z = -h + k L / nz.
  for (int k = 0; k <= nz; ++k) {
    const double z = k == nz ? h : -h + length_ * k / nz;
    for (int i = 0; i < n; ++i) {
      const SurfacePoint sp = evaluate(kSide, Eigen::Vector2d(kTwoPi * i / n, z));
      mesh.vertices.push_back(sp.p);
      mesh.normals.push_back(sp.n);
    }
  }
  auto side = [&](int i, int k) { return k * n + (i % n); };
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < n; ++i) {
      // Angle grows counter-clockwise about +z, so (angle, z) is outward-oriented.
      mesh.triangles.emplace_back(side(i, k), side(i + 1, k), side(i + 1, k + 1));
      mesh.triangles.emplace_back(side(i, k), side(i + 1, k + 1), side(i, k + 1));
    }
  }
  // Caps: fans over copies of the rim rings (same coordinates, face normals).
  for (const int ring : {nz, 0}) {
    const double s = ring == nz ? 1.0 : -1.0;
    const int centre = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.0, 0.0, s * h);
    mesh.normals.emplace_back(0.0, 0.0, s);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = mesh.vertices[static_cast<std::size_t>(side(i, ring))];
      mesh.vertices.push_back(p);
      mesh.normals.emplace_back(0.0, 0.0, s);
    }
    for (int i = 0; i < n; ++i) {
      const int r0 = centre + 1 + i, r1 = centre + 1 + (i + 1) % n;
      if (s > 0) {
        mesh.triangles.emplace_back(centre, r0, r1);
      } else {
        mesh.triangles.emplace_back(centre, r1, r0);
      }
    }
  }
  return mesh;
}

}  // namespace prehensile
