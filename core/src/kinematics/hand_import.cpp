#include "prehensile/core/kinematics/hand_import.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "kinematics/urdf_loader.hpp"

namespace prehensile {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

/// Points on a collision shape's surface, in its link's frame: enough to find its extremes.
void shapePoints(const LinkShape& s, std::vector<Vector3d>& out) {
  std::vector<Vector3d> local;
  auto ring = [&](double r, double z) {
    for (int i = 0; i < 32; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 32;
      local.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  };
  auto ball = [&](const Vector3d& c, double r) {
    // Rings of latitude, symmetric about every axis plane (the centroid stays on the axes).
    for (int i = 0; i <= 12; ++i) {
      const double t = std::numbers::pi * i / 12;
      for (int j = 0; j < (i == 0 || i == 12 ? 1 : 24); ++j) {
        const double a = 2.0 * std::numbers::pi * j / 24;
        local.push_back(
            c + r * Vector3d(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t)));
      }
    }
  };
  switch (s.kind) {
    case LinkShape::Kind::kBox: {
      const Vector3d h = 0.5 * s.size;
      for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
          for (int z = -1; z <= 1; ++z)
            if (x || y || z) local.push_back(h.cwiseProduct(Vector3d(x, y, z)));  // surface
      break;
    }
    case LinkShape::Kind::kCylinder:
      ring(s.size.x(), -0.5 * s.size.y());
      ring(s.size.x(), 0.5 * s.size.y());
      break;
    case LinkShape::Kind::kCapsule:
      ball(Vector3d(0, 0, -0.5 * s.size.y()), s.size.x());
      ball(Vector3d(0, 0, 0.5 * s.size.y()), s.size.x());
      break;
    case LinkShape::Kind::kSphere:
      ball(Vector3d::Zero(), s.size.x());
      break;
    case LinkShape::Kind::kMesh:
      local = s.hull_vertices;
      break;
  }
  for (const Vector3d& p : local) out.push_back(s.X_LS * p);
}

/// max over the shape of d . x, d a unit vector in the link frame: exact for primitives.
double support(const LinkShape& s, const Vector3d& d_L) {
  const Vector3d d = s.X_LS.linear().transpose() * d_L;
  const double c = d_L.dot(s.X_LS.translation());
  switch (s.kind) {
    case LinkShape::Kind::kBox:
      return c + 0.5 * d.cwiseAbs().dot(s.size);
    case LinkShape::Kind::kCylinder:
      return c + 0.5 * s.size.y() * std::abs(d.z()) + s.size.x() * std::hypot(d.x(), d.y());
    case LinkShape::Kind::kCapsule:
      return c + 0.5 * s.size.y() * std::abs(d.z()) + s.size.x();
    case LinkShape::Kind::kSphere:
      return c + s.size.x();
    case LinkShape::Kind::kMesh: {
      double m = -std::numeric_limits<double>::infinity();
      for (const Vector3d& v : s.hull_vertices) m = std::max(m, d.dot(v));
      return c + m;
    }
  }
  return c;
}

/// The shapes that stand for a link's geometry: its collision shapes, or (none) its visual
/// primitives (a visual mesh has no hull to sample).
std::vector<LinkShape> linkShapes(const Link& link) {
  if (!link.collisions.empty()) return link.collisions;
  std::vector<LinkShape> out;
  for (const LinkShape& s : link.visuals)
    if (s.kind != LinkShape::Kind::kMesh) out.push_back(s);
  return out;
}

std::vector<Vector3d> linkPoints(const Link& link) {
  std::vector<Vector3d> out;
  for (const LinkShape& s : linkShapes(link)) shapePoints(s, out);
  return out;
}

/// Rounding noise of the frame products (1e-17 and such) printed and written as 0.
double clean(double x, double scale) { return std::abs(x) < 1e-9 * scale ? 0.0 : x; }

std::string format(const Vector3d& v, double scale) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << clean(v.x(), scale) << ", " << clean(v.y(), scale) << ", " << clean(v.z(), scale)
    << ")";
  return s.str();
}

nlohmann::ordered_json vec(const Vector3d& v, double scale) {
  return nlohmann::ordered_json::array(
      {clean(v.x(), scale), clean(v.y(), scale), clean(v.z(), scale)});
}

}  // namespace

ImportedHand importHand(const fs::path& urdf, const fs::path& dir,
                        const HandImportOptions& options) {
  const internal::UrdfTree tree = internal::readUrdf(urdf, urdf.string(), options.packages);
  const std::size_t n_links = tree.links.size();
  ImportedHand out;
  out.name = options.name.empty() ? urdf.stem().string() : options.name;

  // Link poses at q = 0 (a revolute joint at 0 is its origin), and which links move.
  std::vector<Isometry3d> X0(n_links, Isometry3d::Identity());
  std::vector<bool> moves(n_links, false), has_child(n_links, false);
  for (std::size_t l = 1; l < n_links; ++l) {
    const Joint& j = tree.joints[static_cast<std::size_t>(tree.links[l].parent_joint)];
    X0[l] = X0[static_cast<std::size_t>(j.parent_link)] * j.X_PJ;
    moves[l] = moves[static_cast<std::size_t>(j.parent_link)] || j.type == JointType::kRevolute;
    has_child[static_cast<std::size_t>(j.parent_link)] = true;
  }

  // The hand's size, for the unit: its geometry and link origins at q = 0.
  Eigen::AlignedBox3d box;
  for (std::size_t l = 0; l < n_links; ++l) {
    box.extend(X0[l].translation());
    for (const Vector3d& p : linkPoints(tree.links[l])) box.extend(X0[l] * p);
  }
  const double size = box.isEmpty() ? 0.0 : box.diagonal().norm();
  std::string unit = options.length_unit;
  if (unit.empty()) {
    unit = size < 2.0 ? "m" : size < 60.0 ? "cm" : "mm";
    std::ostringstream s;
    s.precision(3);
    s << "length unit: guessed \"" << unit << "\" from the hand's size (" << size
      << " across at q = 0); give --unit if it is not";
    out.notes.push_back(s.str());
  }
  const double unit_per_m = unit == "m" ? 1.0 : unit == "cm" ? 100.0 : 1000.0;

  // Fingers: leaves reached through a revolute joint, one per deepest revolute joint.
  struct Tip {
    std::size_t link;
    Vector3d point, normal, pad_center;
    double pad_radius, chain_length;
  };
  std::vector<Tip> tips;
  std::vector<int> used_revolute;
  for (std::size_t l = 1; l < n_links; ++l) {
    if (has_child[l] || !moves[l]) continue;
    int deepest = -1;
    double chain = 0.0;
    for (std::size_t k = l; k > 0;) {
      const Joint& j = tree.joints[static_cast<std::size_t>(tree.links[k].parent_joint)];
      if (j.type == JointType::kRevolute && deepest < 0) deepest = tree.links[k].parent_joint;
      if (moves[static_cast<std::size_t>(j.parent_link)]) chain += j.X_PJ.translation().norm();
      k = static_cast<std::size_t>(j.parent_link);
    }
    if (std::find(used_revolute.begin(), used_revolute.end(), deepest) != used_revolute.end()) {
      out.notes.push_back("link '" + tree.links[l].name +
                          "': a leaf on the same last joint as an earlier finger; not a finger");
      continue;
    }
    // The tip's geometry: its own, or the nearest link above it with some, in its frame.
    std::vector<Vector3d> P;
    std::vector<LinkShape> shapes;  // in the tip frame
    std::size_t g = l;
    for (;;) {
      const Isometry3d X_lg = X0[l].inverse() * X0[g];
      for (const Vector3d& p : linkPoints(tree.links[g])) P.push_back(X_lg * p);
      for (LinkShape s : linkShapes(tree.links[g])) {
        s.X_LS = X_lg * s.X_LS;
        shapes.push_back(std::move(s));
      }
      if (!P.empty() || g == 0) break;
      g = static_cast<std::size_t>(
          tree.joints[static_cast<std::size_t>(tree.links[g].parent_joint)].parent_link);
      if (!moves[g]) break;
    }
    if (P.empty()) {
      out.notes.push_back("link '" + tree.links[l].name +
                          "': a leaf with no geometry on its finger; not a finger");
      continue;
    }
    used_revolute.push_back(deepest);
    // Distal direction: the previous phalanx's, in the tip frame, refined by the principal
    // axis of the tip's geometry when it has a clear one.
    Vector3d d0 = Vector3d::UnitZ();
    for (std::size_t k = l; k > 0;) {
      const Joint& j = tree.joints[static_cast<std::size_t>(tree.links[k].parent_joint)];
      const Vector3d v =
          X0[l].linear().transpose() *
          (X0[k].translation() - X0[static_cast<std::size_t>(j.parent_link)].translation());
      if (v.norm() > 1e-9 * std::max(size, 1e-12)) {
        d0 = v.normalized();
        break;
      }
      k = static_cast<std::size_t>(j.parent_link);
    }
    Vector3d c = Vector3d::Zero();
    for (const Vector3d& p : P) c += p;
    c /= static_cast<double>(P.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vector3d& p : P) cov += (p - c) * (p - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Vector3d d = d0;
    if (eig.eigenvalues()(2) > 2.0 * eig.eigenvalues()(1)) {
      d = eig.eigenvectors().col(2);
      const double side = c.dot(d);
      if (side < 0 || (std::abs(side) < 1e-9 * size && d.dot(d0) < 0)) d = -d;
    }
    double t_max = -std::numeric_limits<double>::infinity();
    for (const LinkShape& shape : shapes) t_max = std::max(t_max, support(shape, d));
    const Vector3d point = c + (t_max - c.dot(d)) * d;  // on the axis through the centroid
    double rho = 0.0;
    for (const Vector3d& p : P)
      if (p.dot(d) >= c.dot(d)) rho = std::max(rho, (p - c - (p - c).dot(d) * d).norm());
    rho = std::max(rho, 1e-6 * size);
    // Pad: the sphere on the axis, through the point, that best fits the geometry near it.
    auto misfit = [&](double r) {
      double e = 0.0;
      for (const Vector3d& p : P)
        if (p.dot(d) >= t_max - rho) e += std::pow((p - (point - r * d)).norm() - r, 2);
      return e;
    };
    double lo = 0.25 * rho, hi = 4.0 * rho;
    for (int it = 0; it < 80; ++it) {  // ternary search: the misfit is unimodal in r here
      const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
      if (misfit(a) < misfit(b))
        hi = b;
      else
        lo = a;
    }
    const double r = 0.5 * (lo + hi);
    tips.push_back({l, point, d, point - r * d, r, chain + point.norm()});
    std::ostringstream s;
    s.precision(4);
    s << "finger '" << tree.links[l].name << "': contact point " << format(point, size)
      << " and normal " << format(d, 1.0) << " in its frame, pad radius " << r << " " << unit
      << ": guessed from its geometry; check them with prehensile-cli hand show";
    out.notes.push_back(s.str());
  }
  if (tips.empty())
    throw std::runtime_error(urdf.string() +
                             ": no finger found (no leaf link moved by a revolute joint with "
                             "geometry on its way)");

  double longest = 0.0;
  std::vector<double> lengths;
  for (const Tip& t : tips) {
    longest = std::max(longest, t.chain_length);
    lengths.push_back(t.chain_length);
  }
  std::sort(lengths.begin(), lengths.end());
  const double median = lengths[lengths.size() / 2];
  const double k = 3.0 * longest, tau_min = 0.05 * longest, tau_max_default = 10.0 * longest;

  nlohmann::ordered_json hand;
  hand["format"] = "prehensile-hand/1";
  hand["name"] = out.name;
  hand["description"] = "Imported from " + urdf.filename().string() +
                        " by prehensile-cli hand import: the fingertip contacts, pads, "
                        "stiffness and torque limits are guesses to check.";
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(urdf), fs::absolute(dir), ec);
  hand["urdf"] = (ec || rel.empty() ? fs::absolute(urdf) : rel).generic_string();
  hand["length_unit"] = unit;
  hand["planar"] = false;
  nlohmann::ordered_json fingers = nlohmann::ordered_json::array();
  for (const Tip& t : tips) {
    const std::string& name = tree.links[t.link].name;
    fingers.push_back({{"name", name},
                       {"tip_link", name},
                       {"contact",
                        {{"point", vec(t.point, size)},
                         {"normal", vec(t.normal, 1.0)},
                         {"pad",
                          {{"center", vec(t.pad_center, size)},
                           {"radius", t.pad_radius},
                           {"axis", vec(t.normal, 1.0)},
                           {"max_angle_deg", 45}}}}}});
  }
  hand["fingers"] = fingers;
  hand["joint_stiffness"] = k;
  nlohmann::ordered_json tau_max = tau_max_default;
  bool any_effort = false;
  for (std::size_t j = 0; j < tree.joints.size(); ++j)
    any_effort = any_effort || (tree.joints[j].type == JointType::kRevolute && !tree.mimic[j] &&
                                tree.effort[j] > 0);
  if (any_effort) {
    tau_max = nlohmann::ordered_json::object();
    for (std::size_t j = 0; j < tree.joints.size(); ++j) {
      if (tree.joints[j].type != JointType::kRevolute || tree.mimic[j]) continue;
      tau_max[tree.joints[j].name] = tree.effort[j] > 0
                                         ? std::max(tree.effort[j] * unit_per_m, 2.0 * tau_min)
                                         : tau_max_default;
    }
  }
  hand["torque_limits"] = {{"min", tau_min}, {"max", tau_max}};
  out.sidecar_json = hand.dump(2) + "\n";
  {
    std::ostringstream s;
    s.precision(3);
    s << "joint stiffness " << k << " N " << unit << "/rad for every joint, torque limits ["
      << tau_min << ", "
      << (any_effort ? std::string("the URDF's effort (read in N m)")
                     : std::to_string(tau_max_default))
      << "] N " << unit << ": defaults scaled to the longest finger (" << longest << " " << unit
      << ")";
    out.notes.push_back(s.str());
  }

  nlohmann::ordered_json problem;
  problem["format"] = "prehensile-problem/1";
  problem["name"] = out.name + "_sphere";
  problem["description"] = "A first problem for the imported hand " + out.name +
                           ": a sphere of 0.3 times its median finger length, pinched by every "
                           "finger's pad.";
  problem["hand"] = out.name + ".hand.json";
  if (!options.packages.packages.empty()) {
    nlohmann::ordered_json paths = nlohmann::ordered_json::object();
    for (const auto& [name, folder] : options.packages.packages) {
      const fs::path r = fs::relative(fs::absolute(folder), fs::absolute(dir), ec);
      paths[name] = (ec || r.empty() ? fs::absolute(folder) : r).generic_string();
    }
    problem["package_paths"] = paths;
  }
  problem["object"] = {{"type", "sphere"}, {"radius", 0.3 * median}};
  const double kc = 5.0 * 1000.0 / unit_per_m;  // 5 N/mm in N per length unit
  problem["contact_defaults"] = {{"model", "PCWF"},
                                 {"friction", 0.5},
                                 {"stiffness", {kc, kc, kc}},
                                 {"align_normal", true},
                                 {"fingertip", "pad"}};
  problem["solver"] = {{"starts", 16}, {"seed", 1}};
  out.problem_json = problem.dump(2) + "\n";
  return out;
}

}  // namespace prehensile
