#pragma once
// The problem editor: hand (and whether its reference moves on synergies), object, contacts
// (one row per fingertip, then one per contact site of the hand), joint springs and torque
// limits, and the search settings. The widgets are the editing state: every edit rebuilds a
// candidate problem from them, checks each field (the message goes next to it, the field
// turns red) and then core's validate(); only a problem that passes replaces problem() and
// emits edited().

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

  /// Contact table rows: finger f's fingertip is row f, contact site s (HandModel::sites) is
  /// row fingerCount() + s.
  int siteRow(int site) const { return problem_.hand->fingerCount() + site; }
  int rowCount() const;
  /// The finger's or the site's name (as problem files name the contact).
  QString rowName(int row) const;

  /// The row whose region a click on the object sets, or -1 (picking off).
  int pickRow() const;
  void setPickRow(int row);
  /// Region size of the next pick, hand length unit (a patch radius for a mesh, the
  /// half-size of the parameter box for a parametric object).
  double pickRadius() const;
  void setPickRadius(double radius);
  /// Sets row `row`'s region around `hit` (see picking.hpp) with pickRadius(), ticks the row
  /// and emits edited(); false (with the message shown) when the region is refused.
  bool applyPick(int row, const SurfaceHit& hit);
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
  QComboBox* pickRowCombo() const { return pick_row_; }
  /// "Reference hand": free, or on the first k synergies of the hand's sidecar basis.
  QComboBox* synergyCombo() const { return synergies_; }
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
  /// Picking was switched on (the row to pick for) or off (-1).
  void pickingChanged(int row);

 private:
  void fillHandCombo();
  void fillObject();
  void fillContacts();
  void fillSynergies();
  void fillJoints();
  void handChosen();
  void objectTypeChosen();
  /// Rebuilds the candidate from the widgets and commits it when every check passes.
  void rebuild(const QString& what);
  void setFieldErrors(QLabel* label, const QStringList& messages);
  void fillPickRows();
  void radiusChanged();
  void guardWheel(QWidget* widget);

  const HandCatalog& catalog_;
  GraspProblem problem_;
  std::vector<ContactSpec> row_base_;  // per row: fields the table does not show
  QStringList errors_;
  bool filling_ = false;  // widgets being filled from a problem: their signals are no edits

  QComboBox* hand_combo_ = nullptr;
  QLabel* hand_info_ = nullptr;
  QComboBox* synergies_ = nullptr;
  QComboBox* object_type_ = nullptr;
  QFormLayout* dims_form_ = nullptr;
  std::vector<std::pair<std::string, QLineEdit*>> dims_;
  QLabel* object_error_ = nullptr;
  QTableWidget* contacts_ = nullptr;
  QLabel* contact_error_ = nullptr;
  QLabel* site_note_ = nullptr;
  QTableWidget* joints_ = nullptr;
  QLabel* joint_error_ = nullptr;
  QSpinBox* starts_ = nullptr;
  QSpinBox* threads_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QLabel* problem_error_ = nullptr;
  QComboBox* mesh_unit_ = nullptr;
  QLineEdit* mesh_scale_ = nullptr;
  QComboBox* pick_row_ = nullptr;
  QDoubleSpinBox* pick_radius_ = nullptr;
  QSlider* pick_slider_ = nullptr;
  QLabel* pick_unit_ = nullptr;
  QString pick_error_;
  bool resizing_ = false;                // applyPick from a radius change
  std::map<int, SurfaceHit> last_pick_;  // per row, so a new radius re-centres on it
  int last_picked_ = -1;                 // the row a new size resizes once picking has ended
};

/// Shortest text that reads back to exactly `v` (so re-reading untouched fields changes nothing).
QString formatNumber(double v);

}  // namespace prehensile::gui
