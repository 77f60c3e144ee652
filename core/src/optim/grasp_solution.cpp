#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

namespace {
constexpr struct {
  StopReason reason;
  const char* text;
} kStopReasons[] = {
    {StopReason::kConverged, "converged"},
    {StopReason::kIterationLimit, "iteration limit reached"},
    {StopReason::kTimeLimit, "time limit reached"},
    {StopReason::kCancelled, "cancelled"},
    {StopReason::kFailed, "optimiser failure"},
};
}  // namespace

const char* toString(StopReason r) {
  for (const auto& e : kStopReasons)
    if (e.reason == r) return e.text;
  return "converged";
}

bool parseStopReason(const std::string& text, StopReason& out) {
  for (const auto& e : kStopReasons)
    if (text == e.text) {
      out = e.reason;
      return true;
    }
  return false;
}

}  // namespace prehensile
