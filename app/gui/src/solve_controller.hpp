#pragma once
// Runs synthesizeGrasps on a background thread. The solver reports from its worker threads;
// every report is copied and delivered to the GUI thread through queued invocations, so the
// slots connected to these signals always run on the GUI thread.

#include <QObject>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile::gui {

class SolveController : public QObject {
  Q_OBJECT

 public:
  explicit SolveController(QObject* parent = nullptr);
  /// Cancels a running solve and waits for it (the cancel flag stops it within a second).
  ~SolveController() override;

  bool running() const { return running_; }
  /// Starts a solve of a copy of `problem`. @pre !running(). Validation errors come back
  /// through failed().
  void start(const GraspProblem& problem);
  /// Asks the running solve to stop; finished() follows with what was found.
  void cancel();
  /// Milliseconds from the last cancel() to the solver returning (-1 when not cancelled).
  double lastCancelLatencyMs() const { return cancel_latency_ms_; }

 signals:
  void started(int starts_total);
  void progressed(int starts_done, int starts_total, int feasible, double best_energy);
  /// A new best feasible grasp was found (a copy; valid after the call).
  void bestFound(const prehensile::GraspSolution& best);
  void finished(const prehensile::SynthesisResult& result);
  void failed(const QString& message);

 private:
  void join();

  std::thread thread_;
  std::shared_ptr<std::atomic<bool>> cancel_;
  bool running_ = false;
  std::chrono::steady_clock::time_point cancel_time_;
  bool cancel_requested_ = false;
  double cancel_latency_ms_ = -1.0;
};

}  // namespace prehensile::gui
