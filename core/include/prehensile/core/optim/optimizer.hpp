#pragma once
// A smooth nonlinear program and the optimisers that solve it. The formulation
// (KinestaticProblem, and the stages of the initialisation) is kept apart from the method
// (NLopt SLSQP or AUGLAG), as Drake separates MathematicalProgram from its solvers.

#include <Eigen/Core>
#include <atomic>
#include <limits>
#include <memory>
#include <string>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

/// min f(y) s.t. c_eq(y) = 0, c_in(y) <= 0, lb <= y <= ub, with gradients.
class SmoothProgram {
 public:
  virtual ~SmoothProgram() = default;
  virtual int variableCount() const = 0;
  virtual int equalityCount() const = 0;
  virtual int inequalityCount() const = 0;
  virtual const Eigen::VectorXd& lowerBounds() const = 0;
  virtual const Eigen::VectorXd& upperBounds() const = 0;
  virtual double objective(const Eigen::VectorXd& y, Eigen::VectorXd* grad) = 0;
  virtual void equalities(const Eigen::VectorXd& y, Eigen::VectorXd& c, Eigen::MatrixXd* jac) = 0;
  virtual void inequalities(const Eigen::VectorXd& y, Eigen::VectorXd& c, Eigen::MatrixXd* jac) = 0;
};

struct OptimizeOptions {
  int max_evaluations = 400;
  double max_seconds = 5.0;
  double xtol_rel = 1e-10;
  double ftol_rel = 1e-12;
  double constraint_tolerance = 1e-8;  ///< On the program's (scaled) rows.
  /// Stop once the objective is at or below this (NLopt's stopval); -inf: never.
  double stop_value = -std::numeric_limits<double>::infinity();
  const std::atomic<bool>* cancel = nullptr;  ///< Stops the run when set.
};

struct OptimizeResult {
  Eigen::VectorXd y;
  double objective = 0.0;
  int evaluations = 0;
  bool cancelled = false;
  StopReason stop = StopReason::kConverged;
  std::string status;  ///< The method's own termination reason.
};

/// Public non-virtual entry, private virtual backend (one factory per method).
class GraspOptimizer {
 public:
  virtual ~GraspOptimizer() = default;
  /// Minimises `program` from y0 (clamped into the bounds).
  OptimizeResult minimize(SmoothProgram& program, const Eigen::VectorXd& y0,
                          const OptimizeOptions& options);
  virtual std::string name() const = 0;

 private:
  virtual OptimizeResult doMinimize(SmoothProgram& program, const Eigen::VectorXd& y0,
                                    const OptimizeOptions& options) = 0;
};

/// NLopt's LD_SLSQP, or LD_AUGLAG with LD_LBFGS inner solves.
std::unique_ptr<GraspOptimizer> makeNloptOptimizer(OptimizerMethod method);

}  // namespace prehensile
