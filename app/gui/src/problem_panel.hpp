#pragma once
// The problem editor: hand, object, per-finger contacts, joint springs and torque limits, and
// the search settings. The widgets are the editing state: every edit rebuilds a candidate
// problem from them, checks each field (the message goes next to it, the field turns red)
// and then core's validate(); only a problem that passes replaces problem() and emits edited().

#include <QWidget>

#include "prehensile/core/optim/grasp_problem.hpp"

class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace prehensile::gui {

class HandCatalog;

class ProblemPanel : public QWidget {
  Q_OBJECT

 public:
  ProblemPanel(const HandCatalog& catalog, QWidget* parent = nullptr);

  /// Shows `problem` (which must pass validate()) and makes it current; emits no edited().
  void setProblem(const GraspProblem& problem);
  /// The last problem that passed every check.
  const GraspProblem& problem() const { return problem_; }
  bool hasErrors() const { return !errors_.isEmpty(); }
  /// Every current field message, one per line.
  QString errorText() const { return errors_.join('\n'); }
  /// A problem for this hand with its defaults and an object that suits it.
  static GraspProblem defaultProblem(std::shared_ptr<const HandModel> hand);

  // For tests and the main window.
  QComboBox* handCombo() const { return hand_combo_; }
  QComboBox* objectTypeCombo() const { return object_type_; }
  QTableWidget* contactTable() const { return contacts_; }
  QTableWidget* jointTable() const { return joints_; }
  QSpinBox* startsSpin() const { return starts_; }
  QSpinBox* threadsSpin() const { return threads_; }
  QSpinBox* seedSpin() const { return seed_; }

  enum ContactColumn {
    kUse,
    kModel,
    kFriction,
    kAlign,
    kWhole,
    kPatch,
    kLower,
    kUpper,
    kStiffness
  };
  enum JointColumn { kJointStiffness = 1, kTorqueMin, kTorqueMax };

 signals:
  /// The problem changed through the widgets; `what` names the edit (for undo).
  void edited(const QString& what, const prehensile::GraspProblem& before,
              const prehensile::GraspProblem& after);
  void validityChanged(bool valid);

 private:
  void fillHandCombo();
  void fillObject();
  void fillContacts();
  void fillJoints();
  void handChosen();
  void objectTypeChosen();
  /// Rebuilds the candidate from the widgets and commits it when every check passes.
  void rebuild(const QString& what);
  void setFieldErrors(QLabel* label, const QStringList& messages);

  const HandCatalog& catalog_;
  GraspProblem problem_;
  std::vector<ContactSpec> row_base_;  // per finger: fields the table does not show
  QStringList errors_;
  bool filling_ = false;  // widgets being filled from a problem: their signals are no edits

  QComboBox* hand_combo_ = nullptr;
  QLabel* hand_info_ = nullptr;
  QComboBox* object_type_ = nullptr;
  QFormLayout* dims_form_ = nullptr;
  std::vector<std::pair<std::string, QLineEdit*>> dims_;
  QLabel* object_error_ = nullptr;
  QTableWidget* contacts_ = nullptr;
  QLabel* contact_error_ = nullptr;
  QTableWidget* joints_ = nullptr;
  QLabel* joint_error_ = nullptr;
  QSpinBox* starts_ = nullptr;
  QSpinBox* threads_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QLabel* problem_error_ = nullptr;
};

/// Shortest text that reads back to exactly `v` (so re-reading untouched fields changes nothing).
QString formatNumber(double v);

}  // namespace prehensile::gui
