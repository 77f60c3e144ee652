#pragma once
// The workbench window. Owns the session (problem, results, selection), the undo stack of
// problem edits and the background solve; the panels and the 3D view only show and edit it.
// Errors go to the log panel and errorReported() (and a dialog when dialogs are enabled), so
// that nothing blocks in tests and nothing throws out of an event handler.

#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <optional>

#include "hand_catalog.hpp"
#include "session.hpp"

class QAction;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QUndoStack;

namespace prehensile::gui {

class GraspView;
class ProblemPanel;
class ResultsPanel;
class SolveController;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // File operations; each returns false after reporting an error, leaving the session as it was.
  bool openFile(const QString& path);  ///< A session or a problem file, by its "format".
  bool openSession(const QString& path);
  bool saveSession(const QString& path);
  bool openProblem(const QString& path);
  bool saveProblem(const QString& path);
  bool exportSolution(const QString& path);
  bool exportPng(const QString& path);

  void solve();
  void cancelSolve();
  bool solving() const;
  /// Milliseconds from Cancel to the search returning, for the last cancelled solve.
  double lastCancelLatencyMs() const;

  /// Errors open a dialog as well as going to the log (off in tests).
  void setDialogsEnabled(bool enabled) { dialogs_ = enabled; }

  const Session& session() const { return session_; }
  QString sessionPath() const { return session_path_; }
  QStringList recentFiles() const;
  ProblemPanel* problemPanel() const { return problem_panel_; }
  ResultsPanel* resultsPanel() const { return results_panel_; }
  GraspView* view() const { return view_; }
  QProgressBar* progressBar() const { return progress_; }
  QLabel* progressLabel() const { return progress_label_; }
  QPushButton* solveButton() const { return solve_button_; }
  QPushButton* cancelButton() const { return cancel_button_; }
  QPlainTextEdit* logPanel() const { return log_; }
  QUndoStack* undoStack() const { return undo_; }
  /// Re-applies a problem state (undo and redo).
  void applyProblem(const GraspProblem& problem);

 signals:
  void errorReported(const QString& message);
  void solveFinished();
  void sessionChanged();

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus();
  void reportError(const QString& message);
  void log(const QString& message);
  void setSession(Session session, bool refit);
  /// Redraws the view from the session: the selected grasp, else the running solve's best,
  /// else the problem alone.
  void updateScene(bool refit);
  void updateActions();
  void updateTitle();
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  ProblemSearchPaths searchPaths() const;
  QString askPath(bool save, const QString& title, const QString& filter);

  HandCatalog catalog_;
  Session session_;
  QString session_path_;
  std::optional<GraspSolution> live_best_;  // best grasp of the running solve
  bool dialogs_ = true;
  bool redraw_pending_ = false;

  QUndoStack* undo_ = nullptr;
  ProblemPanel* problem_panel_ = nullptr;
  ResultsPanel* results_panel_ = nullptr;
  GraspView* view_ = nullptr;
  SolveController* solver_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* progress_label_ = nullptr;
  QPushButton* solve_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QAction* solve_action_ = nullptr;
  QAction* cancel_action_ = nullptr;
  QAction* export_solution_action_ = nullptr;
  QAction* undo_action_ = nullptr;
  QAction* redo_action_ = nullptr;
};

}  // namespace prehensile::gui
