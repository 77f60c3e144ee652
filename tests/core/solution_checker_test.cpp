// The independent solution checker must pass a grasp that satisfies the model and catch each
// constraint broken on its own. The valid grasp is built analytically here (planar 2R fingers,
// mirror symmetry), a second route to the checker's URDF forward kinematics.

#include "support/solution_checker.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using prehensile::checker::CheckFailure;
using prehensile::checker::checkSolutionFile;
using prehensile::checker::formatFailures;

constexpr double kPi = 3.14159265358979323846;

// The paper's Example 1 hand: bases at x = +-1, unit phalanges, f2 mirrored (axes along -z).
std::string planarUrdf(double f1_j1_upper = kPi / 2, double f1_j2_lower = -kPi / 2) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<robot name=\"planar_two_finger\">\n<link name=\"palm\"/>\n";
  const auto joint = [&](const std::string& name, const std::string& parent,
                         const std::string& child, const std::string& xyz, const std::string& axis,
                         double lower, double upper) {
    s += "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz +
         "\" rpy=\"0 0 0\"/><axis xyz=\"" + axis + "\"/><limit lower=\"" + std::to_string(lower) +
         "\" upper=\"" + std::to_string(upper) + "\" effort=\"10\" velocity=\"1\"/></joint>\n";
    s += "<link name=\"" + child + "\"/>\n";
  };
  joint("f1_j1", "palm", "f1_l1", "1 0 0", "0 0 1", 0.0, f1_j1_upper);
  joint("f1_j2", "f1_l1", "f1_l2", "0 1 0", "0 0 1", f1_j2_lower, kPi / 4);
  joint("f2_j1", "palm", "f2_l1", "-1 0 0", "0 0 -1", 0.0, kPi / 2);
  joint("f2_j2", "f2_l1", "f2_l2", "0 1 0", "0 0 -1", -kPi / 2, kPi / 4);
  return s + "</robot>\n";
}

json vec3(const Eigen::Vector2d& v) { return json::array({v.x(), v.y(), 0.0}); }

// A feasible grasp of the ellipse (0.8, 0.7): finger 1 touches at gamma = 2 pi - 0.3 (below
// the x axis, normal tilted towards the palm, so the joint origins clear the tangent plane),
// finger 2 at the mirror point; both tips are pushed in by d along -+x, so the two equal
// forces are collinear and horizontal: object equilibrium holds exactly.
json validDocument(const fs::path& urdf) {
  const double a = 0.8, b = 0.7, g = 2 * kPi - 0.3, d = 0.1;
  const Eigen::Vector2d p(a * std::cos(g), b * std::sin(g));
  const Eigen::Vector2d n = Eigen::Vector2d(std::cos(g) / a, std::sin(g) / b).normalized();

  // Touching: q1 chosen, q2 from the tip's x, palm height from the tip's y.
  const double q1t = 0.3;
  const double q2t = std::asin(1.0 - p.x() - std::sin(q1t)) - q1t;
  const double oy = std::cos(q1t) + std::cos(q1t + q2t);
  const double y0 = p.y() - oy;
  const Eigen::Vector2d base(1.0, y0);

  // Grasping: closed-form 2R inverse kinematics to the tip x_t - (d, 0), same elbow.
  const Eigen::Vector2d xg = p - Eigen::Vector2d(d, 0.0);
  const Eigen::Vector2d rel = xg - base;
  const double q2g = -std::acos((rel.squaredNorm() - 2.0) / 2.0);
  const double phi1 = std::atan2(rel.y(), rel.x()) - std::atan2(std::sin(q2g), 1 + std::cos(q2g));
  const double q1g = phi1 - kPi / 2;

  // Spring: isotropic k = 1, so f = x_g - x_t. Torques tau = J^T f, J columns z x (x - origin).
  const Eigen::Vector2d f = xg - p;
  const Eigen::Vector2d j2(base.x() - std::sin(q1g), base.y() + std::cos(q1g));
  const auto zcross = [](const Eigen::Vector2d& r, const Eigen::Vector2d& force) {
    return r.x() * force.y() - r.y() * force.x();
  };
  const double tau1 = zcross(xg - base, f), tau2 = zcross(xg - j2, f);
  // Finger 2 is the mirror image: same joint values, same torques.
  const Eigen::Vector4d qt(q1t, q2t, q1t, q2t), qg(q1g, q2g, q1g, q2g);
  const Eigen::Vector4d tau(tau1, tau2, tau1, tau2);
  const Eigen::Vector4d qr = qg + tau;  // K_q = I
  const double energy = 0.5 * tau.dot(qr - qg);

  const auto mirror = [](Eigen::Vector2d v) {
    v.x() = -v.x();
    return v;
  };
  const auto contact = [&](const std::string& finger, double gamma, bool mirrored) {
    const auto m = [&](const Eigen::Vector2d& v) { return vec3(mirrored ? mirror(v) : v); };
    return json{{"finger", finger},         {"link", finger + "_l2"},
                {"local_point", {0, 1, 0}}, {"local_normal", {0, 1, 0}},
                {"gamma", {gamma}},         {"point", m(p)},
                {"normal", m(n)},           {"point_touching", m(p)},
                {"point_grasping", m(xg)},  {"force", m(f)},
                {"moment", {0, 0, 0}}};
  };
  const auto vec4 = [](const Eigen::Vector4d& v) { return json::array({v[0], v[1], v[2], v[3]}); };

  json solution = {{"rank", 0},
                   {"feasible", true},
                   {"energy", energy},
                   {"max_violation", 0.0},
                   {"palm_pose", {{1, 0, 0, 0}, {0, 1, 0, y0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},
                   {"q_touching", vec4(qt)},
                   {"q_grasping", vec4(qg)},
                   {"q_reference", vec4(qr)},
                   {"torques", vec4(tau)},
                   {"clearance", 0.05},
                   {"contacts", {contact("f1", g, false), contact("f2", 3 * kPi - g, true)}},
                   {"iterations", 1},
                   {"solve_time_ms", 0.1}};
  // An infeasible entry full of nonsense: the checker must leave it alone.
  json infeasible = solution;
  infeasible["rank"] = 1;
  infeasible["feasible"] = false;
  infeasible["energy"] = 1e9;
  infeasible["q_touching"] = {3, 3, 3, 3};

  return {{"format", "prehensile-solution/1"},
          {"hand",
           {{"name", "planar_two_finger"},
            {"description", urdf.string()},
            {"length_unit", "cm"},
            {"dofs", {"f1_j1", "f1_j2", "f2_j1", "f2_j2"}}}},
          {"object", {{"type", "ellipse"}, {"semi_axes", {a, b}}}},
          {"problem",
           {{"contact_model", "PCWF"},
            {"friction", {0.5, 0.5}},
            {"joint_stiffness", {1, 1, 1, 1}},
            {"contact_stiffness", {{1, 1}, {1, 1}}},
            {"torque_min", {0.05, 0.05, 0.05, 0.05}},
            {"torque_max", {10, 10, 10, 10}},
            {"align_normals", {false, false}},
            {"external_wrench", {0, 0, 0, 0, 0, 0}}}},
          {"solutions", {solution, infeasible}},
          {"stats", {{"starts", 1}, {"feasible", 1}, {"distinct", 1}}}};
}

class SolutionCheckerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prehensile_checker_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    urdf_ = dir_ / "planar_two_finger.urdf";
    writeUrdf(planarUrdf());
  }
  void TearDown() override { fs::remove_all(dir_); }

  void writeUrdf(const std::string& text) { std::ofstream(urdf_) << text; }

  std::vector<CheckFailure> check(const json& doc) {
    const fs::path file = dir_ / "solution.json";
    std::ofstream(file) << doc.dump(2);
    return checkSolutionFile(file, dir_);
  }

  // The constraint groups reported, for "caught with the right name" assertions.
  static std::set<std::string> groups(const std::vector<CheckFailure>& failures) {
    std::set<std::string> out;
    for (const auto& f : failures) out.insert(f.constraint);
    return out;
  }

  fs::path dir_, urdf_;
};

TEST_F(SolutionCheckerTest, PassesAValidGrasp) {
  const auto failures = check(validDocument(urdf_));
  EXPECT_TRUE(failures.empty()) << formatFailures(failures);
}

TEST_F(SolutionCheckerTest, AcceptsARelativeUrdfPath) {
  json doc = validDocument(urdf_);
  doc["hand"]["description"] = urdf_.filename().string();
  const auto failures = check(doc);
  EXPECT_TRUE(failures.empty()) << formatFailures(failures);
}

// Each corruption breaks one thing; the named group must be among the failures, and for
// those that break nothing else it must be the only one.
struct Corruption {
  std::string name;
  std::function<void(json&)> apply;
  std::string group;
  bool only;
};

TEST_F(SolutionCheckerTest, CatchesEachBrokenConstraint) {
  const std::vector<Corruption> cases = {
      {"moved contact point", [](json& d) { d["solutions"][0]["contacts"][0]["point"][1] = -0.19; },
       "reachability (1)", false},
      {"external wrench breaks equilibrium",
       [](json& d) { d["problem"]["external_wrench"][0] = 0.05; }, "object equilibrium (9)", true},
      {"friction too low for the force",
       [](json& d) {
         d["problem"]["friction"] = {0.3, 0.3};
       },
       "friction cone (10)", true},
      {"wrong energy",
       [](json& d) {
         d["solutions"][0]["energy"] = d["solutions"][0]["energy"].get<double>() + 0.01;
       },
       "energy (19)", true},
      {"torque below tau_min",
       [](json& d) {
         d["problem"]["torque_min"] = {0.15, 0.15, 0.15, 0.15};
       },
       "torque min (16)", true},
      {"torque above tau_max",
       [](json& d) {
         d["problem"]["torque_max"] = {10, 0.09, 10, 10};
       },
       "torque max (15)", true},
      {"torques field inconsistent", [](json& d) { d["solutions"][0]["torques"][2] = 1.0; },
       "torques", true},
      {"reference configuration off",
       [](json& d) {
         d["solutions"][0]["q_reference"][1] =
             d["solutions"][0]["q_reference"][1].get<double>() + 0.01;
       },
       "hand equilibrium (13)", false},
      {"force not from the spring",
       [](json& d) { d["solutions"][0]["contacts"][1]["force"][0] = 0.2; }, "contact spring",
       false},
      {"tangential force beyond the cone",
       [](json& d) { d["solutions"][0]["contacts"][0]["force"][1] = 0.5; }, "friction cone (10)",
       false},
      {"grasping point moved",
       [](json& d) { d["solutions"][0]["contacts"][0]["point_grasping"][0] = 0.0; },
       "grasping point", true},
      {"palm pose not rigid", [](json& d) { d["solutions"][0]["palm_pose"][0][0] = 1.1; },
       "palm pose", false},
      {"normal alignment demanded",
       [](json& d) {
         d["problem"]["align_normals"] = {true, false};
       },
       "normal alignment (2)", true},
      {"object grown over the fingers",
       [](json& d) {
         d["object"]["semi_axes"] = {0.8, 3.0};
       },
       "interpenetration (3)", false},
      {"wrong object normal",
       [](json& d) {
         d["solutions"][0]["contacts"][1]["normal"] = {-1, 0, 0};
       },
       "surface normal", false},
  };
  for (const Corruption& c : cases) {
    json doc = validDocument(urdf_);
    c.apply(doc);
    const auto failures = check(doc);
    const auto found = groups(failures);
    EXPECT_TRUE(found.count(c.group)) << c.name << ": expected " << c.group << ", got\n"
                                      << formatFailures(failures);
    if (c.only) {
      EXPECT_EQ(found.size(), 1u) << c.name << ":\n" << formatFailures(failures);
    }
    for (const auto& f : failures) EXPECT_EQ(f.solution, 0) << c.name;
  }
}

TEST_F(SolutionCheckerTest, CatchesJointLimitsFromTheUrdf) {
  // q_t = (0.3, -0.36, ...), q_g = (0.304, -0.27, ...): a lower bound of -0.3 on f1_j2 cuts
  // only q_t, an upper bound of 0.302 on f1_j1 only q_g.
  writeUrdf(planarUrdf(kPi / 2, -0.3));
  auto found = groups(check(validDocument(urdf_)));
  EXPECT_EQ(found, std::set<std::string>{"joint limits (4)"});

  writeUrdf(planarUrdf(0.302, -kPi / 2));
  found = groups(check(validDocument(urdf_)));
  EXPECT_EQ(found, std::set<std::string>{"joint limits (14)"});
}

TEST_F(SolutionCheckerTest, ReportsAnUnreadableFile) {
  json doc = validDocument(urdf_);
  doc["hand"]["description"] = (dir_ / "missing.urdf").string();
  const auto failures = check(doc);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].constraint, "file");
  EXPECT_EQ(failures[0].solution, -1);
  EXPECT_NE(failures[0].detail.find("missing.urdf"), std::string::npos) << failures[0].detail;
}

}  // namespace
