// Qt Test cases for the workbench: they drive MainWindow through its own widgets and public
// operations, under Xvfb (see CMakeLists.txt).
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QUndoStack>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "grasp_view.hpp"
#include "main_window.hpp"
#include "prehensile/render/image.hpp"
#include "problem_panel.hpp"
#include "results_panel.hpp"
#include "session.hpp"

using namespace prehensile;
using namespace prehensile::gui;

namespace {

const QString kExample2 = QStringLiteral(PREHENSILE_DATA_DIR "/resources/problems/example2.json");

render::Image toImage(const QImage& picture) {
  const QImage rgba = picture.convertToFormat(QImage::Format_RGBA8888);
  render::Image image(rgba.width(), rgba.height());
  for (int y = 0; y < rgba.height(); ++y) {
    std::memcpy(image.pixel(0, y), rgba.constScanLine(y),
                4 * static_cast<std::size_t>(rgba.width()));
  }
  return image;
}

double differingFraction(const QImage& a, const QImage& b) {
  return render::compareImages(toImage(a), toImage(b), 24, 0.0).differing_fraction;
}

/// A shown window with example 2 loaded and few starts (about 1.5 s on two threads).
std::unique_ptr<MainWindow> example2Window(int starts = 4) {
  auto window = std::make_unique<MainWindow>();
  window->setDialogsEnabled(false);
  window->show();
  if (!QTest::qWaitForWindowExposed(window.get())) return nullptr;
  if (!window->openProblem(kExample2)) return nullptr;
  window->problemPanel()->threadsSpin()->setValue(2);
  window->problemPanel()->startsSpin()->setValue(starts);
  return window;
}

bool solveAndWait(MainWindow& window, int timeout_ms = 120000) {
  QSignalSpy finished(&window, &MainWindow::solveFinished);
  window.solve();
  return finished.wait(timeout_ms);
}

}  // namespace

class GuiTests : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // recent files go to a test location
    QCoreApplication::setOrganizationName("PrehensileTests");
    QDir().mkpath(GUI_OUTPUT_DIR);
  }

  void windowOpens() {
    MainWindow window;
    window.setDialogsEnabled(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.problemPanel()->handCombo()->count() >= 2);
    QVERIFY(window.solveButton()->isEnabled());
    QVERIFY(!window.cancelButton()->isEnabled());
    const QImage frame = window.view()->grabFramebuffer();
    QVERIFY(!frame.isNull());
    QVERIFY2(!window.view()->scene().meshes.empty(), "the object of the default problem is drawn");
  }

  void loadingExample2FillsTheTables() {
    auto window = example2Window();
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    QCOMPARE(panel->handCombo()->currentText(), QString("schunk_sah"));
    QCOMPARE(panel->objectTypeCombo()->currentText(), QString("ellipsoid"));
    QTableWidget* joints = panel->jointTable();
    QCOMPARE(joints->rowCount(), 10);
    QCOMPARE(joints->item(0, 0)->text(), QString("thumb_j0"));
    QCOMPARE(joints->item(0, ProblemPanel::kJointStiffness)->text(), QString("400"));
    QCOMPARE(joints->item(9, ProblemPanel::kJointStiffness)->text(), QString("100"));
    QCOMPARE(joints->item(3, ProblemPanel::kTorqueMin)->text(), QString("10"));
    QCOMPARE(joints->item(3, ProblemPanel::kTorqueMax)->text(), QString("1000"));
    QVERIFY(joints->horizontalHeaderItem(1)->text().contains("mm"));
    QTableWidget* contacts = panel->contactTable();
    QCOMPARE(contacts->rowCount(), 3);
    QCOMPARE(contacts->item(1, ProblemPanel::kUse)->text(), QString("index"));
    QCOMPARE(contacts->item(1, ProblemPanel::kFriction)->text(), QString("0.25"));
    QCOMPARE(contacts->item(1, ProblemPanel::kStiffness)->text(), QString("5 5 5"));
    QCOMPARE(contacts->item(1, ProblemPanel::kAlign)->checkState(), Qt::Checked);
    QCOMPARE(contacts->item(1, ProblemPanel::kWhole)->checkState(), Qt::Checked);
  }

  void validationRefusesNonsenseAndEditsUndo() {
    auto window = example2Window();
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    QTableWidget* joints = panel->jointTable();
    joints->item(0, ProblemPanel::kJointStiffness)->setText("-5");
    QVERIFY(panel->hasErrors());
    QVERIFY(panel->errorText().contains("thumb_j0"));
    QCOMPARE(panel->problem().joint_stiffness[0], 400.0);  // refused: the problem keeps 400
    QVERIFY(!window->solveButton()->isEnabled());
    QVERIFY(!joints->item(0, ProblemPanel::kJointStiffness)->toolTip().isEmpty());
    joints->item(0, ProblemPanel::kJointStiffness)->setText("400");
    QVERIFY(!panel->hasErrors());
    joints->item(2, ProblemPanel::kTorqueMin)->setText("2000");
    QVERIFY(panel->errorText().contains("above"));
    QCOMPARE(panel->problem().torque_min[2], 10.0);
    joints->item(2, ProblemPanel::kTorqueMin)->setText("10");
    panel->contactTable()->item(0, ProblemPanel::kFriction)->setText("-1");
    QVERIFY(panel->errorText().contains("thumb"));
    panel->contactTable()->item(0, ProblemPanel::kFriction)->setText("0.25");
    QVERIFY(!panel->hasErrors());
    QVERIFY(window->solveButton()->isEnabled());

    // A valid edit is undoable.
    joints->item(0, ProblemPanel::kJointStiffness)->setText("450");
    QCOMPARE(panel->problem().joint_stiffness[0], 450.0);
    QCOMPARE(window->session().problem.joint_stiffness[0], 450.0);
    window->undoStack()->undo();
    QCOMPARE(window->session().problem.joint_stiffness[0], 400.0);
    QCOMPARE(joints->item(0, ProblemPanel::kJointStiffness)->text(), QString("400"));
    window->undoStack()->redo();
    QCOMPARE(window->session().problem.joint_stiffness[0], 450.0);
  }

  void solveShowsProgressAndCancelStopsWithinASecond() {
    auto window = example2Window(400);
    QVERIFY(window);
    QSignalSpy finished(window.get(), &MainWindow::solveFinished);
    window->solve();
    QVERIFY(window->solving());
    QVERIFY(window->cancelButton()->isEnabled());
    QVERIFY(!window->solveButton()->isEnabled());
    QCOMPARE(window->progressBar()->maximum(), 400);
    // The event loop keeps running (QTRY spins it) while the progress bar moves.
    QTRY_VERIFY_WITH_TIMEOUT(window->progressBar()->value() >= 2, 60000);
    QTRY_VERIFY_WITH_TIMEOUT(!window->view()->scene().instances.empty() &&
                                 window->progressLabel()->text().contains("feasible"),
                             10000);
    QElapsedTimer timer;
    timer.start();
    QTest::mouseClick(window->cancelButton(), Qt::LeftButton);
    QVERIFY(finished.wait(5000));
    const qint64 ms = timer.elapsed();
    qInfo("cancel: search stopped after %.0f ms, window idle after %lld ms",
          window->lastCancelLatencyMs(), static_cast<long long>(ms));
    QVERIFY(window->lastCancelLatencyMs() >= 0.0);
    QVERIFY2(
        window->lastCancelLatencyMs() < 1000.0,
        qPrintable(QString("the search took %1 ms to stop").arg(window->lastCancelLatencyMs())));
    QVERIFY2(ms < 1000, qPrintable(QString("the window took %1 ms to be idle").arg(ms)));
    QVERIFY(window->session().result.stats.cancelled);
    QVERIFY(!window->solving());
    QVERIFY(window->solveButton()->isEnabled());
  }

  void fullRunListsGraspsAndSelectionChangesTheView() {
    auto window = example2Window(4);
    QVERIFY(window);
    const QImage before = window->view()->grabFramebuffer();
    QVERIFY(solveAndWait(*window));
    ResultsPanel* results = window->resultsPanel();
    QVERIFY2(results->count() >= 2, "example 2 with 4 starts gives several distinct grasps");
    QCOMPARE(results->table()->rowCount(), results->count());
    for (int i = 0; i < results->count(); ++i) QVERIFY(results->solution(i)->feasible);
    QCOMPARE(results->selectedIndex(), 0);  // the best one is shown after a solve
    QVERIFY(results->details()->toPlainText().contains("thumb_j0"));
    const QImage first = window->view()->grabFramebuffer();
    QVERIFY(differingFraction(before, first) > 0.01);
    results->select(1);
    QCOMPARE(window->session().selected, 1);
    const QImage second = window->view()->grabFramebuffer();
    QVERIFY2(differingFraction(first, second) > 0.005, "another grasp draws another picture");
    // Hiding the reference and grasping hands changes the picture too.
    results->toggle(1)->setChecked(false);
    results->toggle(2)->setChecked(false);
    const QImage touching_only = window->view()->grabFramebuffer();
    QVERIFY(differingFraction(second, touching_only) > 0.002);
    // Sorting by energy descending keeps the selection on the same grasp.
    results->table()->sortItems(1, Qt::DescendingOrder);
    QCOMPARE(results->selectedIndex(), 1);
    // Export of the solution file and the picture.
    const QString out = QString(GUI_OUTPUT_DIR);
    QVERIFY(window->exportSolution(out + "/exported-solution.json"));
    QVERIFY(window->exportPng(out + "/exported-view.png"));
    QVERIFY(!QImage(out + "/exported-view.png").isNull());
  }

  void sessionRoundTripRestoresItExactly() {
    auto window = example2Window(4);
    QVERIFY(window);
    window->problemPanel()->jointTable()->item(1, ProblemPanel::kJointStiffness)->setText("310.5");
    QVERIFY(solveAndWait(*window));
    window->resultsPanel()->select(1);
    QTemporaryDir dir;
    const QString path = dir.filePath("session.json");
    QVERIFY(window->saveSession(path));
    const std::string saved = serializeSession(window->session(), path.toStdString());

    MainWindow reopened;
    reopened.setDialogsEnabled(false);
    reopened.show();
    QVERIFY(QTest::qWaitForWindowExposed(&reopened));
    QVERIFY(reopened.openSession(path));
    QCOMPARE(serializeSession(reopened.session(), path.toStdString()), saved);
    QCOMPARE(reopened.session().selected, 1);
    QCOMPARE(reopened.resultsPanel()->selectedIndex(), 1);
    QCOMPARE(reopened.resultsPanel()->count(), window->resultsPanel()->count());
    QCOMPARE(reopened.problemPanel()->jointTable()->item(1, ProblemPanel::kJointStiffness)->text(),
             QString("310.5"));
    const auto& a = window->session().result.solutions;
    const auto& b = reopened.session().result.solutions;
    QCOMPARE(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      QVERIFY(a[i].q_reference == b[i].q_reference);  // bit-exact
      QVERIFY(a[i].X_WP.matrix() == b[i].X_WP.matrix());
      QCOMPARE(a[i].energy, b[i].energy);
    }
    QVERIFY(reopened.recentFiles().contains(QFileInfo(path).absoluteFilePath()));
  }

  void brokenFilesShowAnErrorAndLeaveTheSessionUntouched() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    const std::string before = serializeSession(window->session(), "/tmp/x.json");
    QTemporaryDir dir;
    auto write = [&](const QString& name, const QByteArray& text) {
      QFile file(dir.filePath(name));
      file.open(QIODevice::WriteOnly);
      file.write(text);
      return dir.filePath(name);
    };
    QFile example(kExample2);
    QVERIFY(example.open(QIODevice::ReadOnly));
    const QByteArray example_text = example.readAll();
    QSignalSpy errors(window.get(), &MainWindow::errorReported);
    // Not JSON, a session whose results are cut short, and a problem with a typo.
    QVERIFY(!window->openFile(write("garbage.json", "{ \"format\": \"prehensile-session/1\", ")));
    QVERIFY(!window->openSession(
        write("cut.json", "{\"format\": \"prehensile-session/1\", \"problem\": " + example_text +
                              ", \"results\": {\"solutions\": [{}]}}")));
    QByteArray typo = example_text;
    typo.replace("\"contacts\"", "\"contactz\"");
    QVERIFY(!window->openProblem(write("typo.json", typo)));
    QVERIFY(!window->openSession(dir.filePath("missing.json")));
    QCOMPARE(errors.count(), 4);
    QVERIFY(errors.at(2).at(0).toString().contains("contactz"));
    QVERIFY(window->logPanel()->toPlainText().contains("contactz"));
    QCOMPARE(serializeSession(window->session(), "/tmp/x.json"), before);
    QVERIFY(window->resultsPanel()->count() >= 1);
  }

  void problemFilesRoundTripThroughTheCliFormat() {
    auto window = example2Window(4);
    QVERIFY(window);
    QTemporaryDir dir;
    const QString path = dir.filePath("problem.json");
    QVERIFY(window->saveProblem(path));
    QCOMPARE(sniffFileKind(path.toStdString()), std::string("problem"));
    const GraspProblem read = readProblemFile(path.toStdString(), {dataDirs()});
    GraspProblem original = window->session().problem;
    original.source_path = path.toStdString();
    GraspProblem again = read;
    again.source_path = path.toStdString();
    QCOMPARE(serializeProblem(again), serializeProblem(original));
  }

  void screenshotAfterASolveMatchesTheGolden() {
    auto window = example2Window(4);
    QVERIFY(window);
    window->resize(1280, 860);
    QVERIFY(solveAndWait(*window));
    window->statusBar()->clearMessage();  // carries the wall time
    // The view is framed on the first grasp shown during the search, which depends on which
    // worker finishes first: frame the final grasp so that the picture is deterministic.
    window->view()->fitToScene();
    QTest::qWait(200);
    const QImage shot = window->grab().toImage();
    const QString actual_path = QString(GUI_OUTPUT_DIR) + "/workbench.actual.png";
    shot.save(actual_path);
    const QString golden = QString(GUI_GOLDEN_DIR) + "/workbench.png";
    const char* update = std::getenv("PREHENSILE_UPDATE_GOLDENS");
    if (update && std::string(update) == "1") {
      QVERIFY(shot.save(golden));
      QSKIP("updated the golden");
    }
    QVERIFY2(QFile::exists(golden), qPrintable("no golden; actual written to " + actual_path));
    const auto comparison =
        render::compareImages(render::readPng(golden.toStdString()), toImage(shot), 24, 0.003);
    if (!comparison.passed && !comparison.diff.empty()) {
      render::writePng(comparison.diff,
                       (QString(GUI_OUTPUT_DIR) + "/workbench.diff.png").toStdString());
    }
    QVERIFY2(comparison.passed,
             qPrintable(QString("%1 % of the pixels differ (see %2 and workbench.diff.png)")
                            .arg(100.0 * comparison.differing_fraction)
                            .arg(actual_path)));
  }
};

QTEST_MAIN(GuiTests)
#include "gui_tests.moc"
