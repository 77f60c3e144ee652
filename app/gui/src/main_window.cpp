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
#include <QLabel>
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
#include <cmath>

#include "grasp_view.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/render/gl_scene_renderer.hpp"
#include "prehensile/render/scene_builder.hpp"
#include "problem_panel.hpp"
#include "results_panel.hpp"
#include "solve_controller.hpp"

namespace prehensile::gui {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxRecent = 8;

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

  connect(solve_button_, &QPushButton::clicked, this, &MainWindow::solve);
  connect(cancel_button_, &QPushButton::clicked, this, &MainWindow::cancelSolve);
  connect(problem_panel_, &ProblemPanel::edited, this,
          [this](const QString& what, const GraspProblem& before, const GraspProblem& after) {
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
            updateScene(new_hand || before.object != after.object);
            updateActions();
          });
  connect(problem_panel_, &ProblemPanel::validityChanged, this, [this] { updateActions(); });
  connect(results_panel_, &ResultsPanel::selectionChanged, this, [this](int index) {
    session_.selected = index;
    results_panel_->showDetails(session_.problem, results_panel_->solution(index));
    updateScene(false);
  });
  connect(results_panel_, &ResultsPanel::sceneOptionsChanged, this, [this] { updateScene(false); });
  connect(view_, &GraspView::rendererFailed, this, &MainWindow::reportError);
  connect(undo_, &QUndoStack::cleanChanged, this, [this] { updateTitle(); });

  connect(solver_, &SolveController::started, this, [this](int total) {
    progress_->setRange(0, total);
    progress_->setValue(0);
    progress_label_->setText(tr("Solving: 0 feasible so far"));
  });
  connect(
      solver_, &SolveController::progressed, this,
      [this](int done, int total, int feasible, double best) {
        progress_->setRange(0, total);
        progress_->setValue(done);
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
  });
  connect(solver_, &SolveController::failed, this, [this](const QString& message) {
    live_best_.reset();
    progress_label_->setText(tr("Solve failed"));
    reportError(tr("Solve failed: %1").arg(message));
    updateActions();
    emit solveFinished();
  });

  // Start from the first shipped hand, so the window shows something to edit.
  if (catalog_.entries().empty()) {
    problem_panel_->setEnabled(false);
    reportError(tr("No hands found: set PREHENSILE_DATA to a folder with hands/*/*.hand.json"));
  } else {
    try {
      Session s;
      s.problem = ProblemPanel::defaultProblem(catalog_.load(0));
      setSession(std::move(s), true);
    } catch (const std::exception& e) {
      problem_panel_->setEnabled(false);
      reportError(QString::fromStdString(e.what()));
    }
  }
  rebuildRecentMenu();
  updateActions();
  updateTitle();
  resize(1280, 860);
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open session or problem..."), QKeySequence::Open, this, [this] {
    const QString path = askPath(false, tr("Open"), tr("Sessions and problems (*.json)"));
    if (!path.isEmpty()) openFile(path);
  });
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

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(tr("&Fit to scene"), QKeySequence(tr("F")), view_, &GraspView::fitToScene);
  int key = 1;
  for (render::ViewPreset preset : render::kAllViewPresets) {
    const QString name = QString::fromStdString(std::string(render::toString(preset)));
    view->addAction(tr("View from %1").arg(name), QKeySequence(QString::number(key++)), this,
                    [this, preset] { view_->setViewPreset(preset); });
  }

  QMenu* solve = menuBar()->addMenu(tr("&Solve"));
  solve_action_ = solve->addAction(tr("&Solve"), QKeySequence(tr("F5")), this, &MainWindow::solve);
  cancel_action_ =
      solve->addAction(tr("&Cancel"), QKeySequence(tr("Esc")), this, &MainWindow::cancelSolve);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About Prehensile"), this, [this] {
    QStringList hands;
    for (const HandEntry& e : catalog_.entries()) {
      hands << QString::fromStdString(e.name + " (" + e.sidecar_path.string() + ")");
    }
    QMessageBox::about(
        this, tr("About Prehensile"),
        tr("<h3>Prehensile %1</h3><p>Kinestatic grasp synthesis (Rosales, Suárez, Gabiccini and "
           "Bicchi, ICRA 2012).</p><p><b>Hands</b> (data-only; no hand plugins loaded):<br>%2</p>"
           "<p><b>3D view</b>: %3</p><p>Qt %4</p>")
            .arg(PREHENSILE_VERSION)
            .arg(hands.join("<br>"))
            .arg(view_->rendererDescription())
            .arg(qVersion()));
  });
}

QString MainWindow::askPath(bool save, const QString& title, const QString& filter) {
  const QString dir =
      session_path_.isEmpty() ? QDir::currentPath() : QFileInfo(session_path_).path();
  return save ? QFileDialog::getSaveFileName(this, title, dir, filter)
              : QFileDialog::getOpenFileName(this, title, dir, filter);
}

ProblemSearchPaths MainWindow::searchPaths() const { return {dataDirs()}; }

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
  emit sessionChanged();
}

void MainWindow::applyProblem(const GraspProblem& problem) {
  const bool new_hand = problem.hand != session_.problem.hand;
  const bool new_object = problem.object != session_.problem.object;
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
  problem_panel_->setEnabled(!running && session_.problem.hand);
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
    if (url.isLocalFile() && url.toLocalFile().endsWith(".json", Qt::CaseInsensitive)) {
      event->acceptProposedAction();
      return;
    }
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& url : event->mimeData()->urls()) {
    if (url.isLocalFile()) {
      openFile(url.toLocalFile());
      event->acceptProposedAction();
      return;
    }
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  solver_->cancel();  // the controller's destructor waits for the thread
  event->accept();
}

}  // namespace prehensile::gui
