#pragma once
// The results of a solve: a sortable list of the distinct grasps, what to draw of the
// selected one, and its details (joints, per-finger forces and torques, and which
// constraints are tight or violated).

#include <QWidget>
#include <vector>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"
#include "prehensile/render/scene_builder.hpp"

class QCheckBox;
class QTableWidget;
class QTextBrowser;

namespace prehensile::gui {

class ResultsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ResultsPanel(QWidget* parent = nullptr);

  /// Lists listedSolutions(result) for `problem`; nothing is selected afterwards.
  void setResult(const GraspProblem& problem, const SynthesisResult& result);
  void clear();
  /// Index into the listed solutions (the list's own order, not the sorted rows), or -1.
  int selectedIndex() const;
  void select(int index);
  int count() const { return static_cast<int>(solutions_.size()); }
  const GraspSolution* solution(int index) const;
  /// Shows the details of `solution` (also for a grasp that is not in the list yet, such as
  /// the best one of a running solve); nullptr clears them.
  void showDetails(const GraspProblem& problem, const GraspSolution* solution);
  /// Which configurations, forces and cones to draw.
  render::GraspSceneOptions sceneOptions() const;

  QTableWidget* table() const { return table_; }
  QTextBrowser* details() const { return details_; }
  QCheckBox* toggle(int i) const {
    return toggles_[i];
  }  ///< touching, grasping, reference, forces, cones

 signals:
  void selectionChanged(int index);
  void sceneOptionsChanged();

 private:
  QTableWidget* table_ = nullptr;
  QTextBrowser* details_ = nullptr;
  QCheckBox* toggles_[5] = {};
  std::vector<GraspSolution> solutions_;
  bool filling_ = false;
};

/// The details of one grasp as HTML (also used by tests).
QString graspDetailsHtml(const GraspProblem& problem, const GraspSolution& solution);

}  // namespace prehensile::gui
