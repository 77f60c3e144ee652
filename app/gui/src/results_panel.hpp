#pragma once
// The results of a solve: a sortable list of the distinct grasps with their quality measures
// (computed on a worker thread after the list is shown), a "rank by" choice, what to draw of
// the selected one, and its details (joints, per-finger forces and torques, and which
// constraints are tight or violated).

#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "prehensile/core/analysis/grasp_quality.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"
#include "prehensile/render/scene_builder.hpp"

class QCheckBox;
class QComboBox;
class QTableWidget;
class QTextBrowser;
class QToolButton;

namespace prehensile::gui {

class ResultsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ResultsPanel(QWidget* parent = nullptr);
  /// Stops the quality computation and waits for it.
  ~ResultsPanel() override;

  enum Column {
    kRank,
    kEnergy,
    kViolation,
    kClearance,
    kTorque,
    kEpsilon,
    kVolume,
    kStiffness,
    kRobustness,
    kFeasible,
    kStart,
    kColumns
  };

  /// Lists listedSolutions(result) for `problem`; nothing is selected afterwards.
  void setResult(const GraspProblem& problem, const SynthesisResult& result);
  void clear();
  /// The units in the column headers: the length unit of the hand the grasps are for.
  void setUnit(const QString& length_unit);
  /// Greys the list (the grasps were found for another problem than the one now edited).
  void setStale(bool stale);
  bool stale() const { return stale_; }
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

  /// The quality of listed solution `index` once computed (robustness arrives last).
  const std::optional<GraspQuality>& quality(int index) const { return qualities_.at(index); }
  /// True while quality measures are still being computed.
  bool qualityPending() const { return quality_pending_; }
  QualityMeasure rankBy() const;
  void setRankBy(QualityMeasure measure);
  /// Listed indices in rank order (rankSolutions with the measures known so far).
  std::vector<int> rankOrder() const;

  QTableWidget* table() const { return table_; }
  QComboBox* rankCombo() const { return rank_by_; }
  QTextBrowser* details() const { return details_; }
  /// Shows configuration `configuration` (touching 0, grasping 1, reference 2) alone.
  void solo(int configuration);
  QToolButton* soloButton(int i) const { return solo_[i]; }
  QCheckBox* toggle(int i) const {
    return toggles_[i];
  }  ///< touching, grasping, reference, forces, cones

 signals:
  void selectionChanged(int index);
  void sceneOptionsChanged();
  /// Every quality measure (robustness included) of the listed grasps is known.
  void qualitiesComputed();

 private:
  void startQualities(const GraspProblem& problem);
  void stopQualities();
  void qualityArrived(int generation, int index, const GraspQuality& quality);
  void updateRanks();
  void fillQualityCells(int row, int index);

  QTableWidget* table_ = nullptr;
  QComboBox* rank_by_ = nullptr;
  QTextBrowser* details_ = nullptr;
  QCheckBox* toggles_[5] = {};
  QToolButton* solo_[3] = {};
  bool soloing_ = false;
  std::vector<GraspSolution> solutions_;
  std::vector<std::optional<GraspQuality>> qualities_;
  bool filling_ = false;
  bool stale_ = false;
  bool quality_pending_ = false;
  int generation_ = 0;
  std::thread quality_thread_;
  std::shared_ptr<std::atomic<bool>> quality_cancel_;
};

/// The details of one grasp as HTML (also used by tests).
QString graspDetailsHtml(const GraspProblem& problem, const GraspSolution& solution);

}  // namespace prehensile::gui
