#include "results_panel.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMetaObject>
#include <QPointer>
#include <QSplitter>
#include <QTableWidget>
#include <QTextBrowser>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

#include "prehensile/core/kinematics/hand_model.hpp"
#include "session.hpp"

namespace prehensile::gui {

namespace {

const QualityMeasure kMeasures[] = {QualityMeasure::kEnergy,    QualityMeasure::kEpsilon,
                                    QualityMeasure::kVolume,    QualityMeasure::kMinSingularValue,
                                    QualityMeasure::kStiffness, QualityMeasure::kRobustness};

// Quality cells sort numerically; a measure not known yet sorts last either way round.
constexpr int kSortRole = Qt::UserRole + 1;  // the number behind a rounded display text

class NumberItem : public QTableWidgetItem {
 public:
  static QVariant value(const QTableWidgetItem& item) {
    const QVariant v = item.data(kSortRole);
    return v.isValid() ? v : item.data(Qt::DisplayRole);
  }
  bool operator<(const QTableWidgetItem& other) const override {
    const QVariant a = value(*this), b = value(other);
    const bool a_num = a.typeId() == QMetaType::Double || a.typeId() == QMetaType::Int;
    const bool b_num = b.typeId() == QMetaType::Double || b.typeId() == QMetaType::Int;
    if (a_num && b_num) return a.toDouble() < b.toDouble();
    return a_num && !b_num;
  }
};

QTableWidgetItem* numberItem(double v) {
  auto* item = new NumberItem;
  item->setData(Qt::DisplayRole, v);  // a double, so the column sorts numerically
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

QString num(double v, int precision = 4) { return QString::number(v, 'g', precision); }

QString vec3(const Eigen::Vector3d& v) {
  return QString("(%1, %2, %3)").arg(num(v.x())).arg(num(v.y())).arg(num(v.z()));
}

const char* const kTight = "<span style='color:#b36b00'>";
const char* const kBad = "<span style='color:#b00020'><b>";

}  // namespace

QString graspDetailsHtml(const GraspProblem& problem, const GraspSolution& s) {
  const HandModel& hand = *problem.hand;
  const QString unit = QString::fromStdString(hand.length_unit);
  QString html;
  html += QString(
              "<b>%1</b>, energy %2 N·%3, max violation %4, clearance %5 %3 (touching), "
              "%6 %3 (grasping), start %7, %8 iterations<br>")
              .arg(s.feasible ? "Feasible" : "<span style='color:#b00020'>Infeasible</span>")
              .arg(num(s.energy, 6))
              .arg(unit)
              .arg(num(s.max_violation, 3))
              .arg(num(s.clearance, 4))
              .arg(num(s.clearance_grasping, 4))
              .arg(s.start_index)
              .arg(s.iterations);
  html += QString("Palm at %1 %2<br>").arg(vec3(s.X_WP.translation())).arg(unit);
  if (s.synergy_z.size() && s.synergy_z.size() == problem.synergies.count()) {
    // What the controller commands: each coordinate with a bar across its range.
    const SynergyBasis& b = problem.synergies;
    html +=
        "Reference on synergies (q reference = mean + S z):<table border=0 cellspacing=0 "
        "cellpadding=2>";
    for (int j = 0; j < b.count(); ++j) {
      const double span = b.z_upper(j) - b.z_lower(j);
      const int filled = static_cast<int>(
          std::lround(80.0 * std::clamp((s.synergy_z(j) - b.z_lower(j)) / span, 0.0, 1.0)));
      html += QString(
                  "<tr><td>%1</td><td align=right>z = %2</td><td align=right>&nbsp;&nbsp;%3</td>"
                  "<td><table border=0 cellspacing=0 cellpadding=0><tr>"
                  "<td width=%4 bgcolor='#2e7d32'></td><td width=%5 bgcolor='#d0d0d0'>"
                  "</td></tr></table></td><td>%6</td></tr>")
                  .arg(QString::fromStdString(b.names[static_cast<std::size_t>(j)]).toHtmlEscaped())
                  .arg(num(s.synergy_z(j)))
                  .arg(num(b.z_lower(j)))
                  .arg(std::max(filled, 1))
                  .arg(std::max(80 - filled, 1))
                  .arg(num(b.z_upper(j)));
    }
    html += "</table><br>";
  }

  html += QString(
              "<table border=0 cellspacing=0 cellpadding=2><tr><th align=left>joint</th>"
              "<th>q touching</th><th>q grasping</th><th>q reference</th><th>τ [N·%1]</th>"
              "<th align=left>constraints</th></tr>")
              .arg(unit);
  int tight_count = 0, violated_count = 0;
  for (int d = 0; d < hand.dofCount() && d < s.torques.size(); ++d) {
    const double tau = std::abs(s.torques[d]);
    QStringList notes;
    const double tmin = problem.torque_min[d], tmax = problem.torque_max[d];
    const double slack = 1e-3 * std::max(1.0, tmax);
    if (tau < tmin - slack) {
      notes << QString(kBad) + "below τ min</b></span>";
      ++violated_count;
    } else if (tau <= tmin + slack) {
      notes << QString(kTight) + "tight: τ min</span>";
      ++tight_count;
    }
    if (tau > tmax + slack) {
      notes << QString(kBad) + "above τ max</b></span>";
      ++violated_count;
    } else if (tau >= tmax - slack) {
      notes << QString(kTight) + "tight: τ max</span>";
      ++tight_count;
    }
    for (const Eigen::VectorXd* q : {&s.q_touching, &s.q_grasping, &s.q_reference}) {
      if ((*q)[d] <= hand.dof_lower[d] + 1e-4 || (*q)[d] >= hand.dof_upper[d] - 1e-4) {
        notes << QString(kTight) + "at joint limit</span>";
        ++tight_count;
        break;
      }
    }
    html += QString(
                "<tr><td>%1</td><td align=right>%2</td><td align=right>%3</td>"
                "<td align=right>%4</td><td align=right>%5</td><td>%6</td></tr>")
                .arg(QString::fromStdString(hand.dof_names[d]))
                .arg(num(s.q_touching[d]))
                .arg(num(s.q_grasping[d]))
                .arg(num(s.q_reference[d]))
                .arg(num(s.torques[d]))
                .arg(notes.join(", "));
  }
  html += "</table><br>";

  html += QString(
              "<table border=0 cellspacing=0 cellpadding=2><tr><th align=left>finger</th>"
              "<th>point [%1]</th><th>f normal [N]</th><th>|f tangential| [N]</th>"
              "<th>|f_t| / μ f_n</th><th align=left>constraints</th></tr>")
              .arg(unit);
  for (const SolvedContact& c : s.contacts) {
    double mu = 0.0;
    for (const ContactSpec& spec : problem.contacts)
      mu = spec.finger == c.finger && spec.site == c.site ? spec.friction : mu;
    const Eigen::Vector3d n = c.normal.normalized();
    const double fn = -c.force.dot(n);  // the finger pushes into the object
    const double ft = (c.force + fn * n).norm();
    const double ratio = fn > 0.0 && mu > 0.0 ? ft / (mu * fn) : 0.0;
    QString note;
    if (fn < 0.0 || ratio > 1.0 + 1e-4) {
      note = QString(kBad) + "outside the friction cone</b></span>";
      ++violated_count;
    } else if (ratio > 0.98) {
      note = QString(kTight) + "tight: on the cone's edge</span>";
      ++tight_count;
    }
    const QString finger =
        c.site >= 0 && c.site < static_cast<int>(hand.sites.size())
            ? QString::fromStdString(hand.sites[static_cast<std::size_t>(c.site)].name)
        : c.finger >= 0 && c.finger < hand.fingerCount()
            ? QString::fromStdString(hand.fingers[c.finger].name)
            : QString::number(c.finger);
    html += QString(
                "<tr><td>%1</td><td>%2</td><td align=right>%3</td><td align=right>%4</td>"
                "<td align=right>%5</td><td>%6</td></tr>")
                .arg(finger)
                .arg(vec3(c.point))
                .arg(num(fn))
                .arg(num(ft))
                .arg(num(ratio, 3))
                .arg(note);
  }
  html += "</table><br>";
  if (s.violations.empty()) {
    html += QString("No constraint violated; %1 tight.").arg(tight_count);
  } else {
    html += "<b>Violated constraint groups:</b><ul>";
    for (const ConstraintViolation& v : s.violations) {
      html += QString("<li>%1: %2 (%3)</li>")
                  .arg(QString::fromStdString(v.group).toHtmlEscaped())
                  .arg(num(v.value, 3))
                  .arg(QString::fromStdString(v.detail).toHtmlEscaped());
    }
    html += "</ul>";
  }
  (void)violated_count;
  return html;
}

ResultsPanel::ResultsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* toggles = new QHBoxLayout;
  const char* const names[5] = {"touching", "grasping", "reference", "forces", "friction cones"};
  for (int i = 0; i < 5; ++i) {
    toggles_[i] = new QCheckBox(tr(names[i]));
    toggles_[i]->setChecked(true);
    toggles->addWidget(toggles_[i]);
    connect(toggles_[i], &QCheckBox::toggled, this, [this] {
      if (!soloing_) emit sceneOptionsChanged();
    });
    if (i < 3) {
      // Solo: this configuration alone, one click (the three hands often overlap).
      solo_[i] = new QToolButton;
      solo_[i]->setText(tr("only"));
      solo_[i]->setObjectName(QString("solo_%1").arg(names[i]));
      solo_[i]->setToolTip(tr("Show the %1 hand alone").arg(tr(names[i])));
      solo_[i]->setAutoRaise(true);
      toggles->addWidget(solo_[i]);
      connect(solo_[i], &QToolButton::clicked, this, [this, i] { solo(i); });
    }
  }
  toggles->addStretch();
  toggles->addWidget(new QLabel(tr("Rank by")));
  rank_by_ = new QComboBox;
  rank_by_->setObjectName("rankBy");
  for (QualityMeasure m : kMeasures) rank_by_->addItem(QString::fromUtf8(toString(m).data()));
  rank_by_->setToolTip(
      tr("Order of the # column: energy lowest first, the quality measures highest first "
         "(docs/analysis.md)"));
  toggles->addWidget(rank_by_);
  layout->addLayout(toggles);
  connect(rank_by_, &QComboBox::currentIndexChanged, this, [this] {
    updateRanks();
    table_->sortByColumn(kRank, Qt::AscendingOrder);
  });

  auto* splitter = new QSplitter(Qt::Horizontal);
  table_ = new QTableWidget(0, kColumns);
  table_->setObjectName("resultsTable");
  table_->setHorizontalHeaderLabels({tr("#"), tr("Energy"), tr("Max violation"), tr("Clearance"),
                                     tr("max |τ|"), tr("ε"), tr("Volume"), tr("Stiffness"),
                                     tr("Robustness"), tr("Feasible"), tr("Start")});
  table_->horizontalHeaderItem(kEpsilon)->setToolTip(
      tr("Ferrari-Canny epsilon (L1, moments divided by the object's bounding radius)"));
  table_->horizontalHeaderItem(kStiffness)
      ->setToolTip(tr("Smallest eigenvalue of the scaled grasp stiffness"));
  table_->horizontalHeaderItem(kRobustness)
      ->setToolTip(
          tr("Fraction of 64 random object pose errors after which the grasp still holds"));
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setSortingEnabled(true);
  setUnit(tr("unit"));
  details_ = new QTextBrowser;
  details_->setObjectName("graspDetails");
  splitter->addWidget(table_);
  splitter->addWidget(details_);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({780, 480});
  layout->addWidget(splitter, 1);

  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (!filling_) emit selectionChanged(selectedIndex());
  });
}

ResultsPanel::~ResultsPanel() { stopQualities(); }

void ResultsPanel::solo(int configuration) {
  soloing_ = true;  // one redraw for the three changes
  for (int i = 0; i < 3; ++i) toggles_[i]->setChecked(i == configuration);
  soloing_ = false;
  emit sceneOptionsChanged();
}

void ResultsPanel::stopQualities() {
  if (quality_cancel_) quality_cancel_->store(true);
  if (quality_thread_.joinable()) quality_thread_.join();
  quality_cancel_.reset();
  quality_pending_ = false;
  ++generation_;  // reports of the stopped run are dropped
}

void ResultsPanel::startQualities(const GraspProblem& problem) {
  stopQualities();
  if (solutions_.empty()) return;
  quality_pending_ = true;
  const int generation = generation_;
  quality_cancel_ = std::make_shared<std::atomic<bool>>(false);
  QPointer<ResultsPanel> self(this);
  // A copy of everything: the list may be replaced while the measures are computed.
  quality_thread_ =
      std::thread([self, generation, problem, solutions = solutions_, cancel = quality_cancel_] {
        // Background work: the GUI thread (and a running solve) come first.
        setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
        const auto deliver = [&](int index, const GraspQuality& q) {
          QMetaObject::invokeMethod(
              self.data(),
              [self, generation, index, q] {
                if (self) self->qualityArrived(generation, index, q);
              },
              Qt::QueuedConnection);
        };
        // The cheap measures of every grasp first, then robustness (a Newton solve per sample).
        std::vector<std::optional<GraspQuality>> done(solutions.size());
        for (int pass = 0; pass < 2; ++pass) {
          for (std::size_t i = 0; i < solutions.size(); ++i) {
            if (cancel->load()) return;
            try {
              if (pass == 0) {
                done[i] = computeGraspQuality(problem, solutions[i]);
              } else if (done[i]) {
                done[i]->robustness = estimateRobustness(problem, solutions[i], RobustnessOptions{},
                                                         done[i]->torque_length);
              }
            } catch (const std::exception&) {
              // Not measurable (a degenerate contact): the cells stay empty, it ranks last.
            }
            if (done[i]) deliver(static_cast<int>(i), *done[i]);
          }
        }
        QMetaObject::invokeMethod(
            self.data(),
            [self, generation] {
              if (!self || generation != self->generation_) return;
              self->quality_pending_ = false;
              emit self->qualitiesComputed();
            },
            Qt::QueuedConnection);
      });
}

void ResultsPanel::qualityArrived(int generation, int index, const GraspQuality& quality) {
  if (generation != generation_ || index < 0 || index >= count()) return;
  qualities_[static_cast<std::size_t>(index)] = quality;
  const bool sorting = table_->isSortingEnabled();
  table_->setSortingEnabled(false);
  for (int row = 0; row < table_->rowCount(); ++row) {
    if (table_->item(row, kRank)->data(Qt::UserRole).toInt() == index) fillQualityCells(row, index);
  }
  updateRanks();
  table_->setSortingEnabled(sorting);
}

void ResultsPanel::fillQualityCells(int row, int index) {
  const auto& q = qualities_[static_cast<std::size_t>(index)];
  const auto set = [&](int column, std::optional<double> v) {
    QTableWidgetItem* item = new NumberItem;
    if (v) {
      item->setData(Qt::DisplayRole, QString::number(*v, 'g', 4));
      item->setData(kSortRole, *v);
    }
    item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, column, item);
  };
  std::optional<double> eps, vol, stiff, robust;
  if (q) {
    eps = q->epsilon;
    vol = q->volume;
    if (q->stiffness_eigenvalues.size() > 0) stiff = q->stiffness_eigenvalues[0];
    if (q->robustness) robust = q->robustness->fraction;
  }
  set(kEpsilon, eps);
  set(kVolume, vol);
  set(kStiffness, stiff);
  set(kRobustness, robust);
}

QualityMeasure ResultsPanel::rankBy() const {
  const int i = rank_by_->currentIndex();
  return i >= 0 && i < int(std::size(kMeasures)) ? kMeasures[i] : QualityMeasure::kEnergy;
}

void ResultsPanel::setRankBy(QualityMeasure measure) {
  for (int i = 0; i < int(std::size(kMeasures)); ++i) {
    if (kMeasures[i] == measure) rank_by_->setCurrentIndex(i);
  }
}

std::vector<int> ResultsPanel::rankOrder() const {
  std::vector<int> order;
  for (std::size_t i : rankSolutions(solutions_, qualities_, rankBy()))
    order.push_back(static_cast<int>(i));
  return order;
}

void ResultsPanel::updateRanks() {
  if (solutions_.empty()) return;
  const std::vector<int> order = rankOrder();
  std::vector<int> rank(order.size());
  for (std::size_t pos = 0; pos < order.size(); ++pos)
    rank[static_cast<std::size_t>(order[pos])] = static_cast<int>(pos) + 1;
  const bool sorting = table_->isSortingEnabled();
  table_->setSortingEnabled(false);
  for (int row = 0; row < table_->rowCount(); ++row) {
    QTableWidgetItem* item = table_->item(row, kRank);
    const int index = item->data(Qt::UserRole).toInt();
    item->setData(Qt::DisplayRole, rank[static_cast<std::size_t>(index)]);
  }
  table_->setSortingEnabled(sorting);
  if (sorting && table_->horizontalHeader()->sortIndicatorSection() == kRank) {
    table_->sortByColumn(kRank, table_->horizontalHeader()->sortIndicatorOrder());
  }
}

void ResultsPanel::clear() {
  stopQualities();
  filling_ = true;
  table_->setRowCount(0);
  solutions_.clear();
  qualities_.clear();
  details_->clear();
  filling_ = false;
}

void ResultsPanel::setResult(const GraspProblem& problem, const SynthesisResult& result) {
  clear();
  filling_ = true;
  for (const GraspSolution* s : listedSolutions(result)) solutions_.push_back(*s);
  qualities_.assign(solutions_.size(), std::nullopt);
  table_->setSortingEnabled(false);  // rows would move while they are filled
  table_->setRowCount(count());
  for (int i = 0; i < count(); ++i) {
    const GraspSolution& s = solutions_[i];
    auto* rank = numberItem(i + 1);
    rank->setData(Qt::UserRole, i);
    table_->setItem(i, kRank, rank);
    table_->setItem(i, kEnergy, numberItem(s.energy));
    table_->setItem(i, kViolation, numberItem(s.max_violation));
    table_->setItem(i, kClearance, numberItem(s.clearance));
    table_->setItem(i, kTorque,
                    numberItem(s.torques.size() ? s.torques.cwiseAbs().maxCoeff() : 0.0));
    fillQualityCells(i, i);
    const bool copy = s.symmetric_copy_of >= 0 && s.symmetric_copy_of < count();
    auto* feasible = new QTableWidgetItem(!s.feasible ? tr("no")
                                          : copy      ? tr("yes, copy")
                                                      : tr("yes"));
    feasible->setFlags(feasible->flags() & ~Qt::ItemIsEditable);
    if (copy)
      feasible->setToolTip(
          tr("The grasp of start %1 turned by a rotation that maps the object "
             "and the load onto themselves: as good in every respect")
              .arg(solutions_[static_cast<std::size_t>(s.symmetric_copy_of)].start_index));
    table_->setItem(i, kFeasible, feasible);
    table_->setItem(i, kStart, numberItem(s.start_index));
  }
  updateRanks();
  table_->setSortingEnabled(true);
  table_->sortByColumn(kRank, Qt::AscendingOrder);  // best first, whatever was sorted before
  setUnit(QString::fromStdString(problem.hand->length_unit));
  filling_ = false;
  // Started once the caller's handler has returned (selection, drawing), so that the list
  // shows before the worker takes a core.
  quality_pending_ = !solutions_.empty();
  const int generation = generation_;
  QTimer::singleShot(0, this, [this, generation, problem] {
    if (generation == generation_) startQualities(problem);
  });
}

void ResultsPanel::setUnit(const QString& unit) {
  const int labels[] = {kEnergy, kClearance, kTorque, kStiffness};
  const QString texts[] = {tr("Energy [N·%1]").arg(unit), tr("Clearance [%1]").arg(unit),
                           tr("max |τ| [N·%1]").arg(unit), tr("Stiffness [N/%1]").arg(unit)};
  for (int k = 0; k < 4; ++k) table_->horizontalHeaderItem(labels[k])->setText(texts[k]);
}

void ResultsPanel::setStale(bool stale) {
  stale_ = stale;
  // Disabled: greyed, and no row can be chosen to draw a grasp of another problem.
  table_->setEnabled(!stale);
  if (stale) details_->clear();
}

int ResultsPanel::selectedIndex() const {
  const auto rows = table_->selectionModel()->selectedRows(kRank);
  if (rows.isEmpty()) return -1;
  return rows.front().data(Qt::UserRole).toInt();
}

void ResultsPanel::select(int index) {
  for (int row = 0; row < table_->rowCount(); ++row) {
    if (table_->item(row, kRank)->data(Qt::UserRole).toInt() == index) {
      table_->selectRow(row);
      return;
    }
  }
  table_->clearSelection();
}

const GraspSolution* ResultsPanel::solution(int index) const {
  return index >= 0 && index < count() ? &solutions_[index] : nullptr;
}

void ResultsPanel::showDetails(const GraspProblem& problem, const GraspSolution* solution) {
  if (solution) {
    details_->setHtml(graspDetailsHtml(problem, *solution));
  } else {
    details_->clear();
  }
}

render::GraspSceneOptions ResultsPanel::sceneOptions() const {
  render::GraspSceneOptions options;
  options.configurations.clear();
  const render::HandConfiguration configs[3] = {render::HandConfiguration::kTouching,
                                                render::HandConfiguration::kGrasping,
                                                render::HandConfiguration::kReference};
  for (int i = 0; i < 3; ++i) {
    if (toggles_[i]->isChecked()) options.configurations.push_back(configs[i]);
  }
  options.show_forces = toggles_[3]->isChecked();
  options.show_cones = toggles_[4]->isChecked();
  return options;
}

}  // namespace prehensile::gui
