#include "prehensile/core/optim/grasp_solution.hpp"

#include <iterator>
#include <string>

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

std::string stopReasonChoices() {
  std::string out;
  const std::size_t n = std::size(kStopReasons);
  for (std::size_t i = 0; i < n; ++i)
    out += std::string(i == 0 ? "" : i + 1 == n ? " or " : ", ") + '"' + kStopReasons[i].text + '"';
  return out;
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
