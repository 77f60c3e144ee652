#pragma once
// Autosave and crash detection. Each window writes its session (the session JSON format,
// atomically) to autosave-<pid>-<n>.json in the autosave folder, next to a lock file
// autosave-<pid>-<n>.lock that holds the process id and its start time. A clean exit removes
// both; after a crash or a kill they stay, and the next start finds a lock whose process is
// gone and offers its session back.

#include <QDateTime>
#include <QString>
#include <string>
#include <vector>

namespace prehensile::gui {

class Autosave {
 public:
  /// PREHENSILE_AUTOSAVE_DIR if set, else <AppLocalDataLocation>/autosave.
  static QString defaultDirectory();

  /// Claims a new slot in `directory` (created if needed) and writes its lock file. A folder
  /// that cannot be written leaves the autosave disabled (error() says why).
  explicit Autosave(const QString& directory = defaultDirectory());
  /// Removes this slot's files (a destructor runs only on a clean exit), unless keep() was called.
  ~Autosave();
  /// Leaves this slot's files behind at exit, so that the next start offers the session back
  /// (the window closed with unsaved changes the user neither saved nor discarded).
  void keep() { keep_ = true; }
  bool kept() const { return keep_; }
  Autosave(const Autosave&) = delete;
  Autosave& operator=(const Autosave&) = delete;

  bool enabled() const { return enabled_; }
  QString error() const { return error_; }
  QString directory() const { return dir_; }
  /// Where this window's session goes.
  QString sessionPath() const { return session_path_; }
  /// Writes the session text atomically. @throws std::runtime_error naming the file.
  void write(const std::string& text);

  /// A session left by a process that did not exit cleanly.
  struct Orphan {
    QString session_path;  ///< May not exist (killed before the first autosave).
    QString lock_path;
    qint64 pid = 0;
    QDateTime modified;
  };
  /// Slots in the folder whose process is gone, newest session first.
  std::vector<Orphan> orphans() const;
  /// Deletes an orphan's files.
  static void discard(const Orphan& orphan);

 private:
  QString dir_, session_path_, lock_path_;
  bool enabled_ = false;
  bool keep_ = false;
  QString error_;
};

}  // namespace prehensile::gui
