#include "problem_panel.hpp"

#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPixmap>
#include <QRegularExpression>
#include <QSlider>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "hand_catalog.hpp"
#include "mesh_object.hpp"
#include "prehensile/core/contact/contact_model.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/render/scene_builder.hpp"

namespace prehensile::gui {

QString formatNumber(double v) { return QString::number(v, 'g', QLocale::FloatingPointShortest); }

namespace {

const char* const kObjectTypes[] = {"ellipse",  "ellipsoid",    "sphere",
                                    "cylinder", "superquadric", "mesh"};
constexpr int kSliderSteps = 1000;
const char* const kModels[] = {"PC", "PCWF", "SF"};

QString formatList(const double* v, int n) {
  QStringList parts;
  for (int i = 0; i < n; ++i) parts << formatNumber(v[i]);
  return parts.join(' ');
}

// Fields show 4 significant digits; the exact value is kept behind them (and in the tooltip),
// so a field read back untouched gives the exact value, not the rounded one.
constexpr int kExactRole = Qt::UserRole + 7;
constexpr int kShownRole = Qt::UserRole + 8;

QString shortNumber(double v) {
  QString text = QString::number(v, 'g', 4);
  // 12345 reads better than 1.234e+04; tiny and huge numbers keep the exponent.
  if (text.contains('e') && std::abs(v) >= 1.0 && std::abs(v) < 1e9)
    text = QString::number(v, 'f', 0);
  return text;
}

QString shortList(const double* v, int n) {
  QStringList parts;
  for (int i = 0; i < n; ++i) parts << shortNumber(v[i]);
  return parts.join(' ');
}

void setNumbers(QTableWidgetItem* item, const double* v, int n) {
  const QString shown = shortList(v, n), exact = formatList(v, n);
  item->setData(kExactRole, exact);
  item->setData(kShownRole, shown);
  item->setText(shown);
  item->setToolTip(shown == exact ? QString() : exact);
}

void setNumbers(QLineEdit* edit, const double* v, int n) {
  const QString shown = shortList(v, n), exact = formatList(v, n);
  edit->setProperty("exactText", exact);
  edit->setProperty("shownText", shown);
  edit->setText(shown);
  edit->setToolTip(shown == exact ? QString() : exact);
}

// The text a field stands for: its exact value while the rounded text is untouched.
QString fieldText(const QLineEdit* edit) {
  const QVariant shown = edit->property("shownText");
  return shown.isValid() && shown.toString() == edit->text()
             ? edit->property("exactText").toString()
             : edit->text();
}

std::optional<std::vector<double>> parseList(const QString& text) {
  std::vector<double> values;
  for (const QString& part : text.split(QRegularExpression("[\\s,;]+"), Qt::SkipEmptyParts)) {
    bool ok = false;
    const double v = part.toDouble(&ok);
    if (!ok || !std::isfinite(v)) return std::nullopt;
    values.push_back(v);
  }
  return values;
}

QString text(const QTableWidget* table, int row, int column) {
  const QTableWidgetItem* item = table->item(row, column);
  if (!item) return {};
  const QVariant shown = item->data(kShownRole);
  return shown.isValid() && shown.toString() == item->text() ? item->data(kExactRole).toString()
                                                             : item->text();
}

bool checked(const QTableWidget* table, int row, int column) {
  const QTableWidgetItem* item = table->item(row, column);
  return item && item->checkState() == Qt::Checked;
}

QTableWidgetItem* textItem(const QString& text, bool editable = true) {
  auto* item = new QTableWidgetItem(text);
  if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

QTableWidgetItem* numberItem(const double* v, int n, bool editable = true) {
  auto* item = textItem({}, editable);
  setNumbers(item, v, n);
  return item;
}

QTableWidgetItem* checkItem(bool on, const QString& text = {}) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags((item->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEditable);
  item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
  return item;
}

// Marks a cell as refused (red, message as tooltip) or clears it.
void markCell(QTableWidget* table, int row, int column, const QString& message) {
  QTableWidgetItem* item = table->item(row, column);
  if (!item) return;
  item->setBackground(message.isEmpty() ? QBrush() : QBrush(QColor(255, 205, 205)));
  const QString exact = item->data(kExactRole).toString();
  item->setToolTip(!message.isEmpty()                           ? message
                   : exact != item->data(kShownRole).toString() ? exact
                                                                : QString());
}

// Where a newly used contact joins the problem's list: a fingertip before the first
// fingertip of a later finger (else after the last fingertip), a site at the end. Contacts
// already in the list keep their places, and with them their region colours.
void insertContact(std::vector<ContactSpec>& contacts, const ContactSpec& c) {
  auto at = contacts.end();
  if (c.site < 0) {
    auto after_last = contacts.end();
    for (auto it = contacts.begin(); it != contacts.end(); ++it) {
      if (it->site >= 0) continue;
      after_last = it + 1;
      if (it->finger > c.finger) {
        after_last = it;
        break;
      }
    }
    at = after_last;
  }
  contacts.insert(at, c);
}

// Whether `basis` is the first count() synergies of the hand's own basis.
bool isHandsFirst(const SynergyBasis& own, const SynergyBasis& basis) {
  const int k = basis.count();
  if (k == 0 || own.count() < k) return false;
  const SynergyBasis first = own.first(k);
  return first.names == basis.names && first.mean == basis.mean && first.columns == basis.columns &&
         first.z_lower == basis.z_lower && first.z_upper == basis.z_upper;
}

const QColor kSiteRowColor(232, 240, 252);

QLabel* errorLabel() {
  auto* label = new QLabel;
  label->setStyleSheet("color: #b00020;");
  label->setWordWrap(true);
  label->setVisible(false);
  return label;
}

}  // namespace

ProblemPanel::ProblemPanel(const HandCatalog& catalog, QWidget* parent)
    : QWidget(parent), catalog_(catalog) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);

  auto* hand_box = new QGroupBox(tr("Hand"));
  auto* hand_layout = new QVBoxLayout(hand_box);
  hand_combo_ = new QComboBox;
  hand_combo_->setObjectName("handCombo");
  // Plugin labels are long: the combo must not widen the panel.
  hand_combo_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  hand_combo_->setMinimumContentsLength(24);
  hand_info_ = new QLabel;
  hand_info_->setStyleSheet("color: #555;");
  synergies_ = new QComboBox;
  synergies_->setObjectName("synergyCombo");
  auto* synergy_row = new QHBoxLayout;
  synergy_row->addWidget(new QLabel(tr("Reference hand")));
  synergy_row->addWidget(synergies_, 1);
  hand_layout->addWidget(hand_combo_);
  hand_layout->addWidget(hand_info_);
  hand_layout->addLayout(synergy_row);
  layout->addWidget(hand_box);

  auto* object_box = new QGroupBox(tr("Object"));
  auto* object_layout = new QVBoxLayout(object_box);
  object_type_ = new QComboBox;
  object_type_->setObjectName("objectType");
  for (const char* type : kObjectTypes) object_type_->addItem(type);
  dims_form_ = new QFormLayout;
  object_error_ = errorLabel();
  object_layout->addWidget(object_type_);
  object_layout->addLayout(dims_form_);
  object_layout->addWidget(object_error_);
  layout->addWidget(object_box);

  auto* contact_box = new QGroupBox(tr("Contacts (a row per fingertip, then per contact site)"));
  auto* contact_layout = new QVBoxLayout(contact_box);
  contacts_ = new QTableWidget(0, 9);
  contacts_->setObjectName("contactTable");
  contacts_->verticalHeader()->hide();
  contacts_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  contacts_->setToolTip(
      tr("Region: surface parameter ranges (lower, upper), or tick 'whole' for the whole patch"));
  contacts_->setMinimumHeight(150);
  contact_error_ = errorLabel();
  site_note_ = new QLabel;
  site_note_->setObjectName("siteNote");
  site_note_->setWordWrap(true);
  site_note_->setStyleSheet("color: #555;");
  contact_layout->addWidget(contacts_);
  contact_layout->addWidget(site_note_);
  auto* pick_row = new QHBoxLayout;
  pick_row_ = new QComboBox;
  pick_row_->setObjectName("pickRow");
  pick_row_->setToolTip(
      tr("Click on the object in the 3D view to centre this contact's region there (or click "
         "a hand link first: its contact site is chosen)"));
  pick_radius_ = new QDoubleSpinBox;
  pick_radius_->setObjectName("pickRadius");
  pick_radius_->setDecimals(3);
  pick_radius_->setKeyboardTracking(false);
  pick_radius_->setToolTip(
      tr("Region size: a mesh patch's radius, or the half-size of the "
         "parameter ranges of a parametric object, in the hand's unit"));
  pick_slider_ = new QSlider(Qt::Horizontal);
  pick_slider_->setObjectName("pickRadiusSlider");
  pick_slider_->setRange(0, kSliderSteps);
  pick_slider_->setToolTip(pick_radius_->toolTip());
  pick_slider_->setMinimumWidth(40);
  pick_unit_ = new QLabel;
  // Two short rows rather than one long one: the panel must fit a narrow dock.
  pick_row->addWidget(new QLabel(tr("Pick region for")));
  pick_row->addWidget(pick_row_, 1);
  auto* size_row = new QHBoxLayout;
  size_row->addWidget(new QLabel(tr("size")));
  size_row->addWidget(pick_radius_);
  size_row->addWidget(pick_unit_);
  size_row->addWidget(pick_slider_, 1);
  contact_layout->addLayout(pick_row);
  contact_layout->addLayout(size_row);
  contact_layout->addWidget(contact_error_);
  layout->addWidget(contact_box, 1);

  auto* joint_box = new QGroupBox(tr("Joint springs and torque limits"));
  auto* joint_layout = new QVBoxLayout(joint_box);
  joints_ = new QTableWidget(0, 4);
  joints_->setObjectName("jointTable");
  joints_->verticalHeader()->hide();
  joints_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  joints_->setMinimumHeight(260);
  joint_error_ = errorLabel();
  joint_layout->addWidget(joints_);
  joint_layout->addWidget(joint_error_);
  layout->addWidget(joint_box, 2);

  auto* search_box = new QGroupBox(tr("Search"));
  auto* search_layout = new QGridLayout(search_box);
  starts_ = new QSpinBox;
  starts_->setRange(1, 100000);
  threads_ = new QSpinBox;
  threads_->setRange(0, 256);
  threads_->setSpecialValueText(tr("all cores"));
  seed_ = new QSpinBox;
  seed_->setRange(0, std::numeric_limits<int>::max());
  search_layout->addWidget(new QLabel(tr("Starts")), 0, 0);
  search_layout->addWidget(starts_, 0, 1);
  search_layout->addWidget(new QLabel(tr("Threads")), 0, 2);
  search_layout->addWidget(threads_, 0, 3);
  search_layout->addWidget(new QLabel(tr("Seed")), 1, 0);
  search_layout->addWidget(seed_, 1, 1);
  search_layout->setColumnStretch(1, 1);
  search_layout->setColumnStretch(3, 1);
  layout->addWidget(search_box);

  problem_error_ = errorLabel();
  layout->addWidget(problem_error_);

  for (QWidget* w :
       std::initializer_list<QWidget*>{hand_combo_, synergies_, object_type_, pick_row_,
                                       pick_radius_, pick_slider_, starts_, threads_, seed_})
    guardWheel(w);
  fillHandCombo();
  connect(pick_row_, &QComboBox::currentIndexChanged, this, [this] {
    if (!filling_) emit pickingChanged(pickRow());
  });
  connect(synergies_, &QComboBox::currentIndexChanged, this,
          [this] { rebuild(tr("Change the reference hand's synergies")); });
  connect(pick_radius_, &QDoubleSpinBox::valueChanged, this, [this] { radiusChanged(); });
  connect(pick_slider_, &QSlider::valueChanged, this, [this](int v) {
    if (filling_ || !problem_.object) return;
    // Logarithmic: 0.2 % to 100 % of the object's bounding radius.
    const double r = problem_.object->boundingRadius();
    pick_radius_->setValue(r * 0.002 * std::pow(500.0, double(v) / kSliderSteps));
  });
  connect(hand_combo_, &QComboBox::currentIndexChanged, this, [this] { handChosen(); });
  connect(object_type_, &QComboBox::currentIndexChanged, this, [this] { objectTypeChosen(); });
  connect(contacts_, &QTableWidget::itemChanged, this, [this] { rebuild(tr("Edit contacts")); });
  connect(joints_, &QTableWidget::itemChanged, this,
          [this] { rebuild(tr("Edit joint springs and limits")); });
  for (QSpinBox* spin : {starts_, threads_, seed_}) {
    connect(spin, &QSpinBox::valueChanged, this, [this] { rebuild(tr("Edit search settings")); });
  }
}

void ProblemPanel::guardWheel(QWidget* widget) {
  widget->setFocusPolicy(Qt::StrongFocus);
  widget->installEventFilter(this);
}

bool ProblemPanel::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::Wheel) {
    auto* widget = qobject_cast<QWidget*>(watched);
    if (widget && !widget->hasFocus()) {
      // Ignored and filtered: QApplication passes an ignored wheel event on to the parents,
      // so the scroll area under the field scrolls.
      event->ignore();
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

void ProblemPanel::fillHandCombo() {
  const bool was = filling_;
  filling_ = true;
  hand_combo_->clear();
  for (const HandEntry& e : catalog_.entries()) {
    hand_combo_->addItem(e.label(), QString::fromStdString(e.sidecar_path.string()));
    QString tip = QString::fromStdString(e.description);
    tip += (tip.isEmpty() ? "" : "\n") + QString::fromStdString(e.file.string());
    hand_combo_->setItemData(hand_combo_->count() - 1, tip, Qt::ToolTipRole);
  }
  filling_ = was;
}

void ProblemPanel::setProblem(const GraspProblem& problem) {
  filling_ = true;
  problem_ = problem;
  const HandModel& hand = *problem.hand;
  int index = hand_combo_->findData(QString::fromStdString(hand.sidecar_path.string()));
  if (index < 0) {
    const int found = catalog_.find(hand.sidecar_path);
    if (found >= 0) {
      index = found;
    } else {
      // A hand outside the data folders (named by a problem file): offer it too.
      hand_combo_->addItem(QString::fromStdString(hand.name) + tr(" (from file)"),
                           QString::fromStdString(hand.sidecar_path.string()));
      index = hand_combo_->count() - 1;
    }
  }
  hand_combo_->setCurrentIndex(index);
  hand_info_->setText(tr("%1 fingers, %2 dofs, %3 hand, lengths in %4")
                          .arg(hand.fingerCount())
                          .arg(hand.dofCount())
                          .arg(hand.planar ? tr("planar") : tr("spatial"))
                          .arg(QString::fromStdString(hand.length_unit)));
  fillObject();
  fillSynergies();
  fillContacts();
  fillJoints();
  fillPickRows();
  starts_->setValue(problem.solver.starts);
  threads_->setValue(problem.solver.threads);
  seed_->setValue(static_cast<int>(
      std::min<std::uint64_t>(problem.solver.seed, std::numeric_limits<int>::max())));
  filling_ = false;
  errors_.clear();
  for (QLabel* label : {object_error_, contact_error_, joint_error_, problem_error_}) {
    setFieldErrors(label, {});
  }
  emit validityChanged(true);
}

void ProblemPanel::fillObject() {
  object_type_->setCurrentText(QString::fromStdString(problem_.object->type()));
  while (dims_form_->rowCount() > 0) dims_form_->removeRow(0);
  dims_.clear();
  mesh_unit_ = nullptr;
  mesh_scale_ = nullptr;
  const QString unit = QString::fromStdString(problem_.hand->length_unit);
  if (const auto* mesh = dynamic_cast<const MeshSurface*>(problem_.object.get())) {
    const MeshObjectSpec& spec = mesh->spec();
    auto* file = new QLabel(QString::fromStdString(spec.file.filename().string()));
    file->setObjectName("meshFile");
    file->setToolTip(QString::fromStdString(spec.file.string()));
    const MeshStats& st = mesh->field()->stats();
    dims_form_->addRow(tr("file"), file);
    dims_form_->addRow(tr("size"), new QLabel(tr("%1 triangles, %2 x %3 x %4 %5")
                                                  .arg(st.triangles)
                                                  .arg(shortNumber(st.bounds.sizes().x()))
                                                  .arg(shortNumber(st.bounds.sizes().y()))
                                                  .arg(shortNumber(st.bounds.sizes().z()))
                                                  .arg(unit)));
    mesh_unit_ = new QComboBox;
    mesh_unit_->setObjectName("meshUnit");
    const auto hand_unit = lengthUnitInMetres(problem_.hand->length_unit);
    int current = -1;
    for (const std::string& u : meshUnits()) {
      mesh_unit_->addItem(QString::fromStdString(u));
      const double k = hand_unit ? *lengthUnitInMetres(u) / *hand_unit : 0.0;
      if (k > 0.0 && std::abs(k - spec.scale) <= 1e-12 * k) current = mesh_unit_->count() - 1;
    }
    mesh_unit_->addItem(tr("scale"));
    mesh_unit_->setCurrentIndex(current >= 0 ? current : mesh_unit_->count() - 1);
    mesh_unit_->setToolTip(tr("The length unit of the file's coordinates"));
    dims_form_->addRow(tr("file unit"), mesh_unit_);
    mesh_scale_ = new QLineEdit(formatNumber(spec.scale));
    mesh_scale_->setObjectName("meshScale");
    mesh_scale_->setToolTip(tr("File coordinates times this give %1").arg(unit));
    dims_form_->addRow(tr("scale [%1 per file unit]").arg(unit), mesh_scale_);
    QStringList regions;
    for (const MeshRegion& r : spec.regions) {
      regions << tr("%1: centre (%2, %3, %4), radius %5")
                     .arg(QString::fromStdString(r.name))
                     .arg(shortNumber(r.center.x()), shortNumber(r.center.y()),
                          shortNumber(r.center.z()), shortNumber(r.radius));
    }
    auto* region_label = new QLabel(regions.join('\n'));
    region_label->setObjectName("meshRegions");
    dims_form_->addRow(tr("regions [%1]").arg(unit), region_label);
    connect(mesh_unit_, &QComboBox::currentIndexChanged, this, [this](int index) {
      if (filling_ || index < 0 || index >= int(meshUnits().size())) return;
      emit meshRescaleRequested(mesh_unit_->itemText(index), 0.0);
    });
    connect(mesh_scale_, &QLineEdit::editingFinished, this, [this] {
      if (filling_ || !mesh_scale_->isModified()) return;
      mesh_scale_->setModified(false);
      bool ok = false;
      const double k = mesh_scale_->text().toDouble(&ok);
      if (!ok || !(k > 0.0) || !std::isfinite(k)) {
        setFieldErrors(object_error_, {tr("scale: expected a number > 0")});
        return;
      }
      setFieldErrors(object_error_, {});
      emit meshRescaleRequested(QString(), k);
    });
    return;
  }
  for (const auto& [name, values] : problem_.object->parameters()) {
    auto* edit = new QLineEdit;
    setNumbers(edit, values.data(), int(values.size()));
    edit->setObjectName(QString::fromStdString("dim_" + name));
    const bool lengths = name != "exponents";
    dims_form_->addRow(QString::fromStdString(name) + (lengths ? " [" + unit + "]" : QString()),
                       edit);
    connect(edit, &QLineEdit::editingFinished, this, [this, edit] {
      if (edit->isModified()) {
        edit->setModified(false);
        rebuild(tr("Edit object dimensions"));
      }
    });
    dims_.emplace_back(name, edit);
  }
}

int ProblemPanel::rowCount() const {
  return problem_.hand
             ? problem_.hand->fingerCount() + static_cast<int>(problem_.hand->sites.size())
             : 0;
}

QString ProblemPanel::rowName(int row) const {
  const HandModel& hand = *problem_.hand;
  if (row < 0 || row >= rowCount()) return {};
  return QString::fromStdString(row < hand.fingerCount()
                                    ? hand.fingers[row].name
                                    : hand.sites[row - hand.fingerCount()].name);
}

void ProblemPanel::fillContacts() {
  const HandModel& hand = *problem_.hand;
  const int dims = problem_.object->parameterCount();
  const QString unit = QString::fromStdString(hand.length_unit);
  const int fingers = hand.fingerCount(), rows = rowCount();
  contacts_->clear();
  contacts_->setRowCount(rows);
  contacts_->setHorizontalHeaderLabels({tr("Finger / site"), tr("Model"), tr("μ"), tr("Align n"),
                                        tr("Whole"), tr("Patch"), tr("Region lower"),
                                        tr("Region upper"), tr("Stiffness [N/%1]").arg(unit)});
  site_note_->setText(
      hand.sites.empty()
          ? tr("This hand names no contact sites (contact_sites in its sidecar): fingertip "
               "contacts only.")
          : tr("Shaded rows: the hand's contact sites, on inner phalanges or the palm (power "
               "grasps). Clicking a hand link in the view chooses its site for picking."));
  row_base_.assign(rows, ContactSpec{});
  // An unused row starts from the first fingertip contact's settings (else the first's).
  const ContactSpec* like = nullptr;
  for (const ContactSpec& c : problem_.contacts)
    if (!like || (like->site >= 0 && c.site < 0)) like = &c;
  for (int row = 0; row < rows; ++row) {
    const int site = row >= fingers ? row - fingers : -1;
    const bool palm = site >= 0 && hand.sites[site].finger < 0;
    const ContactSpec* used = nullptr;
    for (const ContactSpec& c : problem_.contacts)
      if (!used && (site >= 0 ? c.site == site : c.site < 0 && c.finger == row)) used = &c;
    ContactSpec spec;
    if (used) {
      spec = *used;
    } else {
      spec = like ? *like : ContactSpec{};
      spec.site = site;
      spec.finger = site >= 0 ? hand.sites[site].finger : row;
      spec.patch = 0;
      spec.region = problem_.object->domain(0);
      spec.use_pad = false;
      if (site >= 0) spec.align_normal = true;  // what a site contact does regardless
      if (palm && spec.model == ContactModel::kSF) spec.model = ContactModel::kPCWF;
      const int springs = springCount(spec.model, hand.planar);
      if (spec.stiffness.size() != springs) {
        const double k = spec.stiffness.size() > 0 ? spec.stiffness[0] : 1.0;
        spec.stiffness = Eigen::VectorXd::Constant(springs, k);
      }
    }
    row_base_[row] = spec;
    const ParameterBox domain = problem_.object->domain(spec.patch);
    const bool whole = (spec.region.lower - domain.lower).head(dims).isZero(0.0) &&
                       (spec.region.upper - domain.upper).head(dims).isZero(0.0);
    auto* use = checkItem(used != nullptr, rowName(row));
    if (used) {
      // The colour its region is drawn in (the scene builder colours by contact order).
      const auto c = render::regionColor(static_cast<int>(used - problem_.contacts.data()));
      QPixmap swatch(10, 10);
      swatch.fill(QColor::fromRgbF(c.r, c.g, c.b));
      use->setData(Qt::DecorationRole, swatch);
    }
    if (site >= 0) {
      const ContactSite& s = hand.sites[site];
      const QString link = QString::fromStdString(hand.links[s.link].name);
      use->setBackground(kSiteRowColor);
      use->setToolTip(palm ? tr("Contact site on the palm (link %1): PC or PCWF").arg(link)
                           : tr("Contact site on link %1 of finger %2")
                                 .arg(link, QString::fromStdString(hand.fingers[s.finger].name)));
    }
    contacts_->setItem(row, kUse, use);
    auto* model = new QComboBox;
    for (const char* m : kModels) model->addItem(m);
    if (palm) {
      // The palm is held by the wrist, not by a joint spring: no torsion spring to carry SF.
      if (auto* items = qobject_cast<QStandardItemModel*>(model->model()))
        items->item(model->findText("SF"))->setEnabled(false);
      model->setItemData(model->findText("SF"), tr("A palm site carries no torsion spring"),
                         Qt::ToolTipRole);
    }
    model->setCurrentText(QString::fromStdString(std::string(toString(spec.model))));
    connect(model, &QComboBox::currentIndexChanged, this,
            [this] { rebuild(tr("Change contact model")); });
    guardWheel(model);
    contacts_->setCellWidget(row, kModel, model);
    contacts_->setItem(row, kFriction, numberItem(&spec.friction, 1));
    auto* align = checkItem(site >= 0 || spec.align_normal);
    if (site >= 0) {
      align->setFlags(align->flags() & ~(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled));
      align->setToolTip(tr("A contact at a site always aligns its normal"));
    }
    contacts_->setItem(row, kAlign, align);
    contacts_->setItem(row, kWhole, checkItem(whole));
    contacts_->setItem(row, kPatch, textItem(QString::number(spec.patch)));
    contacts_->setItem(row, kLower, numberItem(spec.region.lower.data(), dims, !whole));
    contacts_->setItem(row, kUpper, numberItem(spec.region.upper.data(), dims, !whole));
    contacts_->setItem(row, kStiffness,
                       numberItem(spec.stiffness.data(), int(spec.stiffness.size())));
  }
}

void ProblemPanel::fillSynergies() {
  const SynergyBasis& own = problem_.hand->synergies;
  synergies_->clear();
  synergies_->addItem(tr("free"), 0);
  const auto label = [this](int k) {
    return k == 1 ? tr("on 1 synergy") : tr("on %1 synergies").arg(k);
  };
  for (int k = 1; k <= own.count(); ++k) synergies_->addItem(label(k), k);
  int current = 0;
  if (!problem_.synergies.empty()) {
    if (isHandsFirst(own, problem_.synergies)) {
      current = problem_.synergies.count();
    } else {
      // A basis of the problem file's own: kept as it is while this item is chosen.
      synergies_->addItem(label(problem_.synergies.count()) + tr(" (the problem's own)"), -1);
      current = synergies_->count() - 1;
    }
  }
  synergies_->setCurrentIndex(current);
  synergies_->setEnabled(synergies_->count() > 1);
  synergies_->setToolTip(
      own.empty()
          ? tr("This hand's sidecar ships no synergy basis (synergies in docs/hand-format.md): "
               "its reference hand is free")
          : tr("Free: every joint of the reference hand is an unknown. On k synergies: "
               "q_r = mean + S z, with the first k columns of the hand's basis (%1)")
                .arg(QString::fromStdString(own.method)));
}

void ProblemPanel::fillJoints() {
  const HandModel& hand = *problem_.hand;
  const QString unit = QString::fromStdString(hand.length_unit);
  joints_->clear();
  joints_->setRowCount(hand.dofCount());
  joints_->setHorizontalHeaderLabels({tr("Joint"), tr("K_q [N·%1/rad]").arg(unit),
                                      tr("τ min [N·%1]").arg(unit), tr("τ max [N·%1]").arg(unit)});
  for (int d = 0; d < hand.dofCount(); ++d) {
    joints_->setItem(d, 0, textItem(QString::fromStdString(hand.dof_names[d]), false));
    joints_->setItem(d, kJointStiffness, numberItem(&problem_.joint_stiffness[d], 1));
    joints_->setItem(d, kTorqueMin, numberItem(&problem_.torque_min[d], 1));
    joints_->setItem(d, kTorqueMax, numberItem(&problem_.torque_max[d], 1));
  }
}

void ProblemPanel::handChosen() {
  if (filling_) return;
  const QString path = hand_combo_->currentData().toString();
  std::shared_ptr<const HandModel> hand;
  InitialGuessFunction guess;
  try {
    const int index = catalog_.find(path.toStdString());
    if (index >= 0) {
      hand = catalog_.load(index);
      guess = catalog_.entries()[index].initial_guess;
    } else {
      hand = std::make_shared<const HandModel>(loadHand(path.toStdString()));
    }
  } catch (const std::exception& e) {
    setFieldErrors(problem_error_, {QString::fromStdString(e.what())});
    return;
  }
  const GraspProblem before = problem_;
  GraspProblem after;
  try {
    after = defaultProblem(hand, catalog_.registry(), guess);
  } catch (const std::exception& e) {
    setFieldErrors(problem_error_, {QString::fromStdString(e.what())});
    return;
  }
  after.solver = before.solver;
  setProblem(after);
  emit edited(tr("Choose hand %1").arg(QString::fromStdString(hand->name)), before, problem_);
}

void ProblemPanel::objectTypeChosen() {
  if (filling_) return;
  const std::string type = object_type_->currentText().toStdString();
  if (type == "mesh") {
    // The mesh comes from a file: the window asks for it and loads it in the background.
    filling_ = true;
    object_type_->setCurrentText(QString::fromStdString(problem_.object->type()));
    filling_ = false;
    emit meshRequested();
    return;
  }
  const double r = problem_.object->boundingRadius();
  std::vector<std::pair<std::string, std::vector<double>>> dims;
  if (type == "ellipse") dims = {{"semi_axes", {r, 0.8 * r}}};
  if (type == "ellipsoid") dims = {{"semi_axes", {r, 0.67 * r, 0.33 * r}}};
  if (type == "sphere") dims = {{"radius", {0.5 * r}}};
  if (type == "cylinder") dims = {{"radius", {0.4 * r}}, {"length", {r}}};
  if (type == "superquadric") dims = {{"semi_axes", {r, 0.67 * r, 0.5 * r}}, {"exponents", {1, 1}}};
  std::shared_ptr<const ParametricSurface> object;
  try {
    object = makeParametricSurface(type, dims);
  } catch (const std::exception& e) {
    setFieldErrors(object_error_, {QString::fromStdString(e.what())});
    return;
  }
  if (object->planar() != problem_.hand->planar) {
    setFieldErrors(object_error_, {tr("A %1 hand needs a %2 object")
                                       .arg(problem_.hand->planar ? "planar" : "spatial")
                                       .arg(problem_.hand->planar ? "planar" : "spatial")});
    filling_ = true;
    object_type_->setCurrentText(QString::fromStdString(problem_.object->type()));
    filling_ = false;
    return;
  }
  const GraspProblem before = problem_;
  GraspProblem after = problem_;
  after.object = object;
  // Regions belong to the old parametrisation: every contact takes the new whole patch 0.
  for (ContactSpec& c : after.contacts) {
    c.patch = 0;
    c.region = object->domain(0);
  }
  setProblem(after);
  emit edited(tr("Change object to %1").arg(QString::fromStdString(type)), before, problem_);
}

void ProblemPanel::fillPickRows() {
  const int was = pick_row_->currentIndex();
  pick_row_->clear();
  pick_row_->addItem(tr("(off)"));
  for (int row = 0; row < rowCount(); ++row)
    pick_row_->addItem(row < problem_.hand->fingerCount() ? rowName(row)
                                                          : tr("site %1").arg(rowName(row)));
  pick_row_->setCurrentIndex(was >= 0 && was < pick_row_->count() ? was : 0);
  const double r = problem_.object->boundingRadius();
  pick_unit_->setText(QString::fromStdString(problem_.hand->length_unit));
  const double old = pick_radius_->value();
  pick_radius_->setRange(0.002 * r, 2.0 * r);
  pick_radius_->setSingleStep(0.01 * r);
  pick_radius_->setDecimals(std::max(0, 3 - int(std::floor(std::log10(std::max(r, 1e-9))))));
  pick_radius_->setValue(old >= 0.002 * r && old <= 2.0 * r ? old : 0.15 * r);
  pick_slider_->setValue(int(
      std::lround(std::log(pick_radius_->value() / (0.002 * r)) / std::log(500.0) * kSliderSteps)));
  last_pick_.clear();
  last_picked_ = -1;
}

int ProblemPanel::pickRow() const { return pick_row_->currentIndex() - 1; }

void ProblemPanel::setPickRow(int row) { pick_row_->setCurrentIndex(row + 1); }

double ProblemPanel::pickRadius() const { return pick_radius_->value(); }

void ProblemPanel::setPickRadius(double radius) { pick_radius_->setValue(radius); }

void ProblemPanel::radiusChanged() {
  if (filling_ || !problem_.object) return;
  const double r = problem_.object->boundingRadius();
  filling_ = true;
  pick_slider_->setValue(int(
      std::lround(std::log(pick_radius_->value() / (0.002 * r)) / std::log(500.0) * kSliderSteps)));
  filling_ = false;
  // After a one-shot pick, picking is off and the size resizes the region just picked.
  const int row = pickRow() >= 0 ? pickRow() : last_picked_;
  const auto it = last_pick_.find(row);
  if (it == last_pick_.end()) return;
  resizing_ = true;
  applyPick(row, SurfaceHit(it->second));
  resizing_ = false;
}

bool ProblemPanel::applyPick(int row, const SurfaceHit& hit) {
  pick_error_.clear();
  const HandModel& hand = *problem_.hand;
  if (row < 0 || row >= rowCount() || !problem_.object) return false;
  const QString name = rowName(row);
  const int site = row >= hand.fingerCount() ? row - hand.fingerCount() : -1;
  const auto is_row = [&](const ContactSpec& c) {
    return site >= 0 ? c.site == site : c.site < 0 && c.finger == row;
  };
  GraspProblem after = problem_;
  auto found = std::find_if(after.contacts.begin(), after.contacts.end(), is_row);
  if (found == after.contacts.end()) {
    // The row was not used: it starts from its settings, placed as a ticked row would be.
    ContactSpec c = row_base_.at(row);
    const int springs = springCount(c.model, hand.planar);
    if (c.stiffness.size() != springs) c.stiffness = Eigen::VectorXd::Ones(springs);
    insertContact(after.contacts, c);
    found = std::find_if(after.contacts.begin(), after.contacts.end(), is_row);
  }
  const auto index = static_cast<std::size_t>(found - after.contacts.begin());
  const double radius = pickRadius();
  try {
    if (const auto* mesh = dynamic_cast<const MeshSurface*>(problem_.object.get())) {
      int patch = 0;
      after.object = withRegion(*mesh, name.toStdString(), hit.point, radius, &patch);
      // Another contact on the moved patch keeps it, but its narrowed range may not fit.
      for (ContactSpec& c : after.contacts) {
        const ParameterBox domain = after.object->domain(c.patch);
        if (!domain.contains(c.region, 2)) c.region = domain;
      }
      after.contacts[index].patch = patch;
      after.contacts[index].region = after.object->domain(patch);
    } else {
      if (hit.patch < 0 || hit.patch >= problem_.object->patchCount()) return false;
      after.contacts[index].patch = hit.patch;
      after.contacts[index].region = regionAround(*problem_.object, hit.patch, hit.gamma, radius);
    }
    validate(after);
  } catch (const std::exception& e) {
    pick_error_ =
        tr("%1: the region cannot go there: %2").arg(name, QString::fromStdString(e.what()));
    setFieldErrors(contact_error_, {pick_error_});
    return false;
  }
  const GraspProblem before = problem_;
  const auto picks = last_pick_;
  setProblem(after);
  last_pick_ = picks;
  last_pick_[row] = hit;
  last_picked_ = row;
  emit edited((resizing_ ? tr("Resize region for %1") : tr("Pick region for %1")).arg(name), before,
              problem_);
  return true;
}

void ProblemPanel::setFieldErrors(QLabel* label, const QStringList& messages) {
  label->setText(messages.join('\n'));
  label->setVisible(!messages.isEmpty());
}

void ProblemPanel::rebuild(const QString& what) {
  if (filling_) return;
  filling_ = true;  // marking cells changes items, which must not re-enter
  GraspProblem p = problem_;
  const HandModel& hand = *p.hand;
  QStringList object_errors, contact_errors, joint_errors;

  // Object.
  std::vector<std::pair<std::string, std::vector<double>>> dims;
  for (const auto& [name, edit] : dims_) {
    const auto values = parseList(fieldText(edit));
    if (!values || values->empty()) {
      object_errors << tr("%1: expected numbers").arg(QString::fromStdString(name));
    } else {
      dims.emplace_back(name, *values);
    }
  }
  if (object_errors.isEmpty() && p.object->type() != "mesh" && dims != p.object->parameters()) {
    try {
      p.object = makeParametricSurface(p.object->type(), dims);
    } catch (const std::exception& e) {
      object_errors << QString::fromStdString(e.what());
    }
  }
  const int pdims = p.object->parameterCount();

  // Synergies of the reference hand (-1: the problem's own basis, kept).
  if (const int k = synergies_->currentData().toInt(); k == 0) {
    p.synergies = SynergyBasis{};
  } else if (k > 0 && k <= hand.synergies.count()) {
    p.synergies = hand.synergies.first(k);
  }

  // Contacts: a row per fingertip, then per contact site.
  std::vector<std::optional<ContactSpec>> used(contacts_->rowCount());
  for (int f = 0; f < contacts_->rowCount(); ++f) {
    const QString finger = rowName(f);
    const int site = f >= hand.fingerCount() ? f - hand.fingerCount() : -1;
    ContactSpec c = row_base_[f];
    for (int col = kFriction; col <= kStiffness; ++col) markCell(contacts_, f, col, {});
    auto refuse = [&](int col, const QString& message) {
      markCell(contacts_, f, col, message);
      contact_errors << finger + ": " + message;
    };
    auto* model_box = qobject_cast<QComboBox*>(contacts_->cellWidget(f, kModel));
    c.model = parseContactModel(model_box->currentText().toStdString()).value_or(c.model);
    const bool palm_sf = site >= 0 && hand.sites[site].finger < 0 && c.model == ContactModel::kSF;
    model_box->setStyleSheet(palm_sf ? "background: rgb(255, 205, 205);" : "");
    if (palm_sf) {
      refuse(kModel, tr("a palm site takes PC or PCWF only: the palm is held by the wrist, "
                        "so it carries no torsion spring for SF"));
    }
    bool ok = false;
    c.friction = text(contacts_, f, kFriction).toDouble(&ok);
    if (!ok || !(c.friction > 0.0)) refuse(kFriction, tr("friction must be a number > 0"));
    // A site contact always aligns its normal; its cell only says so.
    if (site < 0) c.align_normal = checked(contacts_, f, kAlign);
    c.patch = text(contacts_, f, kPatch).toInt(&ok);
    if (!ok || c.patch < 0 || c.patch >= p.object->patchCount()) {
      refuse(kPatch, tr("patch must be 0 to %1").arg(p.object->patchCount() - 1));
      c.patch = 0;
    }
    const ParameterBox domain = p.object->domain(c.patch);
    const bool whole = checked(contacts_, f, kWhole);
    for (int col : {kLower, kUpper}) {
      QTableWidgetItem* item = contacts_->item(f, col);
      item->setFlags(whole ? item->flags() & ~Qt::ItemIsEditable
                           : item->flags() | Qt::ItemIsEditable);
    }
    if (whole) {
      c.region = domain;
      setNumbers(contacts_->item(f, kLower), domain.lower.data(), pdims);
      setNumbers(contacts_->item(f, kUpper), domain.upper.data(), pdims);
    } else {
      const auto lower = parseList(text(contacts_, f, kLower));
      const auto upper = parseList(text(contacts_, f, kUpper));
      const QString need = tr("%n parameter(s)", "", pdims);
      if (!lower || int(lower->size()) != pdims) refuse(kLower, tr("lower needs %1").arg(need));
      if (!upper || int(upper->size()) != pdims) refuse(kUpper, tr("upper needs %1").arg(need));
      if (lower && upper && int(lower->size()) == pdims && int(upper->size()) == pdims) {
        c.region = ParameterBox{};
        for (int i = 0; i < pdims; ++i) {
          c.region.lower[i] = (*lower)[i];
          c.region.upper[i] = (*upper)[i];
        }
        if (!domain.contains(c.region, pdims)) {
          refuse(kLower, tr("region must lie in the patch domain [%1] to [%2] with lower <= upper")
                             .arg(formatList(domain.lower.data(), pdims))
                             .arg(formatList(domain.upper.data(), pdims)));
        }
      }
    }
    const int springs = springCount(c.model, hand.planar);
    const auto stiffness = parseList(text(contacts_, f, kStiffness));
    if (!stiffness || stiffness->empty()) {
      refuse(kStiffness, tr("stiffness: expected %1 numbers > 0").arg(springs));
    } else {
      // A model change keeps the normal spring and fills the others from it.
      std::vector<double> k = *stiffness;
      if (int(k.size()) != springs) {
        k.resize(springs, k.front());
        setNumbers(contacts_->item(f, kStiffness), k.data(), springs);
      }
      c.stiffness = Eigen::Map<const Eigen::VectorXd>(k.data(), springs);
      if (!(c.stiffness.minCoeff() > 0.0)) refuse(kStiffness, tr("stiffness must be > 0"));
      if (!hand.planar && springs >= 3 && c.stiffness[1] != c.stiffness[2]) {
        refuse(kStiffness, tr("the two tangential springs must be equal"));
      }
    }
    if (checked(contacts_, f, kUse)) used[f] = c;
  }
  // Contacts keep their order; newly ticked rows join as insertContact() places them.
  p.contacts.clear();
  for (const ContactSpec& old : problem_.contacts) {
    const int row = old.site >= 0 ? siteRow(old.site) : old.finger;
    if (row < 0 || row >= int(used.size()) || !used[row]) continue;
    p.contacts.push_back(*used[row]);
    used[row].reset();
  }
  for (const auto& c : used)
    if (c) insertContact(p.contacts, *c);
  if (p.contacts.empty()) contact_errors << tr("at least one finger or site must make a contact");

  // Joints.
  for (int d = 0; d < joints_->rowCount(); ++d) {
    const QString joint = QString::fromStdString(hand.dof_names[d]);
    double values[3] = {0, 0, 0};
    bool all_ok = true;
    for (int col = kJointStiffness; col <= kTorqueMax; ++col) {
      markCell(joints_, d, col, {});
      bool ok = false;
      values[col - 1] = text(joints_, d, col).toDouble(&ok);
      if (!ok || !std::isfinite(values[col - 1])) {
        markCell(joints_, d, col, tr("not a number"));
        joint_errors << joint + ": " + tr("not a number");
        all_ok = false;
      }
    }
    if (!all_ok) continue;
    auto refuse = [&](int col, const QString& message) {
      markCell(joints_, d, col, message);
      joint_errors << joint + ": " + message;
    };
    if (!(values[0] > 0.0)) refuse(kJointStiffness, tr("stiffness must be > 0"));
    if (values[1] < 0.0) refuse(kTorqueMin, tr("τ min must be >= 0"));
    if (values[2] <= 0.0) refuse(kTorqueMax, tr("τ max must be > 0"));
    if (values[1] > values[2]) {
      refuse(kTorqueMin, tr("τ min %1 is above τ max %2").arg(values[1]).arg(values[2]));
    }
    p.joint_stiffness[d] = values[0];
    p.torque_min[d] = values[1];
    p.torque_max[d] = values[2];
  }

  p.solver.starts = starts_->value();
  p.solver.threads = threads_->value();
  p.solver.seed = static_cast<std::uint64_t>(seed_->value());

  QStringList problem_errors;
  if (object_errors.isEmpty() && contact_errors.isEmpty() && joint_errors.isEmpty()) {
    try {
      validate(p);  // the final word: what the solver itself would refuse
    } catch (const std::exception& e) {
      problem_errors << QString::fromStdString(e.what());
    }
  }
  setFieldErrors(object_error_, object_errors);
  setFieldErrors(contact_error_, contact_errors);
  setFieldErrors(joint_error_, joint_errors);
  setFieldErrors(problem_error_, problem_errors);
  errors_ = object_errors + contact_errors + joint_errors + problem_errors;
  filling_ = false;
  emit validityChanged(errors_.isEmpty());
  if (!errors_.isEmpty()) return;
  const GraspProblem before = problem_;
  const bool object_changed = p.object != before.object;
  problem_ = std::move(p);
  if (object_changed) {
    // New dimensions move the patch domains: refresh the whole-surface regions shown.
    filling_ = true;
    fillContacts();
    filling_ = false;
  }
  emit edited(what, before, problem_);
}

}  // namespace prehensile::gui
