// Solution files: parseSolution on arbitrary text, as if read from the repository root, so
// that relative hand and mesh paths resolve as in the shipped files. What it accepts must
// keep the promises of solution_file.hpp. The same text, written to a file, also goes through
// readSolutionQualities (the "quality" objects).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "hand_checks.hpp"
#include "prehensile/core/analysis/quality_file.hpp"
#include "prehensile/core/io/solution_file.hpp"

namespace {

using namespace prehensile;

void checkSolution(const GraspProblem& p, const GraspSolution& s) {
  const HandModel& hand = *p.hand;
  const int m = hand.dofCount();
  fuzz::require(s.q_touching.size() == m && s.q_grasping.size() == m && s.q_reference.size() == m &&
                    s.torques.size() == m,
                "solution vectors have one entry per dof");
  const Eigen::Matrix3d R = s.X_WP.linear();
  fuzz::require((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-5,
                "the palm pose is a rotation");
  for (const SolvedContact& c : s.contacts) {
    fuzz::require(c.finger >= 0 && c.finger < hand.fingerCount(), "contact finger in range");
    fuzz::require(c.link >= 0 && c.link < static_cast<int>(hand.links.size()),
                  "contact link in range");
    fuzz::require(c.gamma_size >= 0 && c.gamma_size <= 2 && c.beta_size >= 0 && c.beta_size <= 2,
                  "parameter counts in range");
  }
}

void checkAccepted(const SolutionDocument& doc) {
  const GraspProblem& p = doc.problem;
  fuzz::require(p.hand && p.object, "an accepted solution file has a hand and an object");
  fuzz::checkHand(*p.hand);
  try {
    validate(p);
  } catch (const std::exception& e) {
    fuzz::finding(std::string("an accepted solution file's problem fails validate(): ") + e.what());
  }
  for (const GraspSolution& s : doc.result.solutions) checkSolution(p, s);
  if (doc.result.has_best_infeasible) checkSolution(p, doc.result.best_infeasible);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path origin = fuzz::dataDir() / "fuzz-solution.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectCleanRejection({origin.string()},
                             [&] { checkAccepted(parseSolution(text, origin)); });
  static const std::filesystem::path file = fuzz::scratchDir() / "fuzz-solution.json";
  fuzz::writeFile(file, text);
  fuzz::expectCleanRejection({file.string()}, [&] { readSolutionQualities(file); });
  return 0;
}
