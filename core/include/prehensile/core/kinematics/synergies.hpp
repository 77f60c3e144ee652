#pragma once
// Postural synergies of a hand's reference configuration: q_r = mean + S z, with S (m x k)
// the synergy columns and z the k numbers a controller commands. The paper's model is built on
// soft synergies: the joint springs act on q_r - q_g, so the physical hand still adapts to the
// object while the reference moves in k dimensions only (kinestatic-model.md).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace prehensile {

struct SynergyBasis {
  std::string method;                ///< How the columns were obtained (free text, for people).
  std::vector<std::string> names;    ///< One per column.
  Eigen::VectorXd mean;              ///< m, rad
  Eigen::MatrixXd columns;           ///< m x k, rad per unit of z
  Eigen::VectorXd z_lower, z_upper;  ///< k: the range of each synergy coordinate

  int count() const { return static_cast<int>(names.size()); }
  bool empty() const { return names.empty(); }
  /// The first k columns (k <= count()).
  SynergyBasis first(int k) const;
  /// q_r for synergy coordinates z.
  Eigen::VectorXd reference(const Eigen::VectorXd& z) const { return mean + columns * z; }
  /// The coordinates within range whose reference is nearest q_r (least squares, clamped).
  Eigen::VectorXd coordinates(const Eigen::VectorXd& q_r) const;
};

}  // namespace prehensile
