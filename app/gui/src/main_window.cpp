#include "main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QCursor>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QImage>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <cmath>
#include <nlohmann/json.hpp>

#include "autosave.hpp"
#include "grasp_view.hpp"
#include "picking.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/core/plugin/hand_plugin.hpp"
#include "prehensile/render/gl_scene_renderer.hpp"
#include "prehensile/render/scene_builder.hpp"
#include "problem_panel.hpp"
#include "results_panel.hpp"
#include "solve_controller.hpp"

namespace prehensile::gui {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxRecent = 8;
constexpr int kAutosaveDelayMs = 3000;          // after an edit
constexpr int kSolveAutosaveIntervalMs = 2000;  // during a solve

const QStringList kMeshSuffixes = {"stl", "obj", "ply", "off"};

bool isMeshFile(const QString& path) {
  return kMeshSuffixes.contains(QFileInfo(path).suffix().toLower());
}

// Same geometry (the view need not be re-framed): the same object, or the same mesh with
// other regions.
bool sameShape(const GraspProblem& a, const GraspProblem& b) {
  if (a.object == b.object) return true;
  const auto* ma = dynamic_cast<const MeshSurface*>(a.object.get());
  const auto* mb = dynamic_cast<const MeshSurface*>(b.object.get());
  return ma && mb && ma->field() == mb->field();
}

// One problem edit; the edit has already happened when it is pushed, so the first redo()
// does nothing.
class ProblemEdit : public QUndoCommand {
 public:
  ProblemEdit(MainWindow* window, const QString& text, GraspProblem before, GraspProblem after)
      : QUndoCommand(text), window_(window), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { window_->applyProblem(before_); }
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    window_->applyProblem(after_);
  }
  // Resizing a region by slider sends many edits: one undo step for a run of them.
  int id() const override { return text().startsWith("Resize region") ? 1 : -1; }
  bool mergeWith(const QUndoCommand* other) override {
    if (other->id() != id() || other->text() != text()) return false;
    after_ = static_cast<const ProblemEdit*>(other)->after_;
    return true;
  }

 private:
  MainWindow* window_;
  GraspProblem before_, after_;
  bool first_ = true;
};

QString energyText(double e) { return std::isfinite(e) ? QString::number(e, 'g', 5) : "—"; }

// What the results depend on: the problem file without its name and search settings (starts,
// threads and seed change how the search runs, not what a grasp of the problem is). Empty
// when the problem cannot be written, which never matches. Written against no registry, so
// the hand is named by its sidecar path whatever the hand list.
std::string problemFingerprint(const GraspProblem& problem) {
  GraspProblem p = problem;
  p.name.clear();
  p.solver = decltype(p.solver){};
  p.source_path = "/";
  try {
    static const plugin::HandRegistry kNoHands;
    return serializeProblem(p, kNoHands);
  } catch (const std::exception&) {
    return {};
  }
}

// The object as a word for names: a mesh's file name without suffix, else the surface type.
std::string objectLabel(const GraspProblem& problem) {
  if (!problem.object) return "object";
  if (const auto* mesh = dynamic_cast<const MeshSurface*>(problem.object.get()))
    return mesh->spec().file.stem().string();
  return problem.object->type();
}

// Before a solve (or while the results are stale) the hand is drawn at rest beside the
// object, not touching it, so that the window shows both halves of the problem.
void addRestHand(render::Scene& scene, const GraspProblem& problem) {
  const HandModel& hand = *problem.hand;
  Eigen::VectorXd q =
      problem.rest_posture.size() == hand.dofCount() ? problem.rest_posture : hand.rest_posture;
  if (q.size() != hand.dofCount())
    q = Eigen::VectorXd::Zero(hand.dofCount()).cwiseMax(hand.dof_lower).cwiseMin(hand.dof_upper);
  render::Bounds object_box, hand_box;
  for (const Eigen::Vector3d& p : render::framingPoints(scene)) object_box.extend(p);
  render::Scene probe;
  render::addHand(probe, hand, Eigen::Isometry3d::Identity(), q, {}, "rest");
  for (const Eigen::Vector3d& p : render::framingPoints(probe)) hand_box.extend(p);
  if (hand_box.empty()) return;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  if (!object_box.empty()) {
    const Eigen::Vector3d object_centre = 0.5 * (object_box.lower + object_box.upper);
    const Eigen::Vector3d hand_centre = 0.5 * (hand_box.lower + hand_box.upper);
    const double gap = 0.25 * (object_box.upper - object_box.lower).maxCoeff();
    X_WP.translation() = object_centre - hand_centre;
    X_WP.translation().x() = object_box.upper.x() + gap - hand_box.lower.x();
  }
  const render::Color grey{0.45f, 0.47f, 0.52f, 1.0f};
  render::addHand(scene, hand, X_WP, q, grey, "rest");
  scene.legend.push_back({"hand at rest", grey});
}

// A problem name as a file name: letters, digits, '.', '_' and '-' only.
QString fileStem(const std::string& name) {
  QString stem = QString::fromStdString(name);
  stem.replace(QRegularExpression("[^A-Za-z0-9._-]+"), "-");
  return stem.isEmpty() ? QString("grasp") : stem;
}

}  // namespace

MainWindow::MainWindow(const std::vector<fs::path>& plugin_dirs, QWidget* parent)
    : QMainWindow(parent), catalog_(plugin_dirs) {
  setAcceptDrops(true);
  undo_ = new QUndoStack(this);
  solver_ = new SolveController(this);
  object_loader_ = new QFutureWatcher<MeshLoadResult>(this);
  autosave_timer_ = new QTimer(this);
  autosave_timer_->setSingleShot(true);
  autosave_timer_->setInterval(kAutosaveDelayMs);
  connect(autosave_timer_, &QTimer::timeout, this, [this] { autosaveNow(); });
  solve_autosave_timer_ = new QTimer(this);
  solve_autosave_timer_->setInterval(kSolveAutosaveIntervalMs);
  connect(solve_autosave_timer_, &QTimer::timeout, this, [this] { autosaveNow(); });

  view_ = new GraspView;
  view_->setObjectName("graspView");
  setCentralWidget(view_);

  // Left: the problem, and below it the solve controls.
  problem_panel_ = new ProblemPanel(catalog_);
  auto* left = new QWidget;
  auto* left_layout = new QVBoxLayout(left);
  left_layout->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea;
  scroll->setObjectName("problemScroll");
  scroll->setWidget(problem_panel_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  left_layout->addWidget(scroll, 1);
  auto* solve_row = new QHBoxLayout;
  solve_button_ = new QPushButton(tr("Solve"));
  solve_button_->setObjectName("solveButton");
  solve_button_->setToolTip(tr("Run the multi-start search (F5)"));
  cancel_button_ = new QPushButton(tr("Cancel"));
  cancel_button_->setObjectName("cancelButton");
  cancel_button_->setToolTip(tr("Stop the search and keep what was found (Esc)"));
  progress_ = new QProgressBar;
  progress_->setObjectName("solveProgress");
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setFormat(tr("%v / %m starts"));
  solve_row->addWidget(solve_button_);
  solve_row->addWidget(cancel_button_);
  solve_row->addWidget(progress_, 1);
  left_layout->addLayout(solve_row);
  progress_label_ = new QLabel(tr("Not solved yet"));
  progress_label_->setObjectName("progressLabel");
  progress_label_->setWordWrap(true);
  left_layout->addWidget(progress_label_);
  auto* left_dock = new QDockWidget(tr("Problem"), this);
  left_dock->setObjectName("problemDock");
  left_dock->setWidget(left);
  left_dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::LeftDockWidgetArea, left_dock);

  // Bottom: results and the log.
  results_panel_ = new ResultsPanel;
  log_ = new QPlainTextEdit;
  log_->setObjectName("logPanel");
  log_->setReadOnly(true);
  auto* tabs = new QTabWidget;
  tabs->addTab(results_panel_, tr("Grasps"));
  tabs->addTab(log_, tr("Log"));
  stale_banner_ = new QLabel(
      tr("These grasps were found for the problem before your last edits: they are not drawn. "
         "Solve again (F5), or undo the edits to see them."));
  stale_banner_->setObjectName("staleBanner");
  stale_banner_->setWordWrap(true);
  stale_banner_->setStyleSheet(
      "background: #fff3cd; color: #5c4400; border: 1px solid #e0c36c; padding: 4px;");
  stale_banner_->hide();
  auto* bottom = new QWidget;
  auto* bottom_layout = new QVBoxLayout(bottom);
  bottom_layout->setContentsMargins(0, 0, 0, 0);
  bottom_layout->setSpacing(2);
  bottom_layout->addWidget(stale_banner_);
  bottom_layout->addWidget(tabs, 1);
  auto* bottom_dock = new QDockWidget(tr("Results"), this);
  bottom_dock->setObjectName("resultsDock");
  bottom_dock->setWidget(bottom);
  bottom_dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::BottomDockWidgetArea, bottom_dock);
  resizeDocks({left_dock}, {470}, Qt::Horizontal);
  resizeDocks({bottom_dock}, {260}, Qt::Vertical);

  buildMenus();
  statusBar()->showMessage(tr("Ready"));
  // The package paths of the last run, each checked again (a folder may have gone since).
  for (const QString& saved : QSettings().value("packagePaths").toStringList()) {
    const QString entry = saved.trimmed();
    if (entry.isEmpty()) continue;
    if (const QString problem = packagePathProblem(entry); problem.isEmpty())
      package_paths_ << entry;
    else
      log(tr("A saved package path is left out ('%1'): %2").arg(entry, problem));
  }

  connect(solve_button_, &QPushButton::clicked, this, &MainWindow::solve);
  connect(cancel_button_, &QPushButton::clicked, this, &MainWindow::cancelSolve);
  connect(problem_panel_, &ProblemPanel::edited, this, &MainWindow::pushProblemEdit);
  connect(problem_panel_, &ProblemPanel::validityChanged, this, [this] { updateActions(); });
  connect(problem_panel_, &ProblemPanel::meshRequested, this, &MainWindow::askObject);
  connect(problem_panel_, &ProblemPanel::meshRescaleRequested, this, &MainWindow::rescaleMesh);
  connect(problem_panel_, &ProblemPanel::pickingChanged, this, [this](int row) {
    const bool on = row >= 0 && session_.problem.hand && row < problem_panel_->rowCount();
    if (on) {
      view_->setCursor(Qt::CrossCursor);
    } else {
      view_->unsetCursor();
    }
    if (stop_picking_action_) stop_picking_action_->setEnabled(on);
    if (on) {
      statusBar()->showMessage(
          tr("Click on the object to place the region of %1 (Esc: stop picking)")
              .arg(problem_panel_->rowName(row)));
    } else {
      statusBar()->showMessage(tr("Picking off"));
    }
  });
  connect(view_, &GraspView::clicked, this, [this](const QPointF& pixel) {
    const int row = problem_panel_->pickRow();
    if (solver_->running()) return;
    // With picking off, a click on a hand link chooses its contact site for the next click.
    if (row < 0) {
      pickSiteAt(pixel);
      return;
    }
    // One click places one region; the next click is the view's again.
    if (pickAt(row, pixel)) {
      const QString placed = statusBar()->currentMessage();
      stopPicking();
      statusBar()->showMessage(placed);
    }
  });
  connect(results_panel_, &ResultsPanel::selectionChanged, this, [this](int index) {
    session_.selected = index;
    results_panel_->showDetails(result_problem_ ? *result_problem_ : session_.problem,
                                stale_ ? nullptr : results_panel_->solution(index));
    updateScene(false);
    scheduleAutosave();
  });
  connect(results_panel_, &ResultsPanel::sceneOptionsChanged, this, [this] { updateScene(false); });
  connect(view_, &GraspView::rendererFailed, this, &MainWindow::reportError);
  connect(undo_, &QUndoStack::cleanChanged, this, [this] { updateTitle(); });

  connect(solver_, &SolveController::started, this, [this](int total) {
    live_done_ = live_feasible_ = 0;
    live_total_ = total;
    live_best_energy_ = NAN;
    updateCounters();
    solve_autosave_timer_->start();
  });
  connect(solver_, &SolveController::progressed, this,
          [this](int done, int total, int feasible, double best) {
            live_done_ = done;
            live_total_ = total;
            live_feasible_ = feasible;
            live_best_energy_ = best;
            updateCounters();
          });
  connect(solver_, &SolveController::bestFound, this, [this](const GraspSolution& best) {
    const bool first = !live_best_;
    live_best_ = best;
    if (redraw_pending_ || session_.selected >= 0) return;
    // Several improvements can arrive at once: draw only the latest, after the queue drains.
    redraw_pending_ = true;
    QTimer::singleShot(0, this, [this, first] {
      redraw_pending_ = false;
      if (!live_best_ || session_.selected >= 0) return;
      updateScene(first);
      results_panel_->showDetails(session_.problem, &*live_best_);
    });
  });
  connect(solver_, &SolveController::finished, this, [this](const SynthesisResult& result) {
    live_best_.reset();
    solve_autosave_timer_->stop();
    session_.result = result;
    session_.has_result = true;
    session_.selected = -1;
    result_problem_ = solving_problem_;
    result_fingerprint_ = problemFingerprint(solving_problem_);
    results_from_file_ = false;
    dirty_ = true;
    stale_ = false;
    updateActions();  // the controls come back before the (slower) redraw
    results_panel_->setResult(solving_problem_, result);
    results_panel_->setStale(false);
    stale_banner_->hide();
    const auto& st = result.stats;
    QString message = tr("%1 of %2 starts feasible, %3 distinct grasps, %4 s on %5 threads")
                          .arg(st.feasible)
                          .arg(st.starts)
                          .arg(st.distinct)
                          .arg(st.wall_time_ms / 1000.0, 0, 'f', 1)
                          .arg(st.threads);
    if (st.cancelled) {
      message = tr("Cancelled (the search stopped %1 ms after Cancel): ")
                    .arg(solver_->lastCancelLatencyMs(), 0, 'f', 0) +
                message;
    }
    if (st.stopped_by_budget > 0)
      message += tr("; %1 ran out of their iteration or time budget").arg(st.stopped_by_budget);
    if (result.solutions.empty() && result.has_best_infeasible &&
        result.best_infeasible.stop_reason != StopReason::kConverged &&
        !result.best_infeasible.violations.empty()) {
      const ConstraintViolation& v = result.best_infeasible.violations.front();
      message += tr(". Closest attempt: %1, max violation %2 in %3")
                     .arg(QString::fromUtf8(toString(result.best_infeasible.stop_reason)))
                     .arg(v.value, 0, 'g', 3)
                     .arg(QString::fromStdString(v.group));
    }
    if (result.solutions.empty() && !result.diagnosis.summary.empty()) {
      message += ". " + QString::fromStdString(result.diagnosis.summary);
    }
    updateCounters();
    updateTitle();
    log(message);
    statusBar()->showMessage(message);
    if (results_panel_->count() > 0) {
      results_panel_->select(0);  // redraws through selectionChanged
    } else {
      updateScene(false);
    }
    emit solveFinished();
    autosaveNow();
  });
  connect(solver_, &SolveController::failed, this, [this](const QString& message) {
    live_best_.reset();
    solve_autosave_timer_->stop();
    updateCounters();
    progress_label_->setText(tr("Solve failed"));
    reportError(tr("Solve failed: %1").arg(message));
    updateActions();
    emit solveFinished();
  });

  for (const QString& message : catalog_.loadErrors()) {
    log(tr("Hand skipped: %1").arg(message));
  }
  if (!catalog_.loadErrors().isEmpty()) {
    statusBar()->showMessage(tr("%n hand plugin(s) or sidecar(s) could not be loaded (see the Log)",
                                "", int(catalog_.loadErrors().size())));
  }
  autosave_ = std::make_unique<Autosave>();
  if (!autosave_->enabled()) log(tr("Autosave off: %1").arg(autosave_->error()));

  // Start from the first hand, so the window shows something to edit.
  if (catalog_.entries().empty()) {
    problem_panel_->setEnabled(false);
    reportError(
        tr("No hands found: set PREHENSILE_DATA to a folder with hands/*/*.hand.json, or "
           "PREHENSILE_PLUGIN_PATH to a folder of hand plugins"));
  } else {
    try {
      Session s;
      s.problem = defaultProblem(catalog_.load(0), catalog_.registry(),
                                 catalog_.entries()[0].initial_guess);
      setSession(std::move(s), true);
    } catch (const std::exception& e) {
      problem_panel_->setEnabled(false);
      reportError(QString::fromStdString(e.what()));
    }
  }
  rebuildRecentMenu();
  rebuildRecentObjectsMenu();
  updateActions();
  updateTitle();
  resize(1280, 800);  // fits a 1280 x 800 screen
}

// A clean exit: the autosave's destructor removes its files, so the next start offers
// nothing to restore.
MainWindow::~MainWindow() {
  object_loader_->waitForFinished();
  // ~QWidget destroys the children after this body; what they emit then (QUndoStack's
  // cleanChanged, for one) must not reach this half-destroyed window.
  for (QObject* child : findChildren<QObject*>()) child->disconnect(this);
}

void MainWindow::pushProblemEdit(const QString& what, const GraspProblem& before,
                                 const GraspProblem& edited) {
  const bool new_hand = before.hand != edited.hand;
  GraspProblem after = edited;
  // Another hand or object is another problem: its name (title, log, suggested file names)
  // must not be the old one's.
  if (new_hand || objectLabel(before) != objectLabel(after)) {
    after.name = after.hand->name + "-" + objectLabel(after);
    problem_panel_->setProblemName(after.name);
  }
  session_.problem = after;
  undo_->push(new ProblemEdit(this, what, before, after));
  // A grasp appearing or going (the hand at rest instead) is framed anew.
  const bool drawn_changed = updateStaleness();
  updateScene(new_hand || !sameShape(before, after) || drawn_changed);
  updateActions();
  updateTitle();
  scheduleAutosave();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&New"), QKeySequence::New, this, [this] { newSession(); });
  file->addAction(tr("&Open session or problem..."), QKeySequence::Open, this, [this] {
    const QString path = askPath(false, tr("Open"), tr("Sessions and problems (*.json)"));
    if (!path.isEmpty()) openFile(path);
  });
  file->addAction(tr("Open o&bject..."), QKeySequence(tr("Ctrl+Shift+O")), this,
                  &MainWindow::askObject);
  recent_objects_menu_ = file->addMenu(tr("Recent ob&jects"));
  QMenu* examples = file->addMenu(tr("Open &example"));
  for (const fs::path& dir : dataDirs()) {
    const QDir problems(QString::fromStdString((dir / "resources" / "problems").string()));
    for (const QFileInfo& info : problems.entryInfoList({"*.json"}, QDir::Files, QDir::Name)) {
      examples->addAction(info.completeBaseName(), this,
                          [this, path = info.absoluteFilePath()] { openProblem(path); });
    }
  }
  recent_menu_ = file->addMenu(tr("Open &recent"));
  file->addSeparator();
  file->addAction(tr("&Save session"), QKeySequence::Save, this, [this] {
    const QString path = session_path_.isEmpty()
                             ? askPath(true, tr("Save session"), tr("Sessions (*.json)"),
                                       suggestedFileName("session"))
                             : session_path_;
    if (!path.isEmpty()) saveSession(path);
  });
  file->addAction(tr("Save session &as..."), QKeySequence::SaveAs, this, [this] {
    const QString path =
        askPath(true, tr("Save session"), tr("Sessions (*.json)"), suggestedFileName("session"));
    if (!path.isEmpty()) saveSession(path);
  });
  file->addAction(tr("Save &problem as..."), QKeySequence(tr("Ctrl+Shift+P")), this, [this] {
    const QString path = askPath(true, tr("Save problem"), tr("Problem files (*.json)"),
                                 suggestedFileName("problem"));
    if (!path.isEmpty()) saveProblem(path);
  });
  file->addSeparator();
  export_solution_action_ =
      file->addAction(tr("Export so&lution file..."), QKeySequence(tr("Ctrl+E")), this, [this] {
        const QString path = askPath(true, tr("Export solution"), tr("Solution files (*.json)"),
                                     suggestedFileName("solution"));
        if (!path.isEmpty()) exportSolution(path);
      });
  file->addAction(tr("Export &picture..."), QKeySequence(tr("Ctrl+Shift+E")), this,
                  &MainWindow::askExportPicture);
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  // Not QUndoStack's own action: undo first takes back text the panel refused.
  undo_action_ = new QAction(tr("&Undo"), this);
  undo_action_->setObjectName("undoAction");
  undo_action_->setShortcut(QKeySequence::Undo);
  connect(undo_action_, &QAction::triggered, this, &MainWindow::undo);
  connect(undo_, &QUndoStack::undoTextChanged, this, [this](const QString& text) {
    undo_action_->setText(text.isEmpty() ? tr("&Undo") : tr("&Undo %1").arg(text));
  });
  connect(undo_, &QUndoStack::canUndoChanged, this, [this] { updateActions(); });
  redo_action_ = undo_->createRedoAction(this, tr("&Redo"));
  redo_action_->setShortcut(QKeySequence::Redo);
  edit->addAction(undo_action_);
  edit->addAction(redo_action_);
  edit->addSeparator();
  edit->addAction(tr("&Package paths..."), this, &MainWindow::editPackagePaths);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(tr("&Fit to scene"), QKeySequence(tr("F")), view_, &GraspView::fitToScene);
  int key = 1;
  for (render::ViewPreset preset : render::kAllViewPresets) {
    const QString name = QString::fromStdString(std::string(render::toString(preset)));
    view->addAction(tr("View from %1").arg(name), QKeySequence(QString::number(key++)), this,
                    [this, preset] { view_->setViewPreset(preset); });
  }
  view->addAction(tr("Face the &grasp (follow it)"), QKeySequence(QString::number(key++)), this,
                  [this] { view_->setViewPreset(render::ViewPreset::kGrasp); });

  QMenu* solve = menuBar()->addMenu(tr("&Solve"));
  solve_action_ = solve->addAction(tr("&Solve"), QKeySequence(tr("F5")), this, &MainWindow::solve);
  cancel_action_ =
      solve->addAction(tr("&Cancel"), QKeySequence(tr("Esc")), this, &MainWindow::cancelSolve);
  // Esc also ends picking; never enabled together with Cancel (a solve ends picking), so the
  // shortcut is never ambiguous.
  stop_picking_action_ =
      edit->addAction(tr("S&top picking"), QKeySequence(tr("Esc")), this, &MainWindow::stopPicking);
  stop_picking_action_->setEnabled(false);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Getting started"), QKeySequence::HelpContents, this,
                  &MainWindow::showGettingStarted);
  help->addAction(tr("&About Prehensile"), this, &MainWindow::showAbout);
}

QString aboutHtml(const HandCatalog& catalog, const QString& renderer) {
  const auto esc = [](const std::string& s) { return QString::fromStdString(s).toHtmlEscaped(); };
  QString plugins, data;
  for (const HandEntry& e : catalog.entries()) {
    if (e.plugin) {
      plugins += QString("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td></tr>")
                     .arg(esc(e.name), esc(e.display_name), esc(e.version), esc(e.file.string()))
                     .arg(plugin::kHandPluginApiVersion);
    } else {
      data += QString("<tr><td>%1</td><td>%2</td></tr>").arg(esc(e.name), esc(e.file.string()));
    }
  }
  QString html = QString(
                     "<h3>Prehensile %1</h3><p>Kinestatic grasp synthesis (Rosales, Suárez, "
                     "Gabiccini and Bicchi, ICRA 2012).</p>")
                     .arg(PREHENSILE_VERSION);
  html += "<p><b>Hand plugins</b> (plugin API " + QString::number(plugin::kHandPluginApiVersion) +
          ")</p>";
  html += plugins.isEmpty() ? QString("<p>none loaded</p>")
                            : "<table cellspacing=4><tr><th align=left>id</th><th "
                              "align=left>name</th><th align=left>version</th><th "
                              "align=left>file</th><th align=left>API</th></tr>" +
                                  plugins + "</table>";
  html += "<p><b>Data-only hands</b></p>";
  html += data.isEmpty() ? QString("<p>none</p>")
                         : "<table cellspacing=4><tr><th align=left>id</th><th "
                           "align=left>sidecar</th></tr>" +
                               data + "</table>";
  if (!catalog.loadErrors().isEmpty()) {
    html += "<p><b>Not loaded</b></p><ul>";
    for (const QString& e : catalog.loadErrors()) html += "<li>" + e.toHtmlEscaped() + "</li>";
    html += "</ul>";
  }
  html += QString(
              "<p><b>Libraries</b>: Qt %1 (built with %2), Eigen %3.%4.%5, nlohmann/json "
              "%6.%7.%8; the solver core links NLopt, assimp, FCL, Qhull and urdfdom "
              "(see <tt>prehensile-cli help</tt>).</p><p><b>3D view</b>: %9</p>")
              .arg(qVersion(), QT_VERSION_STR)
              .arg(EIGEN_WORLD_VERSION)
              .arg(EIGEN_MAJOR_VERSION)
              .arg(EIGEN_MINOR_VERSION)
              .arg(NLOHMANN_JSON_VERSION_MAJOR)
              .arg(NLOHMANN_JSON_VERSION_MINOR)
              .arg(NLOHMANN_JSON_VERSION_PATCH)
              .arg(renderer.toHtmlEscaped());
  return html;
}

void MainWindow::showAbout() {
  auto* box =
      new QMessageBox(QMessageBox::Information, tr("About Prehensile"),
                      aboutHtml(catalog_, view_->rendererDescription()), QMessageBox::Ok, this);
  box->setObjectName("aboutBox");
  box->setTextFormat(Qt::RichText);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

QString MainWindow::askPath(bool save, const QString& title, const QString& filter,
                            const QString& suggested) {
  QString dir = session_path_.isEmpty() ? QDir::currentPath() : QFileInfo(session_path_).path();
  if (!suggested.isEmpty()) dir = QDir(dir).filePath(suggested);
  return save ? QFileDialog::getSaveFileName(this, title, dir, filter)
              : QFileDialog::getOpenFileName(this, title, dir, filter);
}

QString MainWindow::suggestedFileName(const QString& kind) const {
  const QString stem = fileStem(session_.problem.name);
  if (kind == "session") return stem + ".session.json";
  if (kind == "solution") return stem + ".solution.json";
  if (kind == "picture") {
    const int rank = results_panel_->selectedIndex();
    return stem + (rank >= 0 && !stale_ ? QString("-grasp%1").arg(rank + 1) : QString()) + ".png";
  }
  return stem + ".json";
}

QString MainWindow::humanError(const QString& path, const std::exception& e) const {
  QString text = QString::fromStdString(e.what());
  // The heading names the file: its path again at the front of each line says nothing.
  const QString absolute = QFileInfo(path).absoluteFilePath();
  for (const QString& p : {path, absolute}) {
    if (!p.isEmpty()) text.replace(p + ": ", QString());
  }
  // nlohmann/json: "[json.exception.parse_error.101] parse error at line 3, column 1: syntax
  // error while parsing object - unexpected end of input; expected '}'".
  text.replace(QRegularExpression("\\[json\\.exception\\.[a-z_]+\\.\\d+\\]\\s*"), QString());
  text.replace(QRegularExpression("parse error at (line \\d+, column \\d+): syntax error while "
                                  "parsing [a-z ]+ - "),
               tr("not valid JSON at \\1: "));
  text.replace(QRegularExpression("parse error at (line \\d+, column \\d+): "),
               tr("not valid JSON at \\1: "));
  text.replace(QRegularExpression("invalid JSON: not valid JSON"), tr("not valid JSON"));
  // A long "last read: '...'" dump of the file's text: its start says where well enough.
  static const QRegularExpression dump("; last read: '([^\\n]*)'");
  if (const auto m = dump.match(text); m.hasMatch() && m.captured(1).size() > 40) {
    text.replace(m.capturedStart(0), m.capturedLength(0),
                 "; last read: '" + m.captured(1).left(20) + "…'");
  }
  return text;
}

ProblemSearchPaths MainWindow::searchPaths() const {
  ProblemSearchPaths search{dataDirs(), {}};
  std::string ignored;  // every entry was checked when it was set
  for (const QString& entry : package_paths_)
    addPackagePath(search.packages, entry.toStdString(), ignored);
  return search;
}

QString MainWindow::packagePathProblem(const QString& entry) const {
  PackagePaths check;
  std::string why;
  if (!addPackagePath(check, entry.toStdString(), why)) return QString::fromStdString(why);
  const fs::path& dir = check.packages.begin()->second;
  if (!fs::is_directory(dir))
    return tr("the folder '%1' does not exist").arg(QString::fromStdString(dir.string()));
  return {};
}

bool MainWindow::setPackagePaths(const QStringList& entries, QString* error, bool persist) {
  QStringList kept;
  for (int i = 0; i < entries.size(); ++i) {
    const QString entry = entries[i].trimmed();
    if (entry.isEmpty()) continue;
    if (const QString problem = packagePathProblem(entry); !problem.isEmpty()) {
      if (error) *error = tr("package path %1 ('%2'): %3").arg(i + 1).arg(entry, problem);
      return false;
    }
    kept << entry;
  }
  package_paths_ = kept;
  if (persist) QSettings().setValue("packagePaths", package_paths_);
  return true;
}

void MainWindow::editPackagePaths() {
  bool ok = false;
  QString text = package_paths_.join('\n');
  for (;;) {
    text = QInputDialog::getMultiLineText(
        this, tr("Package paths"),
        tr("Where hands' package://NAME/... meshes are: one NAME=DIR a line.\nSearched before "
           "a problem file's package_paths, ROS_PACKAGE_PATH and the folders above the URDF."),
        text, &ok);
    if (!ok) return;
    QString error;
    if (setPackagePaths(text.split('\n'), &error)) {
      log(tr("Package paths: %1")
              .arg(package_paths_.isEmpty() ? tr("none") : package_paths_.join(", ")));
      return;
    }
    reportError(error);
  }
}

void MainWindow::log(const QString& message) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("hh:mm:ss  ") + message);
}

void MainWindow::reportError(const QString& message) {
  log(tr("Error: %1").arg(message));
  statusBar()->showMessage(tr("Error: %1").arg(message.section('\n', 0, 0)));
  emit errorReported(message);
  if (dialogs_) {
    // open(), not exec(): no nested event loop, the window stays live.
    auto* box =
        new QMessageBox(QMessageBox::Warning, tr("Prehensile"), message, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  }
}

void MainWindow::setSession(Session session, bool refit) {
  session_ = std::move(session);
  live_best_.reset();
  stopPicking();
  problem_panel_->setProblem(session_.problem);
  result_problem_.reset();
  result_fingerprint_.clear();
  results_from_file_ = session_.has_result;
  dirty_ = false;
  stale_ = false;
  results_panel_->setStale(false);
  stale_banner_->hide();
  if (session_.has_result) {
    result_problem_ = session_.problem;
    result_fingerprint_ = problemFingerprint(session_.problem);
    results_panel_->setResult(session_.problem, session_.result);
  } else {
    results_panel_->clear();
    results_panel_->setUnit(QString::fromStdString(session_.problem.hand->length_unit));
  }
  const int selected = session_.selected;
  results_panel_->select(selected);  // emits selectionChanged, which updates the scene
  session_.selected = selected;
  results_panel_->showDetails(session_.problem, results_panel_->solution(selected));
  undo_->clear();
  updateScene(refit);
  updateActions();
  updateCounters();
  updateTitle();
  scheduleAutosave();
  emit sessionChanged();
}

void MainWindow::applyProblem(const GraspProblem& problem) {
  const bool new_hand = problem.hand != session_.problem.hand;
  const bool new_object = !sameShape(problem, session_.problem);
  session_.problem = problem;
  problem_panel_->setProblem(problem);
  const bool drawn_changed = updateStaleness();
  updateScene(new_hand || new_object || drawn_changed);
  updateActions();
  updateTitle();
  scheduleAutosave();
}

bool MainWindow::resultsStale() const { return stale_; }

bool MainWindow::updateStaleness() {
  const bool stale =
      session_.has_result && problemFingerprint(session_.problem) != result_fingerprint_;
  const bool changed = stale != stale_;
  stale_ = stale;
  stale_banner_->setVisible(stale);
  results_panel_->setStale(stale);
  if (!session_.has_result)
    results_panel_->setUnit(QString::fromStdString(session_.problem.hand->length_unit));
  if (changed && !stale && result_problem_) {
    // Back to the problem the grasps solve (undo): the selected one is shown again.
    results_panel_->showDetails(*result_problem_, results_panel_->solution(session_.selected));
  }
  updateCounters();
  return changed;
}

void MainWindow::updateCounters() {
  // Every count the window shows comes from here, so the bar, the line below it and the
  // status bar cannot disagree.
  if (solver_->running()) {
    progress_->setRange(0, std::max(1, live_total_));
    progress_->setValue(live_done_);
    progress_->setFormat(tr("%1 / %2 starts").arg(live_done_).arg(live_total_));
    progress_label_->setText(live_feasible_ > 0 ? tr("Solving: %1 feasible so far, best energy %2")
                                                      .arg(live_feasible_)
                                                      .arg(energyText(live_best_energy_))
                                                : tr("Solving: none feasible so far"));
    return;
  }
  const int requested_now = session_.problem.solver.starts;
  if (!session_.has_result) {
    progress_->setRange(0, std::max(1, requested_now));
    progress_->setValue(0);
    progress_->setFormat(tr("0 / %1 starts").arg(requested_now));
    progress_label_->setText(tr("Not solved yet"));
    return;
  }
  const SynthesisStats& st = session_.result.stats;
  const GraspProblem& solved = result_problem_ ? *result_problem_ : session_.problem;
  // A run's own request; an interrupted run's autosave counts only what was done.
  const int requested = std::max(st.starts, solved.solver.starts);
  progress_->setRange(0, std::max(1, requested));
  progress_->setValue(std::min(st.starts, requested));
  progress_->setFormat(st.cancelled ? tr("cancelled at %1 / %2").arg(st.starts).arg(requested)
                                    : tr("%1 / %2 starts").arg(st.starts).arg(requested));
  const int listed = results_panel_->count();
  QString line;
  if (session_.result.solutions.empty()) {
    line = tr("None of %1 starts feasible").arg(st.starts);
    if (listed > 0) line += tr("; listed: the closest attempt");
    // The whole diagnosis here: the status bar cuts a long one to its width.
    if (!session_.result.diagnosis.summary.empty())
      line += ". " + QString::fromStdString(session_.result.diagnosis.summary);
  } else {
    line = tr("%1 of %2 starts feasible, %3 distinct, %4 listed")
               .arg(st.feasible)
               .arg(st.starts)
               .arg(st.distinct)
               .arg(listed);
    if (listed < st.distinct)
      line += tr(" (the %1 of lowest energy: a result keeps at most %2)")
                  .arg(listed)
                  .arg(solved.solver.max_solutions);
  }
  if (results_from_file_) line += tr("; loaded from file");
  if (stale_) line += tr("; for an earlier problem");
  progress_label_->setText(line);
  progress_label_->setToolTip(line);
}

int MainWindow::pickingRow() const { return problem_panel_->pickRow(); }

void MainWindow::stopPicking() {
  if (problem_panel_->pickRow() >= 0) problem_panel_->setPickRow(-1);
  view_->unsetCursor();
  if (stop_picking_action_) stop_picking_action_->setEnabled(false);
}

void MainWindow::undo() {
  if (solver_->running()) return;
  if (problem_panel_->hasErrors()) {
    // The refused text is the newest change the user sees: it goes first.
    problem_panel_->revertRefused();
    statusBar()->showMessage(tr("Refused text taken back"));
    updateActions();
    return;
  }
  undo_->undo();
}

void MainWindow::showGettingStarted() {
  const QString docs = QString(PREHENSILE_DATA_DIR) + "/docs";
  const auto link = [&](const QString& file, const QString& text) {
    return QString("<a href='%1'>%2</a>")
        .arg(QUrl::fromLocalFile(docs + "/" + file).toString(), text.toHtmlEscaped());
  };
  const QString html =
      tr("<h3>Getting started</h3><ol>"
         "<li><b>Choose a hand and an object</b> in the <i>Problem</i> panel, or open one of "
         "the shipped problems with <i>File &gt; Open example</i> (example2 is the paper's "
         "hand pinching an ellipsoid).</li>"
         "<li><b>Set the contacts</b>: tick the fingers that touch, their friction and "
         "springs; to place a finger's region, choose it under <i>Pick region for</i> and "
         "click on the object.</li>"
         "<li><b>Solve</b> (F5) and compare the grasps listed under <i>Grasps</i>; select one "
         "to draw it. Save the session with Ctrl+S.</li></ol>"
         "<p>More: %1, %2, %3.</p>")
          .arg(link("workbench.md", tr("the workbench")),
               link("problem-format.md", tr("the problem file")),
               link("analysis.md", tr("the quality measures")));
  auto* box =
      new QMessageBox(QMessageBox::Information, tr("Getting started"), html, QMessageBox::Ok, this);
  box->setObjectName("gettingStartedBox");
  box->setTextFormat(Qt::RichText);
  box->setTextInteractionFlags(Qt::TextBrowserInteraction);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

void MainWindow::askExportPicture() {
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Export picture"));
  auto* form = new QFormLayout(&dialog);
  auto* preset = new QComboBox;
  const QSize view_size = view_->size() * view_->devicePixelRatioF();
  const QList<QSize> sizes = {view_size,         QSize(1280, 960),  QSize(1920, 1080),
                              QSize(2560, 1440), QSize(3840, 2160), QSize(1200, 1200)};
  preset->addItem(tr("as the view (%1 x %2)").arg(view_size.width()).arg(view_size.height()));
  for (int i = 1; i < sizes.size(); ++i)
    preset->addItem(tr("%1 x %2").arg(sizes[i].width()).arg(sizes[i].height()));
  preset->addItem(tr("other (type W x H)"));
  auto* custom = new QLineEdit(QString("%1x%2").arg(view_size.width()).arg(view_size.height()));
  custom->setEnabled(false);
  form->addRow(tr("Size"), preset);
  form->addRow(tr("W x H"), custom);
  connect(preset, &QComboBox::currentIndexChanged, custom, [custom, preset, sizes](int i) {
    custom->setEnabled(i == preset->count() - 1);
    if (i < sizes.size())
      custom->setText(QString("%1x%2").arg(sizes[i].width()).arg(sizes[i].height()));
  });
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  const auto size = parseImageSize(custom->text());
  if (!size) {
    reportError(tr("Picture size '%1': expected W x H, e.g. 1920x1080, each 16 to %2")
                    .arg(custom->text())
                    .arg(GraspView::kMaxExportSide));
    return;
  }
  const QString path =
      askPath(true, tr("Export picture"), tr("PNG pictures (*.png)"), suggestedFileName("picture"));
  if (!path.isEmpty()) exportPng(path, *size);
}

std::optional<QSize> parseImageSize(const QString& text) {
  static const QRegularExpression re("^\\s*(\\d+)\\s*[xX×*]\\s*(\\d+)\\s*$");
  const auto m = re.match(text);
  if (!m.hasMatch()) return std::nullopt;
  const int w = m.captured(1).toInt(), h = m.captured(2).toInt();
  if (w < 16 || h < 16 || w > GraspView::kMaxExportSide || h > GraspView::kMaxExportSide)
    return std::nullopt;
  return QSize(w, h);
}

void MainWindow::updateScene(bool refit) {
  if (!session_.problem.hand) return;
  // A grasp of another problem (stale results) would draw a hand through the new object.
  const GraspSolution* shown = stale_ ? nullptr : results_panel_->solution(session_.selected);
  if (!shown && live_best_) shown = &*live_best_;
  try {
    render::GraspSceneOptions options = results_panel_->sceneOptions();
    render::Scene scene;
    if (shown) {
      scene = render::buildGraspScene(session_.problem, *shown, options);
    } else {
      // No grasp yet: the object, and the hand at rest beside it.
      GraspSolution none;
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(session_.problem.hand->dofCount());
      none.q_touching = none.q_grasping = none.q_reference = none.torques = zero;
      options.configurations.clear();
      scene = render::buildGraspScene(session_.problem, none, options);
      addRestHand(scene, session_.problem);
    }
    if (options.show_regions) addMeshPatchRegions(scene, session_.problem, options.region_alpha);
    view_->setScene(std::move(scene), refit);
  } catch (const std::exception& e) {
    reportError(tr("Cannot draw the grasp: %1").arg(e.what()));
  }
}

void MainWindow::updateActions() {
  const bool running = solver_->running();
  const bool can_solve = !running && session_.problem.hand && !problem_panel_->hasErrors();
  solve_button_->setEnabled(can_solve);
  solve_action_->setEnabled(can_solve);
  cancel_button_->setEnabled(running);
  cancel_action_->setEnabled(running);
  problem_panel_->setEnabled(!running && session_.problem.hand && !loadingObject());
  export_solution_action_->setEnabled(session_.has_result && !stale_);
  // The running solve owns a copy of the problem; undoing under it would orphan its results.
  undo_action_->setEnabled(!running && (undo_->canUndo() || problem_panel_->hasErrors()));
  redo_action_->setEnabled(!running && undo_->canRedo());
}

void MainWindow::updateTitle() {
  // The problem's name first: it follows the hand and object; the file is where it is kept.
  const QString name = QString::fromStdString(session_.problem.name);
  setWindowTitle(
      session_path_.isEmpty()
          ? tr("%1[*] — Prehensile").arg(name)
          : tr("%1 (%2)[*] — Prehensile").arg(name, QFileInfo(session_path_).fileName()));
  setWindowModified(unsavedChanges());
}

bool MainWindow::solving() const { return solver_->running(); }

double MainWindow::lastCancelLatencyMs() const { return solver_->lastCancelLatencyMs(); }

void MainWindow::solve() {
  if (solver_->running()) return;
  if (problem_panel_->hasErrors()) {
    reportError(tr("Fix the problem first:\n%1").arg(problem_panel_->errorText()));
    return;
  }
  try {
    validate(session_.problem);
  } catch (const std::exception& e) {
    reportError(QString::fromStdString(e.what()));
    return;
  }
  stopPicking();
  live_best_.reset();
  solving_problem_ = session_.problem;
  live_done_ = live_feasible_ = 0;
  live_total_ = session_.problem.solver.starts;
  live_best_energy_ = NAN;
  // The old results go: the list will hold the new run's.
  session_.result = {};
  session_.has_result = false;
  session_.selected = -1;
  stale_ = false;
  stale_banner_->hide();
  results_panel_->setStale(false);
  results_panel_->clear();
  log(tr("Solving %1: %2 starts, seed %3")
          .arg(QString::fromStdString(session_.problem.name))
          .arg(session_.problem.solver.starts)
          .arg(session_.problem.solver.seed));
  statusBar()->showMessage(tr("Solving..."));
  solver_->start(session_.problem);
  updateActions();
  updateCounters();
}

void MainWindow::cancelSolve() {
  if (!solver_->running()) return;
  solver_->cancel();
  statusBar()->showMessage(tr("Cancelling..."));
}

bool MainWindow::openFile(const QString& path) {
  const std::string kind = sniffFileKind(path.toStdString());
  if (kind == "problem") return openProblem(path);
  return openSession(path);  // also reports unreadable files with the session's message
}

bool MainWindow::openSession(const QString& path) {
  if (solver_->running()) {
    reportError(tr("Cancel the running solve before opening a file"));
    return false;
  }
  Session loaded;
  try {
    loaded = parseSession(readTextFile(path.toStdString()), path.toStdString(), catalog_.registry(),
                          searchPaths());
  } catch (const std::exception& e) {
    // Which kind of file it is, even when it is too broken to parse: its "format" line.
    QString kind = tr("the file %1 (a session or problem file was expected)");
    QFile file(path);
    if (file.open(QIODevice::ReadOnly)) {
      const QByteArray head = file.read(4096);
      if (head.contains("prehensile-session/")) kind = tr("the session file %1");
      if (head.contains("prehensile-problem/")) kind = tr("the problem file %1");
    }
    reportError(
        tr("Cannot open %1:\n%2").arg(kind.arg(QFileInfo(path).fileName()), humanError(path, e)));
    return false;
  }
  session_path_ = QFileInfo(path).absoluteFilePath();
  setSession(std::move(loaded), true);
  addRecent(session_path_);
  log(tr("Opened session %1").arg(path));
  statusBar()->showMessage(tr("Opened %1").arg(path));
  return true;
}

bool MainWindow::saveSession(const QString& path) {
  try {
    Session saved = session_;
    if (stale_) {
      // Results of another problem would be read back as this one's: they stay out.
      saved.result = {};
      saved.has_result = false;
      saved.selected = -1;
    }
    const std::string text = serializeSession(
        saved, QFileInfo(path).absoluteFilePath().toStdString(), catalog_.registry());
    writeTextFileAtomically(path, text);
  } catch (const std::exception& e) {
    reportError(tr("Cannot save the session:\n%1").arg(e.what()));
    return false;
  }
  session_path_ = QFileInfo(path).absoluteFilePath();
  dirty_ = false;
  undo_->setClean();
  addRecent(session_path_);
  updateTitle();
  log(tr("Saved session %1").arg(path));
  statusBar()->showMessage(tr("Saved %1").arg(path));
  return true;
}

bool MainWindow::openProblem(const QString& path) {
  if (solver_->running()) {
    reportError(tr("Cancel the running solve before opening a file"));
    return false;
  }
  Session loaded;
  try {
    loaded.problem = readProblemFile(path.toStdString(), catalog_.registry(), searchPaths());
  } catch (const std::exception& e) {
    reportError(tr("Cannot open the problem file %1:\n%2")
                    .arg(QFileInfo(path).fileName(), humanError(path, e)));
    return false;
  }
  session_path_.clear();
  setSession(std::move(loaded), true);
  addRecent(QFileInfo(path).absoluteFilePath());
  log(tr("Opened problem %1").arg(path));
  statusBar()->showMessage(tr("Opened %1").arg(path));
  return true;
}

bool MainWindow::saveProblem(const QString& path) {
  try {
    GraspProblem problem = session_.problem;
    problem.source_path = QFileInfo(path).absoluteFilePath().toStdString();
    writeTextFileAtomically(path, serializeProblem(problem, catalog_.registry()));
  } catch (const std::exception& e) {
    reportError(tr("Cannot save the problem:\n%1").arg(e.what()));
    return false;
  }
  log(tr("Saved problem %1 (run it headless: prehensile-cli solve %1 --out sol.json)").arg(path));
  statusBar()->showMessage(tr("Saved %1").arg(path));
  return true;
}

bool MainWindow::exportSolution(const QString& path) {
  if (!session_.has_result) {
    reportError(tr("Nothing to export: solve first"));
    return false;
  }
  if (stale_) {
    reportError(
        tr("The grasps were found for the problem before the last edits: solve again, or undo "
           "the edits, before exporting them"));
    return false;
  }
  try {
    writeTextFileAtomically(
        path, serializeSolution(session_.problem, session_.result, PREHENSILE_DATA_DIR));
  } catch (const std::exception& e) {
    reportError(tr("Cannot export the solution:\n%1").arg(e.what()));
    return false;
  }
  log(tr("Exported solution %1").arg(path));
  statusBar()->showMessage(tr("Exported %1").arg(path));
  return true;
}

bool MainWindow::exportPng(const QString& path, QSize size) {
  const QImage image = view_->grabImage(size);
  if (image.isNull()) {
    reportError(tr("Cannot draw a %1 x %2 picture (at most %3 pixels a side)")
                    .arg(size.width())
                    .arg(size.height())
                    .arg(GraspView::kMaxExportSide));
    return false;
  }
  if (!image.save(path, "PNG")) {
    reportError(tr("Cannot write the picture %1").arg(path));
    return false;
  }
  log(tr("Exported picture %1 (%2 x %3)").arg(path).arg(image.width()).arg(image.height()));
  statusBar()->showMessage(tr("Exported %1").arg(path));
  return true;
}

QStringList MainWindow::recentFiles() const {
  return QSettings().value("recentFiles").toStringList();
}

void MainWindow::addRecent(const QString& path) {
  QStringList files = recentFiles();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecent) files.removeLast();
  QSettings().setValue("recentFiles", files);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  const QStringList files = recentFiles();
  for (const QString& path : files) {
    recent_menu_->addAction(QFileInfo(path).fileName() + "  (" + QFileInfo(path).path() + ")", this,
                            [this, path] { openFile(path); });
  }
  recent_menu_->setEnabled(!files.isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  for (const QUrl& url : event->mimeData()->urls()) {
    const QString path = url.toLocalFile();
    if (url.isLocalFile() && (path.endsWith(".json", Qt::CaseInsensitive) || isMeshFile(path))) {
      event->acceptProposedAction();
      return;
    }
  }
}

void MainWindow::dragMoveEvent(QDragMoveEvent* event) { event->acceptProposedAction(); }

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& url : event->mimeData()->urls()) {
    if (!url.isLocalFile()) continue;
    const QString path = url.toLocalFile();
    event->acceptProposedAction();
    if (isMeshFile(path)) {
      const QString unit = askMeshUnit(path);
      if (!unit.isEmpty()) openObject(path, unit);
    } else {
      openFile(path);
    }
    return;
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeSave(true)) {
    event->ignore();
    return;
  }
  solver_->cancel();  // the controller's destructor waits for the thread
  event->accept();
}

bool MainWindow::unsavedChanges() const { return dirty_ || !undo_->isClean(); }

bool MainWindow::maybeSave(bool closing) {
  if (!unsavedChanges()) return true;
  QMessageBox::StandardButton answer = QMessageBox::NoButton;
  if (unsaved_answer_) {
    answer = unsaved_answer_();
  } else if (dialogs_) {
    QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"),
                    tr("%1 has changes that are not saved. Save them?")
                        .arg(QString::fromStdString(session_.problem.name)),
                    QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
    box.setObjectName("unsavedChangesBox");
    box.setDefaultButton(QMessageBox::Save);
    answer = static_cast<QMessageBox::StandardButton>(box.exec());
  } else {
    // Nobody to ask: nothing is lost, the next start offers the autosave back.
    if (closing && autosave_ && autosave_->enabled()) {
      autosaveNow();
      autosave_->keep();
    }
    return true;
  }
  if (answer == QMessageBox::Save) {
    QString path = session_path_;
    if (path.isEmpty() && dialogs_)
      path =
          askPath(true, tr("Save session"), tr("Sessions (*.json)"), suggestedFileName("session"));
    return !path.isEmpty() && saveSession(path);
  }
  if (answer == QMessageBox::Discard) {
    log(tr("Changes discarded"));
    return true;  // a clean exit removes the autosave
  }
  return false;
}

bool MainWindow::newSession() {
  if (solver_->running()) {
    reportError(tr("Cancel the running solve before starting a new session"));
    return false;
  }
  if (catalog_.entries().empty() || !maybeSave(false)) return false;
  try {
    int index = session_.problem.hand ? catalog_.find(session_.problem.hand->sidecar_path) : 0;
    if (index < 0) index = 0;
    Session s;
    s.problem = defaultProblem(catalog_.load(index), catalog_.registry(),
                               catalog_.entries()[index].initial_guess);
    session_path_.clear();
    setSession(std::move(s), true);
  } catch (const std::exception& e) {
    reportError(QString::fromStdString(e.what()));
    return false;
  }
  log(tr("New session: %1").arg(QString::fromStdString(session_.problem.name)));
  statusBar()->showMessage(tr("New session"));
  return true;
}

// Mesh objects.

bool MainWindow::loadingObject() const { return object_loader_->isRunning(); }

void MainWindow::askObject() {
  const QString path = askPath(false, tr("Open object"),
                               tr("Meshes (*.stl *.obj *.ply *.off);;STL (*.stl);;OBJ (*.obj);;"
                                  "PLY (*.ply);;OFF (*.off);;All files (*)"));
  if (path.isEmpty()) return;
  const QString unit = askMeshUnit(path);
  if (!unit.isEmpty()) openObject(path, unit);
}

QString MainWindow::askMeshUnit(const QString& path) {
  if (!dialogs_) return "auto";
  QStringList items = {tr("guess from its size (m or mm)")};
  for (const std::string& u : meshUnits()) items << QString::fromStdString(u);
  bool ok = false;
  const QString item = QInputDialog::getItem(
      this, tr("Open object"),
      tr("Length unit of %1\n(the hand's unit is %2; you can change it later)")
          .arg(QFileInfo(path).fileName(),
               QString::fromStdString(session_.problem.hand ? session_.problem.hand->length_unit
                                                            : std::string("?"))),
      items, 0, false, &ok);
  if (!ok) return {};
  return item == items.front() ? QString("auto") : item;
}

bool MainWindow::openObject(const QString& path, const QString& unit, double scale) {
  if (solver_->running() || loadingObject()) {
    reportError(tr("Wait for the running solve or load to finish before opening an object"));
    return false;
  }
  if (!session_.problem.hand) {
    reportError(tr("Choose a hand before opening an object"));
    return false;
  }
  if (session_.problem.hand->planar) {
    reportError(tr("A planar hand needs a planar object; a mesh is spatial"));
    return false;
  }
  MeshLoadRequest request;
  request.file = path.toStdString();
  request.unit = unit.toStdString();
  request.scale = scale;
  request.hand_unit = session_.problem.hand->length_unit;
  for (const Finger& f : session_.problem.hand->fingers) request.finger_names.push_back(f.name);
  const bool rescale = false;
  log(tr("Loading object %1...").arg(path));
  statusBar()->showMessage(tr("Loading %1...").arg(path));
  object_loader_->disconnect(this);
  connect(object_loader_, &QFutureWatcher<MeshLoadResult>::finished, this,
          [this, path, rescale] { meshLoaded(object_loader_->result(), path, rescale); });
  object_loader_->setFuture(QtConcurrent::run([request] { return loadMeshObject(request); }));
  updateActions();
  return true;
}

void MainWindow::rescaleMesh(const QString& unit, double scale) {
  const auto* mesh = dynamic_cast<const MeshSurface*>(session_.problem.object.get());
  if (!mesh || solver_->running() || loadingObject()) return;
  MeshLoadRequest request;
  request.file = mesh->spec().file;
  request.unit = unit.toStdString();
  request.scale = scale;
  request.hand_unit = session_.problem.hand->length_unit;
  for (const Finger& f : session_.problem.hand->fingers) request.finger_names.push_back(f.name);
  request.regions = mesh->spec().regions;
  request.previous_scale = mesh->spec().scale;
  const QString path = QString::fromStdString(mesh->spec().file.string());
  log(tr("Rescaling object %1...").arg(path));
  object_loader_->disconnect(this);
  connect(object_loader_, &QFutureWatcher<MeshLoadResult>::finished, this,
          [this, path] { meshLoaded(object_loader_->result(), path, true); });
  object_loader_->setFuture(QtConcurrent::run([request] { return loadMeshObject(request); }));
  updateActions();
}

void MainWindow::meshLoaded(const MeshLoadResult& result, const QString& path, bool rescale) {
  updateActions();
  if (!result.object) {
    reportError(tr("Cannot open the object:\n%1").arg(QString::fromStdString(result.error)));
    if (rescale) problem_panel_->setProblem(session_.problem);  // the old unit again
    return;
  }
  const GraspProblem before = session_.problem;
  GraspProblem after = withObject(before, result.object);
  try {
    validate(after);
  } catch (const std::exception& e) {
    reportError(tr("Cannot use the object %1:\n%2").arg(path, e.what()));
    if (rescale) problem_panel_->setProblem(session_.problem);
    return;
  }
  if (!rescale) stopPicking();  // a click now would place a region on the new object unasked
  problem_panel_->setProblem(after);
  pushProblemEdit(
      rescale ? tr("Rescale object") : tr("Open object %1").arg(QFileInfo(path).fileName()), before,
      after);
  if (!rescale) addRecentObject(QFileInfo(path).absoluteFilePath());
  log(tr("Opened object %1: %2").arg(path, QString::fromStdString(result.note)));
  statusBar()->showMessage(tr("Opened %1").arg(path));
  emit objectLoaded();
}

QStringList MainWindow::recentObjects() const {
  return QSettings().value("recentObjects").toStringList();
}

void MainWindow::addRecentObject(const QString& path) {
  QStringList files = recentObjects();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecent) files.removeLast();
  QSettings().setValue("recentObjects", files);
  rebuildRecentObjectsMenu();
}

void MainWindow::rebuildRecentObjectsMenu() {
  recent_objects_menu_->clear();
  const QStringList files = recentObjects();
  for (const QString& path : files) {
    recent_objects_menu_->addAction(
        QFileInfo(path).fileName() + "  (" + QFileInfo(path).path() + ")", this, [this, path] {
          const QString unit = askMeshUnit(path);
          if (!unit.isEmpty()) openObject(path, unit);
        });
  }
  recent_objects_menu_->setEnabled(!files.isEmpty());
}

// Picking.

bool MainWindow::pickAt(int row, const QPointF& pixel) {
  if (!session_.problem.object || solver_->running()) return false;
  const Ray ray =
      pixelRay(view_->camera(), view_->width(), view_->height(), {pixel.x(), pixel.y()});
  const auto hit = pickSurface(*session_.problem.object, ray);
  if (!hit) {
    statusBar()->showMessage(tr("No object under the cursor"));
    return false;
  }
  if (!problem_panel_->applyPick(row, *hit)) {
    statusBar()->showMessage(problem_panel_->pickError());
    return false;
  }
  statusBar()->showMessage(tr("Region of %1 at (%2, %3, %4)")
                               .arg(problem_panel_->rowName(row))
                               .arg(hit->point.x(), 0, 'g', 4)
                               .arg(hit->point.y(), 0, 'g', 4)
                               .arg(hit->point.z(), 0, 'g', 4));
  return true;
}

int MainWindow::pickSiteAt(const QPointF& pixel) {
  if (!session_.problem.hand || solver_->running()) return -1;
  const Ray ray =
      pixelRay(view_->camera(), view_->width(), view_->height(), {pixel.x(), pixel.y()});
  const auto link = pickLink(view_->scene(), ray);
  if (!link) return -1;
  if (session_.problem.object) {
    // The object in front of the hand takes the click (a click that picks nothing).
    const auto object = pickSurface(*session_.problem.object, ray);
    if (object && object->t < link->t) return -1;
  }
  const HandModel& hand = *session_.problem.hand;
  const QString name = QString::fromStdString(hand.links[link->link].name);
  QStringList on_link, linked;
  int site = -1;
  for (int s = 0; s < int(hand.sites.size()); ++s) {
    if (hand.sites[s].link == link->link) {
      on_link << QString::fromStdString(hand.sites[s].name);
      if (site < 0) site = s;
    }
    linked << QString::fromStdString(hand.links[hand.sites[s].link].name);
  }
  linked.removeDuplicates();
  QString message;
  if (site < 0) {
    message =
        hand.sites.empty()
            ? tr("Link %1 has no contact site: this hand names none").arg(name)
            : tr("Link %1 has no contact site; the sites are on %2").arg(name, linked.join(", "));
    log(message);
    statusBar()->showMessage(message);
    return -1;
  }
  problem_panel_->setPickRow(problem_panel_->siteRow(site));
  message = on_link.size() == 1
                ? tr("Link %1: site %2. Click on the object to place its region (Esc: stop)")
                      .arg(name, on_link.front())
                : tr("Link %1 has %2 sites (%3): the first, %4, is chosen (another one under "
                     "Pick region for). Click on the object to place its region (Esc: stop)")
                      .arg(name)
                      .arg(on_link.size())
                      .arg(on_link.join(", "), on_link.front());
  log(message);
  statusBar()->showMessage(message);
  return site;
}

// Autosave.

QString MainWindow::autosavePath() const {
  return autosave_ && autosave_->enabled() ? autosave_->sessionPath() : QString();
}

void MainWindow::scheduleAutosave() {
  if (autosave_ && autosave_->enabled()) autosave_timer_->start();
}

Session MainWindow::sessionForAutosave() const {
  Session s = session_;
  if (stale_) {
    s.result = {};
    s.has_result = false;
    s.selected = -1;
  }
  if (solver_->running() && live_best_) {
    // The search so far: its best grasp, flagged as an interrupted run.
    s.result = {};
    s.result.solutions.push_back(*live_best_);
    s.result.stats.starts = live_done_;
    s.result.stats.feasible = live_feasible_;
    s.result.stats.distinct = 1;
    s.result.stats.seed = session_.problem.solver.seed;
    s.result.stats.cancelled = true;
    s.has_result = true;
    s.selected = 0;
  }
  return s;
}

void MainWindow::autosaveNow() {
  autosave_timer_->stop();
  if (!autosave_ || !autosave_->enabled() || !session_.problem.hand) return;
  try {
    const std::string text = serializeSession(
        sessionForAutosave(), autosave_->sessionPath().toStdString(), catalog_.registry());
    autosave_->write(text);
  } catch (const std::exception& e) {
    if (!autosave_failed_) log(tr("Autosave failed: %1").arg(e.what()));
    autosave_failed_ = true;
    return;
  }
  autosave_failed_ = false;
  emit autosaved(autosave_->sessionPath());
}

bool MainWindow::restoreAutosave(const QString& path) {
  Session loaded;
  try {
    loaded = parseSession(readTextFile(path.toStdString()), path.toStdString(), catalog_.registry(),
                          searchPaths());
  } catch (const std::exception& e) {
    reportError(tr("Cannot restore the autosaved session:\n%1").arg(e.what()));
    return false;
  }
  session_path_.clear();
  setSession(std::move(loaded), true);
  dirty_ = true;  // it is in no file but the autosave
  updateTitle();
  log(tr("Restored the session of a workbench that did not exit cleanly (%1)").arg(path));
  statusBar()->showMessage(tr("Restored the autosaved session"));
  autosaveNow();  // this window owns it now
  return true;
}

bool MainWindow::checkAutosave(AutosaveChoice choice) {
  if (!autosave_ || !autosave_->enabled()) {
    if (choice == AutosaveChoice::kRestore) log(tr("Nothing to restore: autosave is off"));
    return false;
  }
  bool restored = false;
  bool found = false;
  for (const Autosave::Orphan& orphan : autosave_->orphans()) {
    if (!QFileInfo::exists(orphan.session_path)) {
      Autosave::discard(orphan);  // killed before its first autosave
      continue;
    }
    found = true;
    if (restored) {
      log(tr("Older autosave kept: %1").arg(orphan.session_path));
      continue;
    }
    AutosaveChoice what = choice;
    if (what == AutosaveChoice::kAsk) {
      QMessageBox box(QMessageBox::Question, tr("Restore session"),
                      tr("The workbench did not exit cleanly (process %1). Restore the session "
                         "it autosaved at %2?")
                          .arg(orphan.pid)
                          .arg(QLocale().toString(orphan.modified, QLocale::ShortFormat)),
                      QMessageBox::NoButton, this);
      QPushButton* restore = box.addButton(tr("Restore"), QMessageBox::AcceptRole);
      QPushButton* discard = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
      box.addButton(tr("Not now"), QMessageBox::RejectRole);
      box.setDefaultButton(restore);
      box.exec();
      if (box.clickedButton() == restore) {
        what = AutosaveChoice::kRestore;
      } else if (box.clickedButton() == discard) {
        what = AutosaveChoice::kDiscard;
      } else {
        continue;  // kept for the next start
      }
    }
    if (what == AutosaveChoice::kRestore) {
      restored = restoreAutosave(orphan.session_path);
      if (!restored) continue;  // unreadable: kept, so that nothing is lost
    } else {
      log(tr("Discarded the autosaved session %1").arg(orphan.session_path));
    }
    Autosave::discard(orphan);
  }
  if (!found && choice == AutosaveChoice::kRestore) {
    log(tr("Nothing to restore: no autosaved session of a workbench that exited without "
           "saving is in %1")
            .arg(autosave_->directory()));
    statusBar()->showMessage(tr("No autosaved session to restore"));
  }
  return restored;
}

}  // namespace prehensile::gui
