#include "internal/synergy_json.hpp"

#include <Eigen/SVD>
#include <numbers>
#include <set>

namespace prehensile::internal {
namespace {

int dofIndex(const HandModel& hand, const std::string& name) {
  for (int d = 0; d < hand.dofCount(); ++d)
    if (hand.dof_names[static_cast<std::size_t>(d)] == name) return d;
  return -1;
}

/// A map keyed by independent joint name, into `out` (entries it names).
void readJointMap(const Json& value, const Pointer& at, const JsonReader& r, const HandModel& hand,
                  Eigen::Ref<Eigen::VectorXd> out) {
  if (!value.is_object()) r.failValue(at, "an object keyed by joint name", value);
  for (const auto& [key, v] : value.items()) {
    const int d = dofIndex(hand, key);
    if (d < 0) {
      std::string names;
      for (const std::string& n : hand.dof_names) names += (names.empty() ? "" : ", ") + n;
      r.failMessage(at / key, "no independent joint of that name (the hand has " + names + ")");
    }
    out(d) = r.number(v, at / key);
  }
}

}  // namespace

SynergyBasis readSynergyBasis(const Json& value, const Pointer& at, const JsonReader& r,
                              const HandModel& hand, const Eigen::VectorXd& default_mean) {
  r.requireObject(value, at, {"method", "mean", "columns"});
  const int m = hand.dofCount();
  SynergyBasis b;
  if (value.contains("method")) b.method = r.string(value["method"], at / "method");
  b.mean = default_mean;
  if (value.contains("mean")) readJointMap(value["mean"], at / "mean", r, hand, b.mean);
  const Json& columns = r.member(value, at, "columns", "an array of synergy columns");
  const Pointer cat = at / "columns";
  if (!columns.is_array() || columns.empty() || static_cast<int>(columns.size()) > m)
    r.failValue(cat, "an array of 1 to " + std::to_string(m) + " columns (one per synergy)",
                columns);
  const int k = static_cast<int>(columns.size());
  b.columns.setZero(m, k);
  b.z_lower.setConstant(k, -std::numbers::pi);
  b.z_upper.setConstant(k, std::numbers::pi);
  std::set<std::string> seen;
  for (int j = 0; j < k; ++j) {
    const Json& c = columns[static_cast<std::size_t>(j)];
    const Pointer ja = cat / std::to_string(j);
    r.requireObject(c, ja, {"name", "joints", "range"});
    const std::string name = r.string(r.member(c, ja, "name", "a name"), ja / "name");
    if (name.empty() || !seen.insert(name).second)
      r.failMessage(ja / "name", "\"" + name + "\": a synergy needs a name of its own");
    b.names.push_back(name);
    readJointMap(r.member(c, ja, "joints", "an object keyed by joint name"), ja / "joints", r, hand,
                 b.columns.col(j));
    if (b.columns.col(j).isZero(0.0)) r.failMessage(ja / "joints", "the column moves no joint");
    if (c.contains("range")) {
      const Eigen::VectorXd range = r.vector(c["range"], ja / "range", 2);
      if (!(range(0) < range(1)))
        r.failMessage(ja / "range", "expected [lower, upper] with lower < upper");
      b.z_lower(j) = range(0);
      b.z_upper(j) = range(1);
    }
  }
  // Dependent columns would leave z undetermined: the solver's steps along them are free.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(b.columns);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv(k - 1) <= 1e-9 * sv(0))
    r.failMessage(cat, "the columns are linearly dependent (smallest singular value " +
                           std::to_string(sv(k - 1)) + " of " + std::to_string(sv(0)) + ")");
  return b;
}

Json synergyBasisJson(const SynergyBasis& b, const HandModel& hand) {
  auto jointMap = [&](const Eigen::VectorXd& v, bool skip_zero) {
    Json o = Json::object();
    for (int d = 0; d < hand.dofCount(); ++d)
      if (!skip_zero || v(d) != 0.0) o[hand.dof_names[static_cast<std::size_t>(d)]] = v(d);
    return o;
  };
  Json out = Json::object();
  if (!b.method.empty()) out["method"] = b.method;
  out["mean"] = jointMap(b.mean, false);
  Json columns = Json::array();
  for (int j = 0; j < b.count(); ++j) {
    Json c = Json::object();
    c["name"] = b.names[static_cast<std::size_t>(j)];
    c["joints"] = jointMap(b.columns.col(j), true);
    c["range"] = Json::array({b.z_lower(j), b.z_upper(j)});
    columns.push_back(c);
  }
  out["columns"] = columns;
  return out;
}

}  // namespace prehensile::internal
