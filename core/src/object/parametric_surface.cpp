#include "prehensile/core/object/parametric_surface.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "object/surface_util.hpp"
#include "prehensile/core/object/cylinder.hpp"
#include "prehensile/core/object/ellipsoid.hpp"
#include "prehensile/core/object/superquadric.hpp"

namespace prehensile {

bool ParameterBox::contains(const ParameterBox& inner, int dims, double tol) const {
  for (int i = 0; i < dims && i < 2; ++i) {
    if (inner.lower[i] < lower[i] - tol || inner.upper[i] > upper[i] + tol) return false;
  }
  return true;
}

std::string ParametricSurface::patchName(int patch) const {
  internal::requirePatch(type(), patch, patchCount());
  return "surface";
}

bool ParametricSurface::isSymmetry(const Eigen::Matrix3d&, double) const { return false; }

namespace internal {

void requirePositive(const std::string& type, const std::string& name, int index, double v) {
  if (std::isfinite(v) && v > 0.0) return;
  std::ostringstream msg;
  msg << type << ": " << name;
  if (index >= 0) msg << "[" << index << "]";
  msg << " must be a positive finite number, got " << v;
  throw std::invalid_argument(msg.str());
}

void requirePatch(const std::string& type, int patch, int patch_count) {
  if (patch >= 0 && patch < patch_count) return;
  throw std::out_of_range(type + ": patch " + std::to_string(patch) + " out of range (" +
                          std::to_string(patch_count) + " patches)");
}

}  // namespace internal

namespace {

using Parameters = std::vector<std::pair<std::string, std::vector<double>>>;

/// Looks up the dimensions a type needs, rejecting missing, misspelt or repeated names and
/// wrong counts. Values are checked by the constructors.
class DimensionReader {
 public:
  DimensionReader(std::string type, const Parameters& parameters)
      : type_(std::move(type)), parameters_(parameters), used_(parameters.size(), false) {}

  /// @throws std::invalid_argument if `name` is missing, repeated or has the wrong count.
  const std::vector<double>& get(const std::string& name, std::size_t count, const char* what) {
    const std::vector<double>* found = nullptr;
    for (std::size_t i = 0; i < parameters_.size(); ++i) {
      if (parameters_[i].first != name) continue;
      if (found) throw std::invalid_argument(type_ + ": " + name + " given twice");
      found = &parameters_[i].second;
      used_[i] = true;
    }
    if (!found) throw std::invalid_argument(type_ + ": missing " + name + " (" + what + ")");
    if (found->size() != count) {
      throw std::invalid_argument(type_ + ": " + name + " must be " + what + ", got " +
                                  std::to_string(found->size()));
    }
    return *found;
  }

  /// @throws std::invalid_argument naming the first dimension the type does not have.
  void rejectUnused() const {
    for (std::size_t i = 0; i < parameters_.size(); ++i) {
      if (!used_[i]) {
        throw std::invalid_argument(type_ + ": unknown dimension '" + parameters_[i].first + "'");
      }
    }
  }

 private:
  std::string type_;
  const Parameters& parameters_;
  std::vector<bool> used_;
};

}  // namespace

std::shared_ptr<const ParametricSurface> makeParametricSurface(const std::string& type,
                                                               const Parameters& parameters) {
  DimensionReader reader(type, parameters);
  std::shared_ptr<const ParametricSurface> surface;
  if (type == "ellipse") {
    const auto& s = reader.get("semi_axes", 2, "2 positive numbers");
    reader.rejectUnused();
    surface = std::make_shared<const Ellipse>(s[0], s[1]);
  } else if (type == "ellipsoid") {
    const auto& s = reader.get("semi_axes", 3, "3 positive numbers");
    reader.rejectUnused();
    surface = std::make_shared<const Ellipsoid>(s[0], s[1], s[2]);
  } else if (type == "sphere") {
    const auto& r = reader.get("radius", 1, "1 positive number");
    reader.rejectUnused();
    surface = Ellipsoid::makeSphere(r[0]);
  } else if (type == "cylinder") {
    const auto& r = reader.get("radius", 1, "1 positive number");
    const auto& l = reader.get("length", 1, "1 positive number");
    reader.rejectUnused();
    surface = std::make_shared<const Cylinder>(r[0], l[0]);
  } else if (type == "superquadric") {
    const auto& s = reader.get("semi_axes", 3, "3 positive numbers");
    const auto& e = reader.get("exponents", 2, "2 numbers in [0.1, 1.9]");
    reader.rejectUnused();
    surface = std::make_shared<const Superquadric>(Eigen::Vector3d(s[0], s[1], s[2]), e[0], e[1]);
  } else {
    throw std::invalid_argument("unknown object type '" + type +
                                "'; known types: ellipse, ellipsoid, sphere, cylinder, "
                                "superquadric");
  }
  return surface;
}

}  // namespace prehensile
