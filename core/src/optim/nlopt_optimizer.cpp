// NLopt backends (C API; the Debian C build has SLSQP and AUGLAG).
#include <nlopt.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "prehensile/core/optim/optimizer.hpp"

namespace prehensile {

OptimizeResult GraspOptimizer::minimize(SmoothProgram& program, const Eigen::VectorXd& y0,
                                        const OptimizeOptions& options) {
  if (y0.size() != program.variableCount())
    throw std::invalid_argument("optimizer: initial guess has the wrong size");
  const Eigen::VectorXd y = y0.cwiseMax(program.lowerBounds()).cwiseMin(program.upperBounds());
  return doMinimize(program, y, options);
}

namespace {

struct CallbackData {
  SmoothProgram* program = nullptr;
  const std::atomic<bool>* cancel = nullptr;
  nlopt_opt opt = nullptr;
  int evaluations = 0;
  Eigen::VectorXd y, c, g;
  Eigen::MatrixXd jac;
};

void checkCancel(CallbackData& d) {
  if (d.cancel && d.cancel->load(std::memory_order_relaxed)) nlopt_force_stop(d.opt);
}

double objectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  auto& d = *static_cast<CallbackData*>(data);
  ++d.evaluations;
  checkCancel(d);
  d.y = Eigen::Map<const Eigen::VectorXd>(x, n);
  if (grad) {
    const double f = d.program->objective(d.y, &d.g);
    Eigen::Map<Eigen::VectorXd>(grad, n) = d.g;
    return f;
  }
  return d.program->objective(d.y, nullptr);
}

template <bool kEquality>
void constraintCallback(unsigned m, double* result, unsigned n, const double* x, double* grad,
                        void* data) {
  auto& d = *static_cast<CallbackData*>(data);
  d.y = Eigen::Map<const Eigen::VectorXd>(x, n);
  if (kEquality)
    d.program->equalities(d.y, d.c, grad ? &d.jac : nullptr);
  else
    d.program->inequalities(d.y, d.c, grad ? &d.jac : nullptr);
  Eigen::Map<Eigen::VectorXd>(result, m) = d.c;
  if (grad) {
    // NLopt wants row-major m x n.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) =
        d.jac;
  }
}

const char* resultText(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval reached";
    case NLOPT_FTOL_REACHED:
      return "ftol reached";
    case NLOPT_XTOL_REACHED:
      return "xtol reached";
    case NLOPT_MAXEVAL_REACHED:
      return "evaluation budget reached";
    case NLOPT_MAXTIME_REACHED:
      return "time budget reached";
    case NLOPT_FAILURE:
      return "failure";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited";
    case NLOPT_FORCED_STOP:
      return "stopped";
    default:
      break;
  }
  return "unknown";
}

class NloptOptimizer final : public GraspOptimizer {
 public:
  explicit NloptOptimizer(OptimizerMethod method) : method_(method) {}
  std::string name() const override {
    return method_ == OptimizerMethod::kSlsqp ? "NLopt SLSQP" : "NLopt AUGLAG (LBFGS)";
  }

 private:
  OptimizeResult doMinimize(SmoothProgram& program, const Eigen::VectorXd& y0,
                            const OptimizeOptions& options) override {
    const unsigned n = static_cast<unsigned>(program.variableCount());
    nlopt_opt opt =
        nlopt_create(method_ == OptimizerMethod::kSlsqp ? NLOPT_LD_SLSQP : NLOPT_LD_AUGLAG, n);
    nlopt_opt local = nullptr;
    if (!opt) throw std::runtime_error("optimizer: NLopt could not create the optimiser");
    CallbackData data;
    data.program = &program;
    data.cancel = options.cancel;
    data.opt = opt;
    if (method_ == OptimizerMethod::kAuglag) {
      local = nlopt_create(NLOPT_LD_LBFGS, n);
      nlopt_set_xtol_rel(local, options.xtol_rel);
      nlopt_set_ftol_rel(local, options.ftol_rel);
      nlopt_set_maxeval(local, options.max_evaluations);
      nlopt_set_local_optimizer(opt, local);
    }
    nlopt_set_lower_bounds(opt, program.lowerBounds().data());
    nlopt_set_upper_bounds(opt, program.upperBounds().data());
    nlopt_set_min_objective(opt, objectiveCallback, &data);
    const unsigned me = static_cast<unsigned>(program.equalityCount());
    const unsigned mi = static_cast<unsigned>(program.inequalityCount());
    std::vector<double> tol_e(me, options.constraint_tolerance),
        tol_i(mi, options.constraint_tolerance);
    if (me) nlopt_add_equality_mconstraint(opt, me, constraintCallback<true>, &data, tol_e.data());
    if (mi)
      nlopt_add_inequality_mconstraint(opt, mi, constraintCallback<false>, &data, tol_i.data());
    nlopt_set_xtol_rel(opt, options.xtol_rel);
    nlopt_set_ftol_rel(opt, options.ftol_rel);
    nlopt_set_maxeval(opt, options.max_evaluations);
    if (std::isfinite(options.stop_value)) nlopt_set_stopval(opt, options.stop_value);
    if (options.max_seconds > 0) nlopt_set_maxtime(opt, options.max_seconds);

    std::vector<double> x(y0.data(), y0.data() + n);
    double f = 0;
    const nlopt_result r = nlopt_optimize(opt, x.data(), &f);
    OptimizeResult out;
    out.y = Eigen::Map<Eigen::VectorXd>(x.data(), n);
    out.objective = f;
    out.evaluations = data.evaluations;
    out.cancelled = r == NLOPT_FORCED_STOP && options.cancel && options.cancel->load();
    out.status = resultText(r);
    switch (r) {
      case NLOPT_MAXEVAL_REACHED:
        out.stop = StopReason::kIterationLimit;
        break;
      case NLOPT_MAXTIME_REACHED:
        out.stop = StopReason::kTimeLimit;
        break;
      case NLOPT_FORCED_STOP:
        out.stop = out.cancelled ? StopReason::kCancelled : StopReason::kFailed;
        break;
      default:
        out.stop = r < 0 ? StopReason::kFailed : StopReason::kConverged;
        break;
    }
    if (local) nlopt_destroy(local);
    nlopt_destroy(opt);
    return out;
  }

  OptimizerMethod method_;
};

}  // namespace

std::unique_ptr<GraspOptimizer> makeNloptOptimizer(OptimizerMethod method) {
  return std::make_unique<NloptOptimizer>(method);
}

}  // namespace prehensile
