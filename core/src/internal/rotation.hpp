#pragma once
// Rotation-vector (exponential coordinates) helpers for the palm pose.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace prehensile::internal {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// exp([r]) (Rodrigues).
inline Eigen::Matrix3d expSO3(const Eigen::Vector3d& r) {
  const double theta = r.norm();
  if (theta < 1e-12) return Eigen::Matrix3d::Identity() + skew(r);
  return Eigen::AngleAxisd(theta, r / theta).toRotationMatrix();
}

/// log of a rotation matrix as a rotation vector.
inline Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// d exp([r]) / d r_i for i = 0..2, exact (Gallego and Yezzi 2015, eq. 9):
/// dR/dr_i = (r_i [r] + [r x (I - R) e_i]) / |r|^2 * R, and [e_i] at r = 0.
inline std::array<Eigen::Matrix3d, 3> expSO3Derivatives(const Eigen::Vector3d& r,
                                                        const Eigen::Matrix3d& R) {
  std::array<Eigen::Matrix3d, 3> d;
  const double n2 = r.squaredNorm();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    if (n2 < 1e-20) {
      d[i] = skew(e);
    } else {
      const Eigen::Vector3d v = r.cross((Eigen::Matrix3d::Identity() - R) * e);
      d[i] = (r(i) * skew(r) + skew(v)) / n2 * R;
    }
  }
  return d;
}

}  // namespace prehensile::internal
