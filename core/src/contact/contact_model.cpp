#include "prehensile/core/contact/contact_model.hpp"

#include <cmath>

namespace prehensile {

std::string_view toString(ContactModel model) {
  switch (model) {
    case ContactModel::kPC:
      return "PC";
    case ContactModel::kPCWF:
      return "PCWF";
    case ContactModel::kSF:
      return "SF";
  }
  return "PCWF";  // Unreachable; keeps -Wreturn-type quiet.
}

std::optional<ContactModel> parseContactModel(std::string_view text) {
  if (text == "PC") return ContactModel::kPC;
  if (text == "PCWF") return ContactModel::kPCWF;
  if (text == "SF") return ContactModel::kSF;
  return std::nullopt;
}

int springCount(ContactModel model, bool planar) {
  switch (model) {
    case ContactModel::kPC:
      return 1;
    case ContactModel::kPCWF:
      return planar ? 2 : 3;
    case ContactModel::kSF:
      return planar ? 3 : 4;
  }
  return 1;
}

double frictionConeResidual(ContactModel model, const ContactWrenchComponents& w, double mu,
                            double nu) {
  switch (model) {
    case ContactModel::kPC:
      return -w.normal;
    case ContactModel::kPCWF:
      return w.tangential.norm() - mu * w.normal;
    case ContactModel::kSF:
      return w.tangential.norm() / mu + std::abs(w.torsion) / nu - w.normal;
  }
  return -w.normal;
}

}  // namespace prehensile
