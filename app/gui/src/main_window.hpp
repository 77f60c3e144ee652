#pragma once
// The workbench window. Owns the session (problem, results, selection), the undo stack of
// problem edits and the background solve; the panels and the 3D view only show and edit it.
// Errors go to the log panel and errorReported() (and a dialog when dialogs are enabled), so
// that nothing blocks in tests and nothing throws out of an event handler.

#include <QFutureWatcher>
#include <QMainWindow>
#include <QMessageBox>
#include <QSize>
#include <QStringList>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "hand_catalog.hpp"
#include "mesh_object.hpp"
#include "session.hpp"

class QAction;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QTimer;
class QUndoStack;

namespace prehensile::gui {

class Autosave;
class GraspView;
class ProblemPanel;
class ResultsPanel;
class SolveController;

/// The About box's text: the loaded hand plugins (id, name, version, file, API version), the
/// data-only hands, what failed to load, the library versions and the 3D view's renderer.
QString aboutHtml(const HandCatalog& catalog, const QString& renderer);

/// A picture size typed as "W x H" (or WxH), each side 16 to GraspView::kMaxExportSide.
std::optional<QSize> parseImageSize(const QString& text);

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr) : MainWindow({}, parent) {}
  /// With hand plugins also loaded from `plugin_dirs` (--plugin-path), before the standard
  /// plugin folders.
  explicit MainWindow(const std::vector<std::filesystem::path>& plugin_dirs,
                      QWidget* parent = nullptr);
  ~MainWindow() override;

  // File operations; each returns false after reporting an error, leaving the session as it was.
  bool openFile(const QString& path);  ///< A session or a problem file, by its "format".
  bool openSession(const QString& path);
  bool saveSession(const QString& path);
  bool openProblem(const QString& path);
  bool saveProblem(const QString& path);
  bool exportSolution(const QString& path);
  /// The 3D view as a PNG of `size` pixels (empty: the view's own size), legend included.
  bool exportPng(const QString& path, QSize size = {});
  /// The file name a save dialog suggests, from the problem's name: kind is "session",
  /// "problem", "solution" or "picture".
  QString suggestedFileName(const QString& kind) const;
  /// File > New: the default problem of the current hand (after asking to save changes).
  bool newSession();
  /// Starts loading a mesh file as the object, in the background. `unit`: the file's length
  /// unit, "auto" (guessed from its size) or empty with `scale`. objectLoaded() or
  /// errorReported() follows; on an error the session stays as it was. False when it cannot
  /// start (a solve or another load is running).
  bool openObject(const QString& path, const QString& unit = "auto", double scale = 1.0);
  bool loadingObject() const;
  QStringList recentObjects() const;

  /// Sets the region of contact table row `row` (a finger or a contact site, see
  /// ProblemPanel::siteRow) from a click at `pixel` of the view (what a click does when the
  /// row is chosen under "Pick region for"). False when the ray misses the object or the
  /// region is refused.
  bool pickAt(int row, const QPointF& pixel);
  /// What a click at `pixel` does with picking off: when it hits a hand link (at rest or in
  /// the grasp) that holds a contact site, that site (the first, if the link holds several)
  /// is chosen for picking, so that the next click places its region. Returns the site, or
  /// -1 (the message, e.g. that the link holds no site, goes to the log and status bar).
  int pickSiteAt(const QPointF& pixel);

  /// What to do with the session of a workbench that did not exit cleanly.
  enum class AutosaveChoice { kAsk, kRestore, kDiscard };
  /// Looks for such a session in the autosave folder and restores it (kAsk: if the user
  /// agrees). True when a session was restored.
  bool checkAutosave(AutosaveChoice choice);
  /// Writes the autosave now (normally a few seconds after an edit, after a solve, and every
  /// few seconds during one).
  void autosaveNow();
  /// This window's autosave file, or empty when autosave is off.
  QString autosavePath() const;

  void solve();
  void cancelSolve();

  /// The listed results were found for another problem than the one now edited (an edit
  /// since the solve); they are greyed and not drawn until the problem matches again
  /// (undo) or a new solve replaces them.
  bool resultsStale() const;
  /// The session has edits or results not saved to a file.
  bool unsavedChanges() const;
  /// How closing the window with unsaved changes is answered when dialogs are off (tests);
  /// without it such a close keeps the autosave for the next start.
  void setUnsavedChangesAnswer(std::function<QMessageBox::StandardButton()> answer) {
    unsaved_answer_ = std::move(answer);
  }
  /// The contact table row being picked (one click places its region), or -1.
  int pickingRow() const;
  /// Ends picking (Esc).
  void stopPicking();
  /// Undo: first takes back refused text in the problem panel, else the last edit.
  void undo();
  bool solving() const;
  /// Milliseconds from Cancel to the search returning, for the last cancelled solve.
  double lastCancelLatencyMs() const;

  /// Where hands' package://NAME/... URIs point, one "NAME=DIR" per entry, before a problem
  /// file's own "package_paths" and ROS_PACKAGE_PATH (Edit > Package paths...). False, with
  /// `error` naming the entry and what is wrong, if one is not NAME=DIR or its folder does
  /// not exist; the paths are then as they were. `persist`: kept in the settings for the
  /// next start (the command line's --package-path is for this run only).
  bool setPackagePaths(const QStringList& entries, QString* error = nullptr, bool persist = true);
  QStringList packagePaths() const { return package_paths_; }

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
  QLabel* staleBanner() const { return stale_banner_; }
  QAction* undoAction() const { return undo_action_; }
  QPlainTextEdit* logPanel() const { return log_; }
  QUndoStack* undoStack() const { return undo_; }
  /// Re-applies a problem state (undo and redo).
  void applyProblem(const GraspProblem& problem);

 signals:
  void errorReported(const QString& message);
  void solveFinished();
  void sessionChanged();
  void objectLoaded();
  void autosaved(const QString& path);

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dragMoveEvent(QDragMoveEvent* event) override;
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
  /// Progress bar, the line below it and the status bar, from one place: the running
  /// solve's counts, else the results' own statistics.
  void updateCounters();
  /// Marks the results stale or current after the problem changed; true when that changed.
  bool updateStaleness();
  /// Asks whether to save unsaved changes; false when the user cancels (or the save fails).
  bool maybeSave(bool closing);
  void showGettingStarted();
  void askExportPicture();
  /// A message for people from a reader's exception: library prefixes gone, the file's own
  /// path (named in the heading) left out, long dumps cut.
  QString humanError(const QString& path, const std::exception& e) const;
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  ProblemSearchPaths searchPaths() const;
  QString askPath(bool save, const QString& title, const QString& filter,
                  const QString& suggested = {});
  void askObject();
  /// Asks for the unit of a mesh file (the hand's unit, metres, millimetres...); empty when
  /// cancelled; "auto" when dialogs are off.
  QString askMeshUnit(const QString& path);
  void meshLoaded(const MeshLoadResult& result, const QString& path, bool rescale);
  void rescaleMesh(const QString& unit, double scale);
  void addRecentObject(const QString& path);
  void rebuildRecentObjectsMenu();
  void showAbout();
  void editPackagePaths();
  /// What is wrong with a "NAME=DIR" entry (not of that form, or no such folder); empty if
  /// nothing.
  QString packagePathProblem(const QString& entry) const;
  void scheduleAutosave();
  /// The session as it stands, with the running solve's best grasp as its results.
  Session sessionForAutosave() const;
  bool restoreAutosave(const QString& path);
  void pushProblemEdit(const QString& what, const GraspProblem& before, const GraspProblem& after);

  HandCatalog catalog_;
  QStringList package_paths_;
  Session session_;
  QString session_path_;
  std::optional<GraspSolution> live_best_;  // best grasp of the running solve
  // The problem the results were found for (its fingerprint: the problem file without the
  // name and the search settings), and where they came from.
  std::string result_fingerprint_;
  std::optional<GraspProblem> result_problem_;
  bool results_from_file_ = false;
  bool stale_ = false;  // the results were found for another problem than the one edited
  // Unsaved things the undo stack does not know of: a solve's results, a restored session.
  bool dirty_ = false;
  GraspProblem solving_problem_;  // what the running solve solves
  double live_best_energy_ = 0.0;
  std::function<QMessageBox::StandardButton()> unsaved_answer_;
  int live_total_ = 0;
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
  QMenu* recent_objects_menu_ = nullptr;
  QFutureWatcher<MeshLoadResult>* object_loader_ = nullptr;
  std::unique_ptr<Autosave> autosave_;
  QTimer* autosave_timer_ = nullptr;        // a few seconds after an edit
  QTimer* solve_autosave_timer_ = nullptr;  // periodically during a solve
  bool autosave_failed_ = false;            // reported once
  int live_done_ = 0, live_feasible_ = 0;   // progress of the running solve
  QAction* solve_action_ = nullptr;
  QAction* cancel_action_ = nullptr;
  QAction* export_solution_action_ = nullptr;
  QAction* undo_action_ = nullptr;
  QAction* stop_picking_action_ = nullptr;
  QLabel* stale_banner_ = nullptr;
  QAction* redo_action_ = nullptr;
};

}  // namespace prehensile::gui
