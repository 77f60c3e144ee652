#pragma once
// The problem editor: hand, object, per-finger contacts, joint springs and torque limits, and
// the search settings. The widgets are the editing state: every edit rebuilds a candidate
// problem from them, checks each field (the message goes next to it, the field turns red)
// and then core's validate(); only a problem that passes replaces problem() and emits edited().

#include <QWidget>
#include <map>
#include <optional>

#include "picking.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QSlider;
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

  /// The finger whose region a click on the object sets, or -1 (picking off).
  int pickFinger() const;
  void setPickFinger(int finger);
  /// Region size of the next pick, hand length unit (a patch radius for a mesh, the
  /// half-size of the parameter box for a parametric object).
  double pickRadius() const;
  void setPickRadius(double radius);
  /// Sets finger `finger`'s region around `hit` (see picking.hpp) with pickRadius(), ticks the
  /// finger and emits edited(); false (with the message shown) when the region is refused.
  bool applyPick(int finger, const SurfaceHit& hit);
  /// Shows problem() again, taking back text that was refused (undo of a refused edit).
  void revertRefused() { setProblem(problem_); }
  /// Renames the current problem (the window names it after its hand and object).
  void setProblemName(const std::string& name) { problem_.name = name; }
  /// Message of the last refused pick.
  QString pickError() const { return pick_error_; }

  // For tests and the main window.
  QComboBox* handCombo() const { return hand_combo_; }
  QComboBox* objectTypeCombo() const { return object_type_; }
  QTableWidget* contactTable() const { return contacts_; }
  QTableWidget* jointTable() const { return joints_; }
  QSpinBox* startsSpin() const { return starts_; }
  QSpinBox* threadsSpin() const { return threads_; }
  QSpinBox* seedSpin() const { return seed_; }
  QComboBox* pickFingerCombo() const { return pick_finger_; }
  QDoubleSpinBox* pickRadiusSpin() const { return pick_radius_; }
  QComboBox* meshUnitCombo() const { return mesh_unit_; }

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

 protected:
  /// Spin boxes, combo boxes and sliders take the wheel only when focused, so that the wheel
  /// scrolls the panel instead of changing the field under the cursor.
  bool eventFilter(QObject* watched, QEvent* event) override;

 signals:
  /// The problem changed through the widgets; `what` names the edit (for undo).
  void edited(const QString& what, const prehensile::GraspProblem& before,
              const prehensile::GraspProblem& after);
  void validityChanged(bool valid);
  /// "mesh" was chosen as the object type: the window asks for a mesh file.
  void meshRequested();
  /// The mesh's unit or scale was changed: the window reloads it (unit empty: use `scale`).
  void meshRescaleRequested(const QString& unit, double scale);
  /// Picking was switched on or off.
  void pickingChanged(int finger);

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
  void fillPickFingers();
  void radiusChanged();
  void guardWheel(QWidget* widget);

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
  QComboBox* mesh_unit_ = nullptr;
  QLineEdit* mesh_scale_ = nullptr;
  QComboBox* pick_finger_ = nullptr;
  QDoubleSpinBox* pick_radius_ = nullptr;
  QSlider* pick_slider_ = nullptr;
  QLabel* pick_unit_ = nullptr;
  QString pick_error_;
  bool resizing_ = false;                // applyPick from a radius change
  std::map<int, SurfaceHit> last_pick_;  // per finger, so a new radius re-centres on it
  int last_picked_ = -1;                 // the finger a new size resizes once picking has ended
};

/// Shortest text that reads back to exactly `v` (so re-reading untouched fields changes nothing).
QString formatNumber(double v);

}  // namespace prehensile::gui
