#include "autosave.hpp"

#include <signal.h>
#include <unistd.h>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSaveFile>
#include <QStandardPaths>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <stdexcept>

namespace prehensile::gui {

namespace {

// The start time of a process (field 22 of /proc/<pid>/stat, clock ticks since boot), so that
// a process id reused by another program after a crash is not taken for the crashed one.
QString processStartTime(qint64 pid) {
  QFile stat(QString("/proc/%1/stat").arg(pid));
  if (!stat.open(QIODevice::ReadOnly)) return {};
  const QString text = QString::fromLatin1(stat.readAll());
  // The command name (field 2) is in parentheses and may hold spaces: count after it.
  const int close = text.lastIndexOf(')');
  if (close < 0) return {};
  const QStringList fields = text.mid(close + 2).split(' ', Qt::SkipEmptyParts);
  // A zombie (state Z: dead, not yet reaped by its parent) is gone for our purposes.
  if (!fields.isEmpty() && fields[0] == "Z") return {};
  return fields.size() > 19 ? fields[19] : QString();  // field 22 is the 20th after ')'
}

bool processAlive(qint64 pid, const QString& start_time) {
  if (pid <= 0) return false;
  if (QFileInfo::exists("/proc/self/stat")) {
    const QString now = processStartTime(pid);
    return !now.isEmpty() && (start_time.isEmpty() || now == start_time);
  }
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::atomic<int> slot_counter{0};

}  // namespace

QString Autosave::defaultDirectory() {
  const QByteArray env = qgetenv("PREHENSILE_AUTOSAVE_DIR");
  if (!env.isEmpty()) return QString::fromLocal8Bit(env);
  return QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/autosave";
}

Autosave::Autosave(const QString& directory) : dir_(directory) {
  const qint64 pid = QCoreApplication::applicationPid();
  const QString base =
      QString("%1/autosave-%2-%3").arg(dir_).arg(pid).arg(slot_counter.fetch_add(1));
  session_path_ = base + ".json";
  lock_path_ = base + ".lock";
  if (dir_.isEmpty() || !QDir().mkpath(dir_)) {
    error_ = QString("cannot create the autosave folder %1").arg(dir_);
    return;
  }
  QSaveFile lock(lock_path_);
  const QByteArray text = QString("%1 %2\n").arg(pid).arg(processStartTime(pid)).toLatin1();
  if (!lock.open(QIODevice::WriteOnly) || lock.write(text) != text.size() || !lock.commit()) {
    error_ = QString("cannot write %1: %2").arg(lock_path_, lock.errorString());
    return;
  }
  enabled_ = true;
}

Autosave::~Autosave() {
  if (!enabled_ || keep_) return;
  QFile::remove(session_path_);
  QFile::remove(lock_path_);
}

void Autosave::write(const std::string& text) {
  if (!enabled_) throw std::runtime_error(error_.toStdString());
  QSaveFile file(session_path_);
  if (!file.open(QIODevice::WriteOnly) ||
      file.write(text.data(), static_cast<qint64>(text.size())) !=
          static_cast<qint64>(text.size()) ||
      !file.commit()) {
    throw std::runtime_error(session_path_.toStdString() + ": " + file.errorString().toStdString());
  }
}

std::vector<Autosave::Orphan> Autosave::orphans() const {
  std::vector<Orphan> found;
  const QDir dir(dir_);
  for (const QFileInfo& info : dir.entryInfoList({"autosave-*.lock"}, QDir::Files)) {
    if (info.absoluteFilePath() == QFileInfo(lock_path_).absoluteFilePath()) continue;
    QFile lock(info.absoluteFilePath());
    if (!lock.open(QIODevice::ReadOnly)) continue;
    const QStringList fields =
        QString::fromLatin1(lock.readAll()).split(QRegularExpression("\\s+"), Qt::SkipEmptyParts);
    const qint64 pid = fields.isEmpty() ? 0 : fields[0].toLongLong();
    if (processAlive(pid, fields.size() > 1 ? fields[1] : QString())) continue;
    Orphan o;
    o.lock_path = info.absoluteFilePath();
    o.session_path = info.absolutePath() + "/" + info.completeBaseName() + ".json";
    o.pid = pid;
    o.modified = QFileInfo(o.session_path).lastModified();
    found.push_back(o);
  }
  std::sort(found.begin(), found.end(),
            [](const Orphan& a, const Orphan& b) { return a.modified > b.modified; });
  return found;
}

void Autosave::discard(const Orphan& orphan) {
  QFile::remove(orphan.session_path);
  QFile::remove(orphan.lock_path);
}

}  // namespace prehensile::gui
