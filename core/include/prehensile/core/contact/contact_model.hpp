#pragma once
// Contact models (paper Sec. II-C): which springs a contact has and which friction cone (10)
// its wrench must lie in.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

namespace prehensile {

/// PC: point contact without friction (normal spring only). PCWF: point contact with friction
/// (normal and tangential springs). SF: soft finger (PCWF plus a torsional spring about the
/// normal).
enum class ContactModel { kPC, kPCWF, kSF };

std::string_view toString(ContactModel model);
/// "PC", "PCWF" or "SF"; nullopt for anything else.
std::optional<ContactModel> parseContactModel(std::string_view text);

/// Number of springs h_c of a contact model: 1 (PC), 2 or 3 (PCWF, planar or spatial),
/// 3 or 4 (SF, planar or spatial).
int springCount(ContactModel model, bool planar);

/// The contact wrench split in the contact frame: normal force (positive pushing into the
/// object), tangential force, torsional moment about the torsion axis.
struct ContactWrenchComponents {
  double normal = 0.0;
  Eigen::Vector3d tangential = Eigen::Vector3d::Zero();
  double torsion = 0.0;
};

/// Residual of the friction cone (10), <= 0 inside: PC: -f_n; PCWF: |f_t| - mu f_n;
/// SF: |f_t| / mu + |m_n| / nu - f_n. In force units.
double frictionConeResidual(ContactModel model, const ContactWrenchComponents& w, double mu,
                            double nu);

}  // namespace prehensile
