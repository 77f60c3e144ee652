// prehensile: the Qt workbench. Everything lives in prehensile_gui (shared with the GUI tests).
#include <QApplication>
#include <QCommandLineParser>
#include <QStringList>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "main_window.hpp"

namespace {

const QCommandLineOption kPluginPath("plugin-path", "Also load hand plugins from DIR (first).",
                                     "DIR");
const QCommandLineOption kPackagePath(
    "package-path",
    "Where the hand URDF's package://NAME/ meshes are, for this run (before the saved ones).",
    "NAME=DIR");
const QCommandLineOption kSolve("solve", "Start solving once the window is up.");
const QCommandLineOption kRestore("restore-autosave",
                                  "Restore the session of a workbench that did not exit cleanly.");
const QCommandLineOption kDiscard("discard-autosave",
                                  "Discard the session of a workbench that did not exit cleanly.");

void describe(QCommandLineParser& parser) {
  QCoreApplication::setOrganizationName("Prehensile");
  QCoreApplication::setApplicationName("prehensile");
  QCoreApplication::setApplicationVersion(PREHENSILE_VERSION);
  parser.setApplicationDescription("Prehensile workbench: kinestatic grasp synthesis.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("file", "A session, problem (*.json) or mesh file to open.",
                               "[file]");
  parser.addOptions({kPluginPath, kPackagePath, kSolve, kRestore, kDiscard});
}

}  // namespace

int main(int argc, char** argv) {
  // --help and --version need no display.
  for (int i = 1; i < argc; ++i) {
    const QString a = QString::fromLocal8Bit(argv[i]);
    if (a == "--help" || a == "-h" || a == "--version" || a == "-v") {
      QCoreApplication core(argc, argv);
      QCommandLineParser parser;
      describe(parser);
      parser.process(core);  // prints and exits
      return 0;
    }
  }
  QApplication app(argc, argv);
  QCommandLineParser parser;
  describe(parser);
  const QCommandLineOption &plugin_path = kPluginPath, &solve = kSolve, &restore = kRestore,
                           &discard = kDiscard;
  parser.process(app);
  if (parser.isSet(restore) && parser.isSet(discard)) {
    std::fprintf(stderr,
                 "prehensile: --restore-autosave and --discard-autosave exclude each other\n");
    return 2;
  }
  std::vector<std::filesystem::path> plugin_dirs;
  for (const QString& dir : parser.values(plugin_path)) plugin_dirs.emplace_back(dir.toStdString());

  prehensile::gui::MainWindow window(plugin_dirs);
  if (parser.isSet(kPackagePath)) {
    QString error;
    if (!window.setPackagePaths(parser.values(kPackagePath) + window.packagePaths(), &error,
                                false)) {
      std::fprintf(stderr, "prehensile: --package-path: %s\n", error.toLocal8Bit().constData());
      return 2;
    }
  }
  window.show();
  using Choice = prehensile::gui::MainWindow::AutosaveChoice;
  const Choice choice = parser.isSet(restore)   ? Choice::kRestore
                        : parser.isSet(discard) ? Choice::kDiscard
                                                : Choice::kAsk;
  const bool restored = window.checkAutosave(choice);
  // A file named on the command line opens like a dropped one (a session, a problem or a
  // mesh), unless a crashed session was just restored.
  const QStringList files = parser.positionalArguments();
  if (!files.isEmpty() && !restored) {
    const QString& file = files.front();
    const QString suffix = file.section('.', -1).toLower();
    if (suffix == "stl" || suffix == "obj" || suffix == "ply" || suffix == "off") {
      window.openObject(file);
    } else {
      window.openFile(file);
    }
  }
  if (parser.isSet(solve)) window.solve();
  return QApplication::exec();
}
