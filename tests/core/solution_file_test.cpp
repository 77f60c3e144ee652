// The solution file: every contract field of shared/spec/solution-format.md with its type and
// shape, the ordering rules, atomic writing and the read-back.

#include "prehensile/core/io/solution_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "prehensile/core/io/problem_file.hpp"
#include "support/result_fields.hpp"

namespace {

namespace fs = std::filesystem;
using namespace prehensile;
using nlohmann::json;

const fs::path kRoot = PREHENSILE_DATA_DIR;

GraspProblem example1() {
  return readProblemFile(kRoot / "resources/problems/example1.json", plugin::defaultHandRegistry(),
                         {{kRoot}});
}

GraspSolution solution(const GraspProblem& p, double energy, bool feasible, int start) {
  GraspSolution s;
  s.feasible = feasible;
  s.energy = energy;
  s.max_violation = feasible ? 1e-9 : 0.3;
  if (!feasible) s.violations.push_back({"torque min (16)", 0.2, "joint f1_j2: |tau| = 0.80 < 1"});
  s.X_WP.translation() = Eigen::Vector3d(0.1, -2.0, 0.0);
  s.X_WP.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const int m = p.hand->dofCount();
  s.q_touching = Eigen::VectorXd::LinSpaced(m, 0.1, 0.4);
  s.q_grasping = s.q_touching * 1.1;
  s.q_reference = s.q_touching * 1.5 + Eigen::VectorXd::Constant(m, 1.0 / 3.0);
  s.torques = p.joint_stiffness.cwiseProduct(s.q_reference - s.q_grasping);
  s.clearance = 0.05;
  s.clearance_grasping = -0.01;
  for (const ContactSpec& spec : p.contacts) {
    SolvedContact c;
    c.finger = spec.finger;
    c.link = p.hand->fingers[spec.finger].tip_link;
    c.p_T = Eigen::Vector3d(0, 1, 0);
    c.n_T = Eigen::Vector3d(0, 1, 0);
    c.gamma[0] = 1.2 + spec.finger;
    c.gamma_size = 1;
    c.point = Eigen::Vector3d(0.5, 0.4, 1e-13);  // Planar: z must come out exactly 0.
    c.normal = Eigen::Vector3d(0.6, 0.8, 0);
    c.point_touching = c.point;
    c.point_grasping = Eigen::Vector3d(0.45, 0.35, 0);
    c.force = Eigen::Vector3d(-0.3, -0.4, 0);
    s.contacts.push_back(c);
  }
  s.iterations = 57;
  s.solve_time_ms = 3.1;
  s.start_index = start;
  return s;
}

SynthesisResult result(const GraspProblem& p) {
  SynthesisResult r;
  // Out of order on purpose: the file must rank by energy.
  r.solutions.push_back(solution(p, 0.872, true, 5));
  r.solutions.push_back(solution(p, 0.766, true, 2));
  r.has_best_infeasible = true;
  r.best_infeasible = solution(p, 0.5, false, 9);
  r.stats = {64, 50, 2, 120.0, 2, 1, false};
  return r;
}

void expectNumberArray(const json& j, std::size_t n, const std::string& what) {
  ASSERT_TRUE(j.is_array()) << what;
  ASSERT_EQ(j.size(), n) << what;
  for (const auto& e : j) EXPECT_TRUE(e.is_number()) << what;
}

TEST(SolutionFile, ContractFields) {
  const GraspProblem p = example1();
  const json doc = json::parse(serializeSolution(p, result(p), kRoot));
  EXPECT_EQ(doc.at("format"), "prehensile-solution/1");

  const json& hand = doc.at("hand");
  EXPECT_EQ(hand.at("name"), "planar_two_finger");
  EXPECT_EQ(hand.at("description"), "hands/planar_two_finger/planar_two_finger.urdf");
  EXPECT_EQ(hand.at("sidecar"), "hands/planar_two_finger/planar_two_finger.hand.json");
  EXPECT_EQ(hand.at("length_unit"), "cm");
  EXPECT_EQ(hand.at("dofs"), json({"f1_j1", "f1_j2", "f2_j1", "f2_j2"}));

  EXPECT_EQ(doc.at("object"), json({{"type", "ellipse"}, {"semi_axes", {0.8, 0.7}}}));

  const json& prob = doc.at("problem");
  EXPECT_EQ(prob.at("contact_model"), "PCWF");
  expectNumberArray(prob.at("friction"), 2, "friction");
  expectNumberArray(prob.at("torsional_friction"), 2, "torsional_friction");
  expectNumberArray(prob.at("joint_stiffness"), 4, "joint_stiffness");
  ASSERT_EQ(prob.at("contact_stiffness").size(), 2u);
  for (const auto& k : prob.at("contact_stiffness")) expectNumberArray(k, 2, "contact_stiffness");
  expectNumberArray(prob.at("torque_min"), 4, "torque_min");
  EXPECT_EQ(prob.at("torque_min")[0], 0.5);
  expectNumberArray(prob.at("torque_max"), 4, "torque_max");
  EXPECT_EQ(prob.at("align_normals"), json({false, false}));
  ASSERT_EQ(prob.at("regions").size(), 2u);
  expectNumberArray(prob.at("regions")[0].at("lower"), 1, "regions lower");
  expectNumberArray(prob.at("external_wrench"), 6, "external_wrench");

  const json& sols = doc.at("solutions");
  ASSERT_EQ(sols.size(), 3u);
  const double energies[] = {0.766, 0.872, 0.5};
  for (std::size_t i = 0; i < 3; ++i) {
    const json& s = sols[i];
    SCOPED_TRACE(i);
    EXPECT_EQ(s.at("rank"), static_cast<int>(i));
    EXPECT_EQ(s.at("feasible"), i < 2);
    EXPECT_EQ(s.at("energy"), energies[i]);
    EXPECT_TRUE(s.at("max_violation").is_number());
    ASSERT_EQ(s.at("palm_pose").size(), 4u);
    for (const auto& row : s.at("palm_pose")) expectNumberArray(row, 4, "palm_pose row");
    EXPECT_EQ(s.at("palm_pose")[3], json({0.0, 0.0, 0.0, 1.0}));
    for (const char* key : {"q_touching", "q_grasping", "q_reference", "torques"}) {
      expectNumberArray(s.at(key), 4, key);
    }
    EXPECT_EQ(s.at("clearance"), 0.05);
    EXPECT_EQ(s.at("clearance_grasping"), -0.01);
    EXPECT_TRUE(s.at("violations").is_array());
    EXPECT_TRUE(s.at("iterations").is_number_integer());
    EXPECT_TRUE(s.at("solve_time_ms").is_number());
    EXPECT_TRUE(s.at("start_index").is_number_integer());
    ASSERT_EQ(s.at("contacts").size(), 2u);
    const json& c = s.at("contacts")[1];
    EXPECT_EQ(c.at("finger"), "f2");
    EXPECT_EQ(c.at("link"), "f2_l2");
    expectNumberArray(c.at("gamma"), 1, "gamma");
    for (const char* key : {"local_point", "local_normal", "point", "normal", "point_touching",
                            "point_grasping", "force", "moment"}) {
      expectNumberArray(c.at(key), 3, key);
    }
    EXPECT_EQ(c.at("point")[2], 0.0);
  }
  EXPECT_EQ(sols[0].at("start_index"), 2);
  EXPECT_EQ(sols[2].at("violations")[0].at("group"), "torque min (16)");
  EXPECT_EQ(sols[2].at("violations")[0].at("value"), 0.2);
  EXPECT_TRUE(sols[2].at("violations")[0].at("detail").is_string());

  const json& st = doc.at("stats");
  EXPECT_EQ(st.at("starts"), 64);
  EXPECT_EQ(st.at("feasible"), 50);
  EXPECT_EQ(st.at("distinct"), 2);
  EXPECT_EQ(st.at("wall_time_ms"), 120.0);
  EXPECT_EQ(st.at("threads"), 2);
  EXPECT_EQ(st.at("seed"), 1);
}

TEST(SolutionFile, AbsolutePathsOutsideTheRoot) {
  const GraspProblem p = example1();
  const json doc = json::parse(serializeSolution(p, {}, "/nonexistent/elsewhere"));
  const fs::path description = doc.at("hand").at("description").get<std::string>();
  EXPECT_TRUE(description.is_absolute());
  EXPECT_TRUE(doc.at("solutions").empty());
}

class SolutionFileIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("prehensile_solution_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SolutionFileIo, WritesAtomically) {
  const fs::path file = dir_ / "out.json";
  writeFileAtomically(file, "first");
  writeFileAtomically(file, "second\n");
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "second\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);  // No temporary left behind.
  try {
    writeFileAtomically(dir_ / "missing" / "out.json", "x");
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "missing" / "out.json").string()),
              std::string::npos)
        << e.what();
  }
}

TEST_F(SolutionFileIo, ReadsBack) {
  const GraspProblem p = example1();
  const SynthesisResult r = result(p);
  const std::string text = serializeSolution(p, r, kRoot);
  const fs::path file = dir_ / "solution.json";
  writeFileAtomically(file, text);

  const SolutionDocument doc = readSolutionFile(file);
  EXPECT_EQ(doc.problem.hand->name, "planar_two_finger");
  EXPECT_EQ(doc.problem.object->type(), "ellipse");
  ASSERT_EQ(doc.problem.contacts.size(), 2u);
  EXPECT_EQ(doc.problem.contacts[1].finger, 1);
  EXPECT_EQ(doc.problem.contacts[0].stiffness, p.contacts[0].stiffness);
  EXPECT_EQ(doc.problem.torque_min, p.torque_min);
  EXPECT_EQ(doc.problem.joint_stiffness, p.joint_stiffness);
  ASSERT_EQ(doc.result.solutions.size(), 2u);
  ASSERT_TRUE(doc.result.has_best_infeasible);
  EXPECT_FALSE(doc.result.best_infeasible.feasible);
  EXPECT_EQ(doc.result.best_infeasible.violations.size(), 1u);
  const GraspSolution& a = doc.result.solutions[0];
  const GraspSolution& b = r.solutions[1];  // Lowest energy.
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_TRUE(a.X_WP.matrix().isApprox(b.X_WP.matrix(), 0.0));
  EXPECT_EQ(a.q_touching, b.q_touching);
  EXPECT_EQ(a.q_reference, b.q_reference);
  EXPECT_EQ(a.torques, b.torques);
  EXPECT_EQ(a.start_index, 2);
  ASSERT_EQ(a.contacts.size(), 2u);
  EXPECT_EQ(a.contacts[1].link, b.contacts[1].link);
  EXPECT_EQ(a.contacts[1].gamma_size, 1);
  EXPECT_EQ(a.contacts[1].gamma[0], b.contacts[1].gamma[0]);
  EXPECT_EQ(a.contacts[1].force, b.contacts[1].force);
  EXPECT_EQ(doc.result.stats.starts, 64);
  // Writing the read document again gives the same text.
  EXPECT_EQ(serializeSolution(doc.problem, doc.result, kRoot), text);
}

TEST_F(SolutionFileIo, HandSelfClearanceRoundTrips) {
  // Computed values, "no such pair" (infinite: null in the file) and "not computed" (NaN:
  // no field) all come back as they were.
  const GraspProblem p = example1();
  SynthesisResult r = result(p);
  r.solutions[0].clearance_finger_finger = 0.125;
  r.solutions[0].clearance_finger_palm = std::numeric_limits<double>::infinity();
  const json doc = json::parse(serializeSolution(p, r, kRoot));
  // The file ranks by energy: the second solution given is the first written.
  const json& written = doc.at("solutions").at(1);
  EXPECT_EQ(written.at("clearance_finger_finger").get<double>(), 0.125);
  EXPECT_TRUE(written.at("clearance_finger_palm").is_null());
  EXPECT_FALSE(doc.at("solutions").at(0).contains("clearance_finger_finger"));
  const fs::path file = dir_ / "self_clearance.json";
  writeFileAtomically(file, doc.dump());
  const SolutionDocument back = readSolutionFile(file);
  const GraspSolution& b = back.result.solutions[1];
  EXPECT_EQ(b.clearance_finger_finger, 0.125);
  EXPECT_EQ(b.clearance_finger_palm, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(back.result.solutions[0].clearance_finger_finger));
  EXPECT_TRUE(std::isnan(back.result.solutions[0].clearance_finger_palm));
}

TEST_F(SolutionFileIo, SymmetricCopyNamesItsOriginalsRankInTheFile) {
  // The synthesis marks a copy by the original's index in its result; the file ranks by energy,
  // which swaps the two given here, so the mark must follow the original to its file rank.
  const GraspProblem p = example1();
  SynthesisResult r = result(p);
  r.solutions[0].symmetric_copy_of = 1;  // 0.872 marked as a copy of 0.766
  r.stats.symmetric_copies = 1;
  const json doc = json::parse(serializeSolution(p, r, kRoot));
  EXPECT_FALSE(doc.at("solutions").at(0).contains("symmetric_copy_of"));
  EXPECT_EQ(doc.at("solutions").at(1).at("symmetric_copy_of").get<int>(), 0);
  EXPECT_EQ(doc.at("stats").at("symmetric_copies").get<int>(), 1);
  const fs::path file = dir_ / "symmetric_copy.json";
  writeFileAtomically(file, doc.dump());
  const SolutionDocument back = readSolutionFile(file);
  EXPECT_EQ(back.result.solutions[0].symmetric_copy_of, -1);
  EXPECT_EQ(back.result.solutions[1].symmetric_copy_of, 0);
  EXPECT_EQ(back.result.stats.symmetric_copies, 1);
}

/// The message readSolutionFile refuses `file` with; "accepted" when it reads it.
std::string readError(const fs::path& file) {
  try {
    readSolutionFile(file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

TEST_F(SolutionFileIo, StopReasonRoundTripsAndIsChecked) {
  const GraspProblem p = example1();
  SynthesisResult r = result(p);
  r.best_infeasible.stop_reason = StopReason::kIterationLimit;
  r.stats.stopped_by_budget = 3;
  json doc = json::parse(serializeSolution(p, r, kRoot));
  const fs::path file = dir_ / "stop_reason.json";
  std::ofstream(file) << doc.dump();
  const SolutionDocument back = readSolutionFile(file);
  EXPECT_EQ(back.result.best_infeasible.stop_reason, StopReason::kIterationLimit);
  EXPECT_EQ(back.result.solutions[0].stop_reason, StopReason::kConverged);
  EXPECT_EQ(back.result.stats.stopped_by_budget, 3);
  EXPECT_EQ(doc["solutions"][0]["stop_reason"], "converged");
  doc["solutions"][1]["stop_reason"] = "tired";
  std::ofstream(file) << doc.dump();
  const std::string msg = readError(file);
  EXPECT_NE(msg.find("/solutions/1/stop_reason: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"iteration limit reached\""), std::string::npos) << msg;
}

TEST_F(SolutionFileIo, ReadErrorsNameFileAndField) {
  const GraspProblem p = example1();
  json doc = json::parse(serializeSolution(p, result(p), kRoot));
  doc["solutions"][1]["q_touching"] = {1, 2};
  const fs::path file = dir_ / "broken.json";
  std::ofstream(file) << doc.dump();
  const std::string msg = readError(file);
  EXPECT_NE(msg.find(file.string() + ": /solutions/1/q_touching: "), std::string::npos) << msg;
}

std::string joined(const std::vector<std::string>& fields) {
  std::string text;
  for (const std::string& f : fields) text += (text.empty() ? "" : ", ") + f;
  return text;
}

// result() with every field set (test_support::withEveryFieldSet), in energy order so that a
// solution file keeps it, its optimiser variables filled and its planar z exactly 0 (the
// writer zeroes the out-of-plane components of planar hands).
SynthesisResult everyField(const GraspProblem& p) {
  SynthesisResult r = result(p);
  std::swap(r.solutions[0], r.solutions[1]);
  for (GraspSolution& s : r.solutions) {
    s.y = Eigen::VectorXd::LinSpaced(9, -0.75, 1.25);
    s.y_palm_base = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
    for (SolvedContact& c : s.contacts) c.point.z() = c.point_touching.z() = 0.0;
  }
  return test_support::withEveryFieldSet(r);
}

TEST(ResultSet, KeepsEveryFieldOfEverySolution) {
  const GraspProblem p = example1();
  const SynthesisResult r = everyField(p);
  const SynthesisResult back = parseResultSet(serializeResultSet(p, r), "set.json", p);
  const std::vector<std::string> lost = test_support::resultDifferences(r, back);
  EXPECT_TRUE(lost.empty()) << "changed by the round trip: " << joined(lost);
  // The comparison sees a field that the round trip does change.
  SynthesisResult other = back;
  other.solutions[1].y_palm_base = Eigen::Matrix3d::Identity();
  EXPECT_EQ(test_support::resultDifferences(r, other),
            std::vector<std::string>{"solutions.1.y_palm_base"});
}

TEST_F(SolutionFileIo, TheSolutionFileKeepsWhatTheResultSetKeeps) {
  // Written by the same code: a solution file read back gives the result set's fields too,
  // the diagnosis included.
  const GraspProblem p = example1();
  const SynthesisResult r = everyField(p);
  const fs::path file = dir_ / "every_field.json";
  writeFileAtomically(file, serializeSolution(p, r, kRoot));
  const SynthesisResult back = readSolutionFile(file).result;
  const std::vector<std::string> lost = test_support::resultDifferences(r, back);
  EXPECT_TRUE(lost.empty()) << "changed by the solution file: " << joined(lost);
  const json doc = json::parse(serializeSolution(p, r, kRoot));
  const json set = json::parse(serializeResultSet(p, r));
  EXPECT_EQ(doc.at("stats"), set.at("stats"));
  EXPECT_EQ(doc.at("diagnosis"), set.at("diagnosis"));
  EXPECT_EQ(doc.at("stats"), json::parse(serializeStats(r.stats)));
  ASSERT_EQ(doc.at("solutions").size(), set.at("solutions").size());
  for (std::size_t i = 0; i < set.at("solutions").size(); ++i) {
    json with_quality = doc.at("solutions").at(i);
    with_quality.erase("quality");
    with_quality.erase("quality_error");
    EXPECT_EQ(with_quality, set.at("solutions").at(i)) << "solution " << i;
  }
}

TEST(ResultSet, ErrorsNameTheSetsPlaceInItsDocument) {
  const GraspProblem p = example1();
  json set = json::parse(serializeResultSet(p, result(p)));
  set["solutions"][0]["contacts"][1]["link"] = "no_such_link";
  try {
    parseResultSet(set.dump(), "session.json", p, "/results");
    FAIL() << "accepted a link the hand lacks";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("session.json: /results/solutions/0/contacts/1/link: "),
              std::string::npos)
        << e.what();
  }
  set = json::parse(serializeResultSet(p, result(p)));
  set["solutions"][1]["y_palm_base"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 2}};
  try {
    parseResultSet(set.dump(), "session.json", p, "/results");
    FAIL() << "accepted a base rotation that is no rotation";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/results/solutions/1/y_palm_base: expected a rotation"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
