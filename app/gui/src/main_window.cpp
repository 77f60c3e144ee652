#include "main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImage>
#include <QInputDialog>
#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <cmath>
#include <nlohmann/json.hpp>

#include "autosave.hpp"
#include "grasp_view.hpp"
#include "picking.hpp"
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

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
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
  auto* bottom_dock = new QDockWidget(tr("Results"), this);
  bottom_dock->setObjectName("resultsDock");
  bottom_dock->setWidget(tabs);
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
  connect(problem_panel_, &ProblemPanel::pickingChanged, this, [this](int finger) {
    if (finger < 0) {
      statusBar()->showMessage(tr("Picking off"));
    } else {
      statusBar()->showMessage(
          tr("Click on the object to place the region of %1")
              .arg(QString::fromStdString(session_.problem.hand->fingers[finger].name)));
    }
  });
  connect(view_, &GraspView::clicked, this, [this](const QPointF& pixel) {
    const int finger = problem_panel_->pickFinger();
    if (finger >= 0 && !solver_->running()) pickAt(finger, pixel);
  });
  connect(results_panel_, &ResultsPanel::selectionChanged, this, [this](int index) {
    session_.selected = index;
    results_panel_->showDetails(session_.problem, results_panel_->solution(index));
    updateScene(false);
    scheduleAutosave();
  });
  connect(results_panel_, &ResultsPanel::sceneOptionsChanged, this, [this] { updateScene(false); });
  connect(view_, &GraspView::rendererFailed, this, &MainWindow::reportError);
  connect(undo_, &QUndoStack::cleanChanged, this, [this] { updateTitle(); });

  connect(solver_, &SolveController::started, this, [this](int total) {
    progress_->setRange(0, total);
    progress_->setValue(0);
    progress_label_->setText(tr("Solving: 0 feasible so far"));
    live_done_ = live_feasible_ = 0;
    solve_autosave_timer_->start();
  });
  connect(
      solver_, &SolveController::progressed, this,
      [this](int done, int total, int feasible, double best) {
        progress_->setRange(0, total);
        progress_->setValue(done);
        live_done_ = done;
        live_feasible_ = feasible;
        progress_label_->setText(
            tr("Solving: %1 feasible so far, best energy %2").arg(feasible).arg(energyText(best)));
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
    updateActions();  // the controls come back before the (slower) redraw
    results_panel_->setResult(session_.problem, result);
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
    progress_->setValue(progress_->maximum());
    progress_label_->setText(
        tr("%1 feasible, best energy %2")
            .arg(result.solutions.size())
            .arg(energyText(result.solutions.empty() ? NAN : result.solutions.front().energy)));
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
      s.problem =
          ProblemPanel::defaultProblem(catalog_.load(0), catalog_.entries()[0].initial_guess);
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
  resize(1280, 860);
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
                                 const GraspProblem& after) {
  const bool new_hand = before.hand != after.hand;
  session_.problem = after;
  if (new_hand) {
    // Results of another hand cannot be drawn or compared with this one.
    session_.result = {};
    session_.has_result = false;
    session_.selected = -1;
    results_panel_->clear();
  }
  undo_->push(new ProblemEdit(this, what, before, after));
  updateScene(new_hand || !sameShape(before, after));
  updateActions();
  scheduleAutosave();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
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
                             ? askPath(true, tr("Save session"), tr("Sessions (*.json)"))
                             : session_path_;
    if (!path.isEmpty()) saveSession(path);
  });
  file->addAction(tr("Save session &as..."), QKeySequence::SaveAs, this, [this] {
    const QString path = askPath(true, tr("Save session"), tr("Sessions (*.json)"));
    if (!path.isEmpty()) saveSession(path);
  });
  file->addAction(tr("Save &problem as..."), QKeySequence(tr("Ctrl+Shift+P")), this, [this] {
    const QString path = askPath(true, tr("Save problem"), tr("Problem files (*.json)"));
    if (!path.isEmpty()) saveProblem(path);
  });
  file->addSeparator();
  export_solution_action_ =
      file->addAction(tr("Export so&lution file..."), QKeySequence(tr("Ctrl+E")), this, [this] {
        const QString path = askPath(true, tr("Export solution"), tr("Solution files (*.json)"));
        if (!path.isEmpty()) exportSolution(path);
      });
  file->addAction(tr("Export &picture..."), QKeySequence(tr("Ctrl+Shift+E")), this, [this] {
    const QString path = askPath(true, tr("Export picture"), tr("PNG pictures (*.png)"));
    if (!path.isEmpty()) exportPng(path);
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  undo_action_ = undo_->createUndoAction(this, tr("&Undo"));
  undo_action_->setShortcut(QKeySequence::Undo);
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

  QMenu* help = menuBar()->addMenu(tr("&Help"));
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

QString MainWindow::askPath(bool save, const QString& title, const QString& filter) {
  const QString dir =
      session_path_.isEmpty() ? QDir::currentPath() : QFileInfo(session_path_).path();
  return save ? QFileDialog::getSaveFileName(this, title, dir, filter)
              : QFileDialog::getOpenFileName(this, title, dir, filter);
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
  problem_panel_->setProblem(session_.problem);
  if (session_.has_result) {
    results_panel_->setResult(session_.problem, session_.result);
  } else {
    results_panel_->clear();
  }
  const int selected = session_.selected;
  results_panel_->select(selected);  // emits selectionChanged, which updates the scene
  session_.selected = selected;
  results_panel_->showDetails(session_.problem, results_panel_->solution(selected));
  undo_->clear();
  updateScene(refit);
  updateActions();
  updateTitle();
  scheduleAutosave();
  emit sessionChanged();
}

void MainWindow::applyProblem(const GraspProblem& problem) {
  const bool new_hand = problem.hand != session_.problem.hand;
  const bool new_object = !sameShape(problem, session_.problem);
  session_.problem = problem;
  problem_panel_->setProblem(problem);
  if (new_hand) {
    session_.result = {};
    session_.has_result = false;
    session_.selected = -1;
    results_panel_->clear();
  }
  updateScene(new_hand || new_object);
  updateActions();
  scheduleAutosave();
}

void MainWindow::updateScene(bool refit) {
  if (!session_.problem.hand) return;
  const GraspSolution* shown = results_panel_->solution(session_.selected);
  if (!shown && live_best_) shown = &*live_best_;
  try {
    render::GraspSceneOptions options = results_panel_->sceneOptions();
    render::Scene scene;
    if (shown) {
      scene = render::buildGraspScene(session_.problem, *shown, options);
    } else {
      // No grasp yet: the object alone (a solution with no contacts and no hand drawn).
      GraspSolution none;
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(session_.problem.hand->dofCount());
      none.q_touching = none.q_grasping = none.q_reference = none.torques = zero;
      options.configurations.clear();
      scene = render::buildGraspScene(session_.problem, none, options);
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
  export_solution_action_->setEnabled(session_.has_result);
  // The running solve owns a copy of the problem; undoing under it would orphan its results.
  undo_action_->setEnabled(!running && undo_->canUndo());
  redo_action_->setEnabled(!running && undo_->canRedo());
}

void MainWindow::updateTitle() {
  const QString name = session_path_.isEmpty() ? QString::fromStdString(session_.problem.name)
                                               : QFileInfo(session_path_).fileName();
  setWindowTitle(tr("%1[*] — Prehensile").arg(name));
  setWindowModified(!undo_->isClean());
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
  live_best_.reset();
  session_.selected = -1;
  results_panel_->clear();
  log(tr("Solving %1: %2 starts, seed %3")
          .arg(QString::fromStdString(session_.problem.name))
          .arg(session_.problem.solver.starts)
          .arg(session_.problem.solver.seed));
  statusBar()->showMessage(tr("Solving..."));
  solver_->start(session_.problem);
  updateActions();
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
    loaded = parseSession(readTextFile(path.toStdString()), path.toStdString(), searchPaths());
  } catch (const std::exception& e) {
    reportError(tr("Cannot open the session:\n%1").arg(e.what()));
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
    const std::string text =
        serializeSession(session_, QFileInfo(path).absoluteFilePath().toStdString());
    writeTextFileAtomically(path, text);
  } catch (const std::exception& e) {
    reportError(tr("Cannot save the session:\n%1").arg(e.what()));
    return false;
  }
  session_path_ = QFileInfo(path).absoluteFilePath();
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
    loaded.problem = readProblemFile(path.toStdString(), searchPaths());
  } catch (const std::exception& e) {
    reportError(tr("Cannot open the problem:\n%1").arg(e.what()));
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
    writeTextFileAtomically(path, serializeProblem(problem));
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

bool MainWindow::exportPng(const QString& path) {
  const QImage image = view_->grabImage();
  if (image.isNull() || !image.save(path, "PNG")) {
    reportError(tr("Cannot write the picture %1").arg(path));
    return false;
  }
  log(tr("Exported picture %1").arg(path));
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
  solver_->cancel();  // the controller's destructor waits for the thread
  event->accept();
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

bool MainWindow::pickAt(int finger, const QPointF& pixel) {
  if (!session_.problem.object || solver_->running()) return false;
  const Ray ray =
      pixelRay(view_->camera(), view_->width(), view_->height(), {pixel.x(), pixel.y()});
  const auto hit = pickSurface(*session_.problem.object, ray);
  if (!hit) {
    statusBar()->showMessage(tr("No object under the cursor"));
    return false;
  }
  if (!problem_panel_->applyPick(finger, *hit)) {
    statusBar()->showMessage(problem_panel_->pickError());
    return false;
  }
  statusBar()->showMessage(
      tr("Region of %1 at (%2, %3, %4)")
          .arg(QString::fromStdString(session_.problem.hand->fingers[finger].name))
          .arg(hit->point.x(), 0, 'g', 4)
          .arg(hit->point.y(), 0, 'g', 4)
          .arg(hit->point.z(), 0, 'g', 4));
  return true;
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
    const std::string text =
        serializeSession(sessionForAutosave(), autosave_->sessionPath().toStdString());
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
    loaded = parseSession(readTextFile(path.toStdString()), path.toStdString(), searchPaths());
  } catch (const std::exception& e) {
    reportError(tr("Cannot restore the autosaved session:\n%1").arg(e.what()));
    return false;
  }
  session_path_.clear();
  setSession(std::move(loaded), true);
  log(tr("Restored the session of a workbench that did not exit cleanly (%1)").arg(path));
  statusBar()->showMessage(tr("Restored the autosaved session"));
  autosaveNow();  // this window owns it now
  return true;
}

bool MainWindow::checkAutosave(AutosaveChoice choice) {
  if (!autosave_ || !autosave_->enabled()) return false;
  bool restored = false;
  for (const Autosave::Orphan& orphan : autosave_->orphans()) {
    if (!QFileInfo::exists(orphan.session_path)) {
      Autosave::discard(orphan);  // killed before its first autosave
      continue;
    }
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
  return restored;
}

}  // namespace prehensile::gui
