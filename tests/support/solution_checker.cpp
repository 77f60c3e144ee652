#include "support/solution_checker.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "support/json_access.hpp"
#include "support/mesh_file.hpp"
#include "support/urdf_model.hpp"

namespace prehensile::checker {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using nlohmann::json;

std::string num(double v) { return formatNumber(v, 6); }

// ---- JSON access (the checker reads the document itself, not through core's reader) ----

VectorXd vec(const json& j, const std::string& where, int size = -1) {
  if (j.is_number() && (size < 0 || size == 1)) return VectorXd::Constant(1, j.get<double>());
  if (!j.is_array() || (size >= 0 && static_cast<int>(j.size()) != size)) {
    throw FileError(where + ": expected " +
                    (size < 0 ? std::string("an array") : std::to_string(size) + " numbers"));
  }
  VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) throw FileError(where + "/" + std::to_string(i) + ": not a number");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

Vector3d vec3(const json& j, const std::string& key, const std::string& where) {
  return vec(field(j, key, where), where + "/" + key, 3);
}

// ---- Objects: own formulas for s(gamma), the outward normal and an inside test ----

struct Object {
  std::string type;
  Vector3d axes = Vector3d::Ones();  // Semi-axes (c unused for planar).
  bool planar = false;
  bool cylinder = false;  // radius axes[0], length 2 axes[2], axis z, centred
  int patch = 0;          // cylinder: 0 side (angle, z), 1 top, 2 bottom cap
  /// Superquadric exponents (Barr's, docs: superquadric.hpp); 1, 1 is the ellipsoid.
  bool superquadric = false;
  double e1 = 1.0, e2 = 1.0;
  /// A mesh: its charts s(gamma) are core's own fit, which the checker does not redo; the
  /// file's contact point and normal are taken as they are (the property runner checks them
  /// against the mesh) and the joint origins' inside test is left to the geometry checker.
  bool mesh = false;
  double mesh_scale = 1.0;

  static double spow(double t, double e) { return std::copysign(std::pow(std::abs(t), e), t); }

  Vector3d point(const VectorXd& g) const {
    if (cylinder) {
      if (patch == 0) return Vector3d(axes[0] * std::cos(g[0]), axes[0] * std::sin(g[0]), g[1]);
      // Caps: the elliptical square-to-disc map of [-1, 1]^2.
      const double u = g[0], v = g[1];
      return Vector3d(axes[0] * u * std::sqrt(1 - 0.5 * v * v),
                      axes[0] * v * std::sqrt(1 - 0.5 * u * u), patch == 1 ? axes[2] : -axes[2]);
    }
    if (planar) return Vector3d(axes[0] * std::cos(g[0]), axes[1] * std::sin(g[0]), 0.0);
    if (superquadric) {
      return Vector3d(axes[0] * spow(std::sin(g[1]), e1) * spow(std::cos(g[0]), e2),
                      axes[1] * spow(std::sin(g[1]), e1) * spow(std::sin(g[0]), e2),
                      axes[2] * spow(std::cos(g[1]), e1));
    }
    return Vector3d(axes[0] * std::cos(g[0]) * std::sin(g[1]),
                    axes[1] * std::sin(g[0]) * std::sin(g[1]), axes[2] * std::cos(g[1]));
  }
  // Gradient of (x/a)^2 + (y/b)^2 (+ (z/c)^2), normalised.
  Vector3d normal(const Vector3d& p) const {
    if (cylinder) {
      if (patch == 0) return Vector3d(p[0], p[1], 0.0).normalized();
      return Vector3d(0, 0, patch == 1 ? 1.0 : -1.0);
    }
    if (superquadric) {
      // Gradient of F = (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1), less 2/e1.
      const double ax = std::abs(p[0] / axes[0]), ay = std::abs(p[1] / axes[1]);
      const double az = std::abs(p[2] / axes[2]);
      const double A = std::pow(ax, 2 / e2) + std::pow(ay, 2 / e2);
      const double outer = A > 0 ? std::pow(A, e2 / e1 - 1) : 0.0;
      Vector3d n(outer * spow(p[0] / axes[0], 2 / e2 - 1) / axes[0],
                 outer * spow(p[1] / axes[1], 2 / e2 - 1) / axes[1],
                 spow(p[2] / axes[2], 2 / e1 - 1) / axes[2]);
      (void)az;
      return n.normalized();
    }
    Vector3d n(p[0] / (axes[0] * axes[0]), p[1] / (axes[1] * axes[1]),
               planar ? 0.0 : p[2] / (axes[2] * axes[2]));
    return n.normalized();
  }
  // Approximate signed distance: (scaled radius - 1) times the smallest semi-axis, a lower
  // bound of the true distance's magnitude sign-correct everywhere.
  double outside(const Vector3d& p) const {
    if (cylinder) {
      // Outside when beyond the side or beyond a cap: the larger of the two margins.
      return std::max(std::hypot(p[0], p[1]) - axes[0], std::abs(p[2]) - axes[2]);
    }
    if (mesh) return std::numeric_limits<double>::infinity();
    if (superquadric) {
      // F is homogeneous of degree 2 / e1: F^(e1 / 2) scales like the radius.
      const double A =
          std::pow(std::abs(p[0] / axes[0]), 2 / e2) + std::pow(std::abs(p[1] / axes[1]), 2 / e2);
      const double F = std::pow(A, e2 / e1) + std::pow(std::abs(p[2] / axes[2]), 2 / e1);
      return (std::pow(F, e1 / 2) - 1.0) * axes.minCoeff();
    }
    double r2 = std::pow(p[0] / axes[0], 2) + std::pow(p[1] / axes[1], 2);
    if (!planar) r2 += std::pow(p[2] / axes[2], 2);
    const double min_axis = planar ? std::min(axes[0], axes[1]) : axes.minCoeff();
    return (std::sqrt(r2) - 1.0) * min_axis;
  }
  double scale() const {
    if (mesh) return mesh_scale;
    if (cylinder) return std::max(axes[0], axes[2]);
    return planar ? std::max(axes[0], axes[1]) : axes.maxCoeff();
  }
  int parameters() const { return planar ? 1 : 2; }
};

Object readObject(const json& o) {
  Object obj;
  obj.type = field(o, "type", "/object").get<std::string>();
  if (obj.type == "ellipse" || obj.type == "circle") {
    obj.planar = true;
    if (obj.type == "ellipse") {
      const VectorXd a = vec(field(o, "semi_axes", "/object"), "/object/semi_axes", 2);
      obj.axes = Vector3d(a[0], a[1], 1.0);
    } else {
      const double r = vec(field(o, "radius", "/object"), "/object/radius", 1)[0];
      obj.axes = Vector3d(r, r, 1.0);
    }
  } else if (obj.type == "ellipsoid") {
    obj.axes = vec(field(o, "semi_axes", "/object"), "/object/semi_axes", 3);
  } else if (obj.type == "sphere") {
    obj.axes = Vector3d::Constant(vec(field(o, "radius", "/object"), "/object/radius", 1)[0]);
  } else if (obj.type == "cylinder") {
    obj.cylinder = true;
    const double r = vec(field(o, "radius", "/object"), "/object/radius", 1)[0];
    const double len = vec(field(o, "length", "/object"), "/object/length", 1)[0];
    obj.axes = Vector3d(r, r, 0.5 * len);
  } else if (obj.type == "superquadric") {
    obj.superquadric = true;
    obj.axes = vec(field(o, "semi_axes", "/object"), "/object/semi_axes", 3);
    const VectorXd e = vec(field(o, "exponents", "/object"), "/object/exponents", 2);
    obj.e1 = e[0];
    obj.e2 = e[1];
  } else if (obj.type == "mesh") {
    obj.mesh = true;
    obj.axes = Vector3d::Ones();
  } else {
    throw FileError("object type " + obj.type + " is not known to the checker");
  }
  if (obj.axes.minCoeff() <= 0.0) throw FileError("/object: non-positive dimension");
  return obj;
}

/// The largest distance of a mesh file's vertices from the origin, times `scale` (the length
/// scale of a mesh object), read through assimp with the scene's node transforms.
double meshRadius(const fs::path& path, double scale) {
  double radius = 0.0;
  for (const Vector3d& v : readMeshFile(path, Vector3d::Ones()).vertices)
    radius = std::max(radius, v.norm());
  if (!(radius > 0.0)) throw FileError("the mesh " + path.string() + " has no extent");
  return radius * scale;
}

// ---- The checks ----

struct Scales {
  double L = 1.0, F = 1.0, T = 1.0;
};

class Checker {
 public:
  Checker(const json& doc, const fs::path& repo_root, const fs::path& solution_dir) : doc_(doc) {
    const json& hand = field(doc, "hand", "");
    for (const auto& d : field(hand, "dofs", "/hand")) dofs_.push_back(d.get<std::string>());
    fs::path urdf = field(hand, "description", "/hand").get<std::string>();
    if (urdf.is_relative()) urdf = repo_root / urdf;
    kin_.emplace(urdf, dofs_);
    object_ = readObject(field(doc, "object", ""));
    if (object_.mesh) {
      // core writes the resolved file and the scale from the file's unit to the hand's.
      const json& o = doc["object"];
      fs::path file = field(o, "file", "/object").get<std::string>();
      if (file.is_relative()) {
        std::error_code ec;
        file = fs::is_regular_file(repo_root / file, ec) ? repo_root / file : solution_dir / file;
      }
      const double scale = o.contains("scale") ? vec(o["scale"], "/object/scale", 1)[0] : 1.0;
      object_.mesh_scale = meshRadius(file, scale);
    }

    const json& p = field(doc, "problem", "");
    const int m = static_cast<int>(dofs_.size());
    K_q_ = vec(field(p, "joint_stiffness", "/problem"), "/problem/joint_stiffness", m);
    tau_min_ = vec(field(p, "torque_min", "/problem"), "/problem/torque_min", m);
    tau_max_ = vec(field(p, "torque_max", "/problem"), "/problem/torque_max", m);
    mu_ = vec(field(p, "friction", "/problem"), "/problem/friction");
    const int n = static_cast<int>(mu_.size());
    const json& models = field(p, "contact_model", "/problem");
    const json& stiff = field(p, "contact_stiffness", "/problem");
    const json& align = field(p, "align_normals", "/problem");
    for (int c = 0; c < n; ++c) {
      const auto cs = static_cast<std::size_t>(c);
      models_.push_back(models.is_array() ? models.at(cs).get<std::string>()
                                          : models.get<std::string>());
      stiffness_.push_back(vec(stiff.at(cs), "/problem/contact_stiffness/" + std::to_string(c)));
      align_.push_back(align.at(cs).get<bool>());
      nu_.push_back(p.contains("torsional_friction") ? p["torsional_friction"].at(cs).get<double>()
                                                     : 0.0);
    }
    if (p.contains("external_wrench")) {
      external_ = vec(p["external_wrench"], "/problem/external_wrench", 6);
    } else {
      external_ = VectorXd::Zero(6);
    }

    scales_.L = object_.scale();
    double k_max = 0.0;
    for (const auto& k : stiffness_) k_max = std::max(k_max, k.maxCoeff());
    scales_.F = std::max(k_max, 1e-12) * scales_.L;
    scales_.T = std::max(tau_max_.size() ? tau_max_.maxCoeff() : 1.0, 1e-12);
  }

  std::vector<CheckFailure> run() {
    const json& solutions = field(doc_, "solutions", "");
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      if (!field(solutions[i], "feasible", "/solutions/" + std::to_string(i)).get<bool>()) {
        continue;
      }
      index_ = static_cast<int>(i);
      try {
        checkSolution(solutions[i], "/solutions/" + std::to_string(i));
      } catch (const FileError& e) {
        add("file", 0.0, 0.0, e.what());
      } catch (const std::exception& e) {  // nlohmann type errors in a malformed entry
        add("file", 0.0, 0.0, e.what());
      }
    }
    return failures_;
  }

 private:
  void add(const std::string& constraint, double value, double tol, const std::string& detail) {
    failures_.push_back({index_, constraint, value, tol, detail});
  }
  void expect(const std::string& constraint, double value, double tol, const std::string& detail) {
    if (!(value <= tol)) add(constraint, value, tol, detail);  // NaN fails too.
  }

  Vector3d contactPoint(const std::string& link, const Vector3d& p_L, const VectorXd& q) const {
    return X_WP_ * (kin_->pose(link, q) * p_L);
  }

  void checkSolution(const json& s, const std::string& at) {
    const int m = static_cast<int>(dofs_.size());
    const double tol_L = 1e-6 * scales_.L, tol_F = 1e-6 * scales_.F, tol_T = 1e-6 * scales_.T;
    constexpr double kTolUnit = 1e-6;  // Unit vectors, radians.

    // Palm pose: a proper rigid transform.
    const json& P = field(s, "palm_pose", at);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      T.row(r) = vec(P.at(static_cast<std::size_t>(r)), at + "/palm_pose", 4).transpose();
    }
    const Matrix3d R = T.topLeftCorner<3, 3>();
    expect("palm pose", (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff(), kTolUnit,
           "R^T R - I");
    expect("palm pose", std::abs(R.determinant() - 1.0), kTolUnit, "det R - 1");
    expect("palm pose", (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff(), 0.0,
           "last row != (0 0 0 1)");
    X_WP_.matrix() = T;

    const VectorXd q_t = vec(field(s, "q_touching", at), at + "/q_touching", m);
    const VectorXd q_g = vec(field(s, "q_grasping", at), at + "/q_grasping", m);
    const VectorXd q_r = vec(field(s, "q_reference", at), at + "/q_reference", m);
    const VectorXd torques_file = vec(field(s, "torques", at), at + "/torques", m);

    // (4), (14): every limited URDF joint, mimic joints included.
    for (const auto& [name, j] : kin_->joints()) {
      if (!j.limited) continue;
      for (const auto& [q, group] :
           {std::pair{&q_t, "joint limits (4)"}, std::pair{&q_g, "joint limits (14)"}}) {
        const double v = kin_->value(j, *q);
        const double excess = std::max(j.lower - v, v - j.upper);
        expect(group, excess, kTolUnit,
               "joint " + name + " = " + num(v) + " outside [" + num(j.lower) + ", " +
                   num(j.upper) + "]");
      }
    }

    const json& contacts = field(s, "contacts", at);
    if (static_cast<Eigen::Index>(contacts.size()) != mu_.size()) {
      throw FileError(at + "/contacts: " + std::to_string(contacts.size()) +
                      " contacts, the problem has " + std::to_string(mu_.size()));
    }
    Vector3d sum_f = external_.head<3>(), sum_m = external_.tail<3>();
    VectorXd tau_contacts = VectorXd::Zero(m);
    std::vector<bool> moves_contact(static_cast<std::size_t>(m), false);
    // A grasp that also touches at a contact site (a phalanx, the palm) wraps the object: the
    // paper's tangent-plane test (3) is for fingertip grasps (docs/problem-format.md).
    bool wrapping = false;
    for (const json& c : contacts) wrapping = wrapping || c.contains("site");
    for (std::size_t ci = 0; ci < contacts.size(); ++ci) {
      const json& c = contacts[ci];
      const int ic = static_cast<int>(ci);
      const std::string cat = at + "/contacts/" + std::to_string(ci);
      const bool at_site = c.contains("site");
      const std::string who =
          "contact " + std::to_string(ci) + " (" +
          (at_site ? c["site"].get<std::string>() : c.value("finger", std::string("?"))) + ")";
      const bool plane_test = !wrapping;
      const std::string link = field(c, "link", cat).get<std::string>();
      if (!kin_->hasLink(link)) throw FileError(cat + "/link: " + link + " is not a URDF link");
      const Vector3d p_L = vec3(c, "local_point", cat);
      const Vector3d n_L = vec3(c, "local_normal", cat);
      const VectorXd gamma = vec(field(c, "gamma", cat), cat + "/gamma", object_.parameters());
      const Vector3d point = vec3(c, "point", cat), normal = vec3(c, "normal", cat);
      const Vector3d p_touch = vec3(c, "point_touching", cat);
      const Vector3d p_grasp = vec3(c, "point_grasping", cat);
      const Vector3d force = vec3(c, "force", cat), moment = vec3(c, "moment", cat);

      // (1) reachability, and the object point and normal from the checker's own formulas.
      std::vector<Vector3d> origins_t;
      const Isometry3d X_t = X_WP_ * kin_->pose(link, q_t, &origins_t);
      for (Vector3d& o : origins_t) o = X_WP_ * o;
      const Vector3d x_t = X_t * p_L;
      const json& regions = field(doc_, "problem", "").value("regions", json::array());
      object_.patch = ci < regions.size() && regions[ci].contains("patch")
                          ? regions[ci]["patch"].get<int>()
                          : 0;
      expect("reachability (1)", (x_t - point).norm(), tol_L, who + ": |FK(q_t) - point|");
      expect("reachability (1)", (x_t - p_touch).norm(), tol_L,
             who + ": |FK(q_t) - point_touching|");
      if (!object_.mesh) {
        const Vector3d s_gamma = object_.point(gamma);
        double normal_error = (object_.normal(s_gamma) - normal).norm();
        if (object_.superquadric) {
          // Near a coordinate plane a superquadric's normal turns like |x|^(2/e - 1): for an
          // exponent near 2 a point 1e-17 off the pole has its normal 4 degrees off. There
          // the normal is taken at the nearest point on the plane too, if within tol_L.
          for (int k = 0; k < 2; ++k) {
            const double quarter = 0.5 * std::numbers::pi;
            VectorXd g = gamma;
            g[k] = quarter * std::round(g[k] / quarter);
            const Vector3d s_plane = object_.point(g);
            if ((s_plane - s_gamma).norm() <= tol_L)
              normal_error = std::min(normal_error, (object_.normal(s_plane) - normal).norm());
          }
        }
        expect("reachability (1)", (s_gamma - point).norm(), tol_L, who + ": |s(gamma) - point|");
        expect("surface normal", normal_error, kTolUnit, who + ": |n(gamma) - normal|");
      }
      expect("surface normal", std::abs(normal.norm() - 1.0), kTolUnit, who + ": |normal| - 1");

      // (2) normal alignment; a site touches with its link's side and always aligns.
      if (align_[ci] || at_site) {
        expect("normal alignment (2)", (X_t.linear() * n_L + normal).norm(), kTolUnit,
               who + ": |R(q_t) local_normal + normal|");
      }

      // (3) the paper's test: joint origins outside the object and the contact's tangent
      // plane at q_t; at q_g outside the object except the distal joint(s), which the contact
      // spring may push in.
      const auto chain = kin_->chain(link);
      for (std::size_t k = 0; k < origins_t.size() && plane_test; ++k) {
        const std::string jn = who + ", joint " + chain[k]->name;
        expect("interpenetration (3)", -object_.outside(origins_t[k]), tol_L,
               jn + " origin inside the object at q_t");
        expect("interpenetration (3)", -(origins_t[k] - point).dot(normal), tol_L,
               jn + " origin beyond the tangent plane at q_t");
      }
      std::vector<Vector3d> origins_g;
      const Isometry3d X_g = X_WP_ * kin_->pose(link, q_g, &origins_g);
      std::size_t distal = chain.size();
      for (std::size_t k = 0; k < chain.size(); ++k) {
        if (chain[k]->type != UJoint::Type::kFixed) distal = k;
      }
      for (std::size_t k = 0; k < std::min(distal, origins_g.size()) && plane_test; ++k) {
        expect("interpenetration (3)", -object_.outside(X_WP_ * origins_g[k]), tol_L,
               who + ", joint " + chain[k]->name + " origin inside the object at q_g");
      }

      // Grasping point and the spring law f = K (x_g - x_t), K from the inward normal.
      const Vector3d x_g = X_g * p_L;
      expect("grasping point", (x_g - p_grasp).norm(), tol_L, who + ": |FK(q_g) - point_grasping|");
      const Vector3d n_in = -normal;
      Matrix3d tangent = Matrix3d::Identity() - n_in * n_in.transpose();
      if (object_.planar) tangent(2, 2) = 0.0;  // The plane's only tangent is in x-y.
      const VectorXd& k = stiffness_[ci];
      const std::string& model = models_[ci];
      const double k_t = (model == "PC" || k.size() < 2) ? 0.0 : k[1];
      const Matrix3d K = k[0] * n_in * n_in.transpose() + k_t * tangent;
      // A link no revolute joint moves (the palm) is held by the wrist: its force is whatever
      // balances the object, within its cone, and no spring's.
      bool rigid = true;
      for (const auto* joint : chain) rigid = rigid && joint->type == UJoint::Type::kFixed;
      if (rigid)
        expect("contact spring", (x_g - x_t).norm(), tol_L, who + ": a palm point moved");
      else
        expect("contact spring", (force - K * (x_g - x_t)).norm(), tol_F,
               who + ": |force - K (x_g - x_t)|");
      // Moments: none for PC/PCWF. For SF only the direction (about the normal) is checked;
      // its magnitude depends on how the solver measures the twist angle. A planar hand's
      // fingertip turns about the plane's normal z only, so its soft finger's torsion is
      // about z (the in-plane contact normal admits no twist).
      const Vector3d twist_axis = object_.planar ? Vector3d::UnitZ() : Vector3d(n_in);
      const double m_n = moment.dot(twist_axis);
      if (model == "SF") {
        expect("contact spring", (moment - m_n * twist_axis).norm(), tol_F * scales_.L,
               who + ": SF moment not about the " +
                   (object_.planar ? "plane's normal" : "contact normal"));
      } else {
        expect("contact spring", moment.norm(), tol_F * scales_.L, who + ": moment of a " + model);
      }

      // (10) friction cone.
      const double f_n = force.dot(n_in);
      if (!(f_n > 0.0)) add("friction cone (10)", -f_n, 0.0, who + ": f_n = " + num(f_n) + " <= 0");
      const double f_t = (force - f_n * n_in).norm();
      if (model == "PC") {
        expect("friction cone (10)", f_t, tol_F, who + ": tangential force of a PC");
      } else if (model == "PCWF") {
        expect("friction cone (10)", f_t - mu_[ic] * f_n, tol_F,
               who + ": |f_t| = " + num(f_t) + " > mu f_n = " + num(mu_[ic] * f_n));
      } else if (model == "SF") {
        expect("friction cone (10)", f_t / mu_[ic] + std::abs(m_n) / nu_[ci] - f_n, tol_F,
               who + ": |f_t|/mu + |m_n|/nu > f_n");
      } else {
        throw FileError("/problem/contact_model: unknown model " + model);
      }

      // (9) sums, moments about the world origin, arms at x_g.
      sum_f += force;
      sum_m += x_g.cross(force) + moment;

      // (13) J^T f by central differences of the checker's own FK, in the world frame.
      constexpr double h = 1e-6;
      for (int d = 0; d < m; ++d) {
        VectorXd qp = q_g, qm = q_g;
        qp[d] += h;
        qm[d] -= h;
        const Vector3d J_col =
            (contactPoint(link, p_L, qp) - contactPoint(link, p_L, qm)) / (2 * h);
        tau_contacts[d] += J_col.dot(force);
        // The dof moves this contact's finger when it moves the tip link at all.
        if (!(kin_->pose(link, qp).matrix() - kin_->pose(link, qm).matrix()).isZero(0.0))
          moves_contact[static_cast<std::size_t>(d)] = true;
        if (model == "SF") {
          const Matrix3d Rp = (X_WP_ * kin_->pose(link, qp)).linear();
          const Matrix3d Rm = (X_WP_ * kin_->pose(link, qm)).linear();
          const Eigen::AngleAxisd w(Rp * Rm.transpose());
          tau_contacts[d] += (w.angle() * w.axis() / (2 * h)).dot(moment);
        }
      }
    }
    expect("object equilibrium (9)", sum_f.norm(), tol_F, "|sum of forces + external force|");
    expect("object equilibrium (9)", sum_m.norm(), tol_F * scales_.L,
           "|sum of moments + external moment| (about the world origin)");

    const VectorXd tau = K_q_.cwiseProduct(q_r - q_g);
    for (int d = 0; d < m; ++d) {
      const std::string jn = "joint " + dofs_[static_cast<std::size_t>(d)];
      expect("hand equilibrium (13)", std::abs(tau[d] - tau_contacts[d]), tol_T,
             jn + ": K_q (q_r - q_g) = " + num(tau[d]) + ", J^T f = " + num(tau_contacts[d]));
      expect("torques", std::abs(torques_file[d] - tau[d]), tol_T,
             jn + ": torques = " + num(torques_file[d]) + ", K_q (q_r - q_g) = " + num(tau[d]));
      expect("torque max (15)", std::abs(tau[d]) - tau_max_[d], tol_T,
             jn + ": |tau| = " + num(std::abs(tau[d])) + " > " + num(tau_max_[d]));
      // A finger without a contact pushes on nothing: (16) binds the joints that move a
      // contact's finger (docs/problem-format.md, torque_limits); (13) holds for every joint,
      // so a free finger carries no torque.
      if (moves_contact[static_cast<std::size_t>(d)])
        expect("torque min (16)", tau_min_[d] - std::abs(tau[d]), tol_T,
               jn + ": |tau| = " + num(std::abs(tau[d])) + " < " + num(tau_min_[d]));
    }
    const double energy = 0.5 * (q_r - q_g).dot(tau);
    const double energy_file = field(s, "energy", at).get<double>();
    expect("energy (19)", std::abs(energy_file - energy), tol_T,
           "energy = " + num(energy_file) + ", 1/2 dq^T K_q dq = " + num(energy));
  }

  const json& doc_;
  std::vector<std::string> dofs_;
  std::optional<Kinematics> kin_;
  Object object_;
  VectorXd K_q_, tau_min_, tau_max_, mu_, external_;
  std::vector<std::string> models_;
  std::vector<VectorXd> stiffness_;
  std::vector<bool> align_;
  std::vector<double> nu_;
  Scales scales_;
  Isometry3d X_WP_ = Isometry3d::Identity();
  int index_ = -1;
  std::vector<CheckFailure> failures_;
};

}  // namespace

std::vector<CheckFailure> checkSolutionFile(const std::filesystem::path& solution,
                                            const std::filesystem::path& repo_root) {
  try {
    std::ifstream in(solution);
    if (!in) throw FileError("cannot read " + solution.string());
    const json doc = json::parse(in);
    Checker checker(doc, repo_root, solution.parent_path());
    return checker.run();
  } catch (const std::exception& e) {
    return {CheckFailure{-1, "file", 0.0, 0.0, solution.string() + ": " + e.what()}};
  }
}

std::string formatFailures(const std::vector<CheckFailure>& failures) {
  std::ostringstream out;
  out.precision(6);
  for (const CheckFailure& f : failures) {
    out << "solution " << f.solution << ": " << f.constraint << ": " << f.detail << " (violation "
        << f.value << ", tolerance " << f.tolerance << ")\n";
  }
  return out.str();
}

}  // namespace prehensile::checker
