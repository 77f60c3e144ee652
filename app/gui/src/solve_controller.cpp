#include "solve_controller.hpp"

#include <QMetaObject>
#include <QPointer>
#include <cmath>
#include <exception>
#include <mutex>

#include "prehensile/core/optim/grasp_synthesis.hpp"

namespace prehensile::gui {

SolveController::SolveController(QObject* parent) : QObject(parent) {}

SolveController::~SolveController() {
  if (cancel_) cancel_->store(true);
  join();
}

void SolveController::join() {
  if (thread_.joinable()) thread_.join();
}

void SolveController::start(const GraspProblem& problem) {
  if (running_) return;
  join();  // the previous run's thread has delivered finished() but may still be exiting
  running_ = true;
  cancel_requested_ = false;
  cancel_latency_ms_ = -1.0;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  emit started(problem.solver.starts);
  QPointer<SolveController> self(this);
  thread_ = std::thread([self, problem, cancel = cancel_] {
    // Progress arrives concurrently from the solver's pool; the mutex orders the "is this a
    // new best" test so bestFound() only fires for improvements.
    auto mutex = std::make_shared<std::mutex>();
    auto best = std::make_shared<double>(std::nan(""));
    SynthesisOptions options;
    options.cancel = cancel.get();
    options.progress = [self, mutex, best](const SynthesisProgress& p) {
      std::shared_ptr<GraspSolution> improved;
      {
        std::lock_guard lock(*mutex);
        if (p.latest_best && p.feasible > 0 && (std::isnan(*best) || p.best_energy < *best)) {
          *best = p.best_energy;
          improved = std::make_shared<GraspSolution>(*p.latest_best);
        }
      }
      const int done = p.starts_done, total = p.starts_total, feasible = p.feasible;
      const double energy = p.best_energy;
      QMetaObject::invokeMethod(
          self.data(),
          [self, done, total, feasible, energy, improved] {
            if (!self || !self->running_) return;
            emit self->progressed(done, total, feasible, energy);
            if (improved) emit self->bestFound(*improved);
          },
          Qt::QueuedConnection);
    };
    std::shared_ptr<SynthesisResult> result;
    QString error;
    try {
      result = std::make_shared<SynthesisResult>(synthesizeGrasps(problem, options));
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    const auto stopped = std::chrono::steady_clock::now();
    QMetaObject::invokeMethod(
        self.data(),
        [self, result, error, stopped] {
          if (!self) return;
          self->running_ = false;
          if (self->cancel_requested_) {
            self->cancel_latency_ms_ =
                std::chrono::duration<double, std::milli>(stopped - self->cancel_time_).count();
          }
          if (result) {
            emit self->finished(*result);
          } else {
            emit self->failed(error);
          }
        },
        Qt::QueuedConnection);
  });
}

void SolveController::cancel() {
  if (!running_ || !cancel_) return;
  if (!cancel_requested_) cancel_time_ = std::chrono::steady_clock::now();
  cancel_requested_ = true;
  cancel_->store(true);
}

}  // namespace prehensile::gui
