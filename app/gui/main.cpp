// prehensile: the Qt workbench. Everything lives in prehensile_gui (shared with the GUI tests).
#include <QApplication>
#include <QStringList>

#include "main_window.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("Prehensile");
  QApplication::setApplicationName("prehensile");
  QApplication::setApplicationVersion(PREHENSILE_VERSION);
  prehensile::gui::MainWindow window;
  window.show();
  // Files named on the command line open like dropped ones (a session or a problem).
  const QStringList args = QApplication::arguments();
  if (args.size() > 1) window.openFile(args[1]);
  return QApplication::exec();
}
