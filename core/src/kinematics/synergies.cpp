#include "prehensile/core/kinematics/synergies.hpp"

#include <Eigen/QR>

namespace prehensile {

SynergyBasis SynergyBasis::first(int k) const {
  SynergyBasis b = *this;
  b.names.resize(static_cast<std::size_t>(k));
  b.columns = columns.leftCols(k);
  b.z_lower = z_lower.head(k);
  b.z_upper = z_upper.head(k);
  return b;
}

Eigen::VectorXd SynergyBasis::coordinates(const Eigen::VectorXd& q_r) const {
  const Eigen::VectorXd z = columns.colPivHouseholderQr().solve(q_r - mean);
  return z.cwiseMax(z_lower).cwiseMin(z_upper);
}

}  // namespace prehensile
