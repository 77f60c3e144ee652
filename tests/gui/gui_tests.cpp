// Qt Test cases for the workbench: they drive MainWindow through its own widgets and public
// operations, under Xvfb (see CMakeLists.txt).
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QRandomGenerator>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QToolButton>
#include <QUndoStack>
#include <QWheelEvent>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "autosave.hpp"
#include "grasp_view.hpp"
#include "hand_catalog.hpp"
#include "main_window.hpp"
#include "mesh_object.hpp"
#include "picking.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/render/image.hpp"
#include "prehensile/render/raycast.hpp"
#include "prehensile/render/scene_builder.hpp"
#include "problem_panel.hpp"
#include "results_panel.hpp"
#include "session.hpp"
#include "support/result_fields.hpp"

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

/// A known point of example 2's ellipsoid on the side the default view shows (for clicks that
/// pick a region).
Eigen::Vector3d visibleObjectPoint(const MainWindow& window) {
  return window.session().problem.object->evaluate(0, {4.9, 1.2}).p;
}

/// The view's pixel where `p` is drawn; nothing when it is off the view.
std::optional<QPoint> viewPixel(const GraspView& view, const Eigen::Vector3d& p) {
  const auto pixel = render::projectToPixel(view.camera(), view.width(), view.height(), p);
  if (!pixel) return std::nullopt;
  return QPoint(int(std::lround(pixel->x())), int(std::lround(pixel->y())));
}

bool solveAndWait(MainWindow& window, int timeout_ms = 120000) {
  QSignalSpy finished(&window, &MainWindow::solveFinished);
  window.solve();
  return finished.wait(timeout_ms);
}

// A closed UV sphere of radius r as an ASCII STL (fans at the poles, so it is watertight).
QString writeSphereStl(const QString& path, double r, int n = 24) {
  std::ofstream out(path.toStdString());
  const auto point = [&](int i, int j) {
    const double theta = std::numbers::pi * i / n, phi = 2.0 * std::numbers::pi * j / n;
    return Eigen::Vector3d(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                           r * std::cos(theta));
  };
  out << "solid sphere\n";
  const auto face = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
    const Eigen::Vector3d nn = (b - a).cross(c - a).normalized();
    out << "facet normal " << nn.x() << " " << nn.y() << " " << nn.z() << "\nouter loop\n";
    for (const auto* v : {&a, &b, &c})
      out << "vertex " << v->x() << " " << v->y() << " " << v->z() << "\n";
    out << "endloop\nendfacet\n";
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i > 0) face(point(i, j), point(i + 1, j), point(i, j + 1));
      if (i < n - 1) face(point(i + 1, j), point(i + 1, j + 1), point(i, j + 1));
    }
  }
  out << "endsolid sphere\n";
  return path;
}

std::string joined(const std::vector<std::string>& fields) {
  std::string text;
  for (const std::string& f : fields) text += (text.empty() ? "" : ", ") + f;
  return text;
}

QString problemText(const Session& s) {
  return QString::fromStdString(
      serializeSession(s, "/tmp/compare/session.json", plugin::defaultHandRegistry()));
}

// Mesh instances of the three hand configurations in the view's scene.
int handInstances(const GraspView& view) {
  int n = 0;
  for (const auto& instance : view.scene().instances) {
    n += instance.group == "touching" || instance.group == "grasping" ||
         instance.group == "reference";
  }
  return n;
}

/// A shown window with the default problem of the first hand whose label starts with `hand`.
std::unique_ptr<MainWindow> windowWithHand(const QString& hand) {
  auto window = std::make_unique<MainWindow>();
  window->setDialogsEnabled(false);
  window->show();
  if (!QTest::qWaitForWindowExposed(window.get())) return nullptr;
  QComboBox* hands = window->problemPanel()->handCombo();
  const int index = hands->findText(hand, Qt::MatchStartsWith);
  if (index < 0) return nullptr;
  hands->setCurrentIndex(index);
  return window;
}

const QString kPowerGrasp =
    QStringLiteral(PREHENSILE_DATA_DIR "/resources/problems/sah_cylinder_power.json");

/// A pixel of the view where a click's ray first meets hand link `link` (as the window's own
/// link picking sees it), searched over the projections of that link's vertices.
std::optional<QPoint> linkPixel(const GraspView& view, int link) {
  const render::Scene& scene = view.scene();
  for (const render::MeshInstance& instance : scene.instances) {
    if (instance.link != link || instance.mesh < 0) continue;
    const render::Mesh& mesh = scene.meshes[static_cast<std::size_t>(instance.mesh)];
    for (std::size_t v = 0; v < mesh.positions.size(); v += 7) {
      const Eigen::Vector3d p = instance.X_WM * mesh.positions[v].cast<double>();
      const auto pixel = viewPixel(view, p);
      if (!pixel || !view.rect().contains(*pixel)) continue;
      const auto hit = pickLink(scene, render::pixelRay(view.camera(), view.width(), view.height(),
                                                        {double(pixel->x()), double(pixel->y())}));
      if (hit && hit->link == link) return pixel;
    }
  }
  return std::nullopt;
}

/// The contact of `problem` at the named site, or null.
const ContactSpec* siteContact(const GraspProblem& problem, const std::string& site) {
  for (const ContactSpec& c : problem.contacts)
    if (c.site >= 0 && problem.hand->sites[static_cast<std::size_t>(c.site)].name == site)
      return &c;
  return nullptr;
}

QAction* menuAction(QWidget& window, const QString& text) {
  for (QAction* action : window.findChildren<QAction*>()) {
    if (action->text().remove('&') == text) return action;
  }
  return nullptr;
}

}  // namespace

class GuiTests : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(autosave_dir_.isValid());
    // Windows made here autosave into a folder of the test's own.
    qputenv("PREHENSILE_AUTOSAVE_DIR", autosave_dir_.path().toLocal8Bit());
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
    // And the hand, at rest beside it.
    int rest = 0;
    for (const auto& instance : window.view()->scene().instances) rest += instance.group == "rest";
    QVERIFY(rest > 0);
    window.grab().toImage().save(QString(GUI_OUTPUT_DIR) + "/first-window.png");  // to look at
  }

  void loadingExample2FillsTheTables() {
    auto window = example2Window();
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    QVERIFY(panel->handCombo()->currentText().startsWith("schunk_sah"));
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
    // Three fingers, then the SAH's seven contact sites (none used by example 2).
    QCOMPARE(contacts->rowCount(), 3 + 7);
    QCOMPARE(contacts->item(1, ProblemPanel::kUse)->text(), QString("index"));
    QCOMPARE(contacts->item(3, ProblemPanel::kUse)->text(), QString("palm"));
    QCOMPARE(contacts->item(3, ProblemPanel::kUse)->checkState(), Qt::Unchecked);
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

  void solveShowsProgressAndCancelStopsTheSearch() {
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
    const int done_at_cancel = window->progressBar()->value();
    QTest::mouseClick(window->cancelButton(), Qt::LeftButton);
    // How fast it stops is a benchmark's figure (prehensile-bench --example responsiveness);
    // here: it stops, long before its 400 starts, and says it was cancelled. The wait is a
    // hang guard only.
    QVERIFY(finished.wait(60000));
    qInfo("cancel: search stopped after %.0f ms", window->lastCancelLatencyMs());
    QVERIFY(window->lastCancelLatencyMs() >= 0.0);
    QVERIFY(window->session().result.stats.cancelled);
    QVERIFY2(window->session().result.stats.starts < 400,
             qPrintable(QString("%1 starts done (%2 when Cancel was clicked)")
                            .arg(window->session().result.stats.starts)
                            .arg(done_at_cancel)));
    QVERIFY(!window->solving());
    QVERIFY(window->solveButton()->isEnabled());
    // The bar, the line below and the result agree on what was done.
    const SynthesisStats& st = window->session().result.stats;
    QCOMPARE(window->progressBar()->format(), QString("cancelled at %1 / 400").arg(st.starts));
    QCOMPARE(window->progressBar()->value(), st.starts);
    QCOMPARE(window->progressBar()->maximum(), 400);
    QVERIFY2(window->progressLabel()->text().contains(
                 QString("%1 of %2 starts feasible").arg(st.feasible).arg(st.starts)),
             qPrintable(window->progressLabel()->text()));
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
    // Solo: one click shows the grasping hand alone.
    QSignalSpy redraws(results, &ResultsPanel::sceneOptionsChanged);
    QTest::mouseClick(results->soloButton(1), Qt::LeftButton);
    QCOMPARE(redraws.count(), 1);
    QVERIFY(!results->toggle(0)->isChecked() && results->toggle(1)->isChecked() &&
            !results->toggle(2)->isChecked());
    for (const auto& instance : window->view()->scene().instances)
      QVERIFY(instance.group != "touching" && instance.group != "reference");
    QVERIFY(handInstances(*window->view()) > 0);
    results->toggle(0)->setChecked(true);
    results->toggle(1)->setChecked(false);
    // Sorting by energy descending keeps the selection on the same grasp.
    results->table()->sortItems(1, Qt::DescendingOrder);
    QCOMPARE(results->selectedIndex(), 1);
    // Export of the solution file and the picture.
    const QString out = QString(GUI_OUTPUT_DIR);
    QVERIFY(window->exportSolution(out + "/exported-solution.json"));
    QVERIFY(window->exportPng(out + "/exported-view.png"));
    QVERIFY(!QImage(out + "/exported-view.png").isNull());
  }

  void viewFacesEachGraspUntilTheUserMovesIt() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    GraspView* view = window->view();
    ResultsPanel* results = window->resultsPanel();
    QVERIFY(results->count() >= 2);
    const auto direction = [&] {
      const render::Camera c = view->camera();
      return Eigen::Vector3d((c.target - c.eye).normalized());
    };
    const auto faced = [&] { return view->scene().camera.grasp_forward.value().normalized(); };
    QVERIFY(view->followsGrasp());
    QVERIFY(view->scene().camera.grasp_forward.has_value());
    QVERIFY((direction() - faced()).norm() < 1e-6);
    results->select(1);
    QVERIFY((direction() - faced()).norm() < 1e-6);
    // A turn of the wheel (zoom) is the user's: the view stays where they put it.
    const QPointF centre(view->width() / 2.0, view->height() / 2.0);
    QWheelEvent wheel(centre, view->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(view, &wheel);
    QVERIFY(!view->followsGrasp());
    const Eigen::Vector3d kept = direction();
    // Another grasp that is faced from elsewhere (neighbouring grasps may share the direction
    // the view choice finds): the view stays.
    bool elsewhere = false;
    for (int k = 0; k < results->count() && !elsewhere; ++k) {
      if (k == 1) continue;
      results->select(k);
      elsewhere = (faced() - kept).norm() > 1e-3;
    }
    QVERIFY2(elsewhere, "every grasp is faced from the same side");
    QVERIFY((direction() - kept).norm() < 1e-9);
    // The grasp preset (key 5) faces it again and follows.
    view->setViewPreset(render::ViewPreset::kGrasp);
    QVERIFY(view->followsGrasp());
    QVERIFY((direction() - faced()).norm() < 1e-6);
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
    const std::string saved =
        serializeSession(window->session(), path.toStdString(), plugin::defaultHandRegistry());

    MainWindow reopened;
    reopened.setDialogsEnabled(false);
    reopened.show();
    QVERIFY(QTest::qWaitForWindowExposed(&reopened));
    QVERIFY(reopened.openSession(path));
    QCOMPARE(
        serializeSession(reopened.session(), path.toStdString(), plugin::defaultHandRegistry()),
        saved);
    QCOMPARE(reopened.session().selected, 1);
    QCOMPARE(reopened.resultsPanel()->selectedIndex(), 1);
    QCOMPARE(reopened.resultsPanel()->count(), window->resultsPanel()->count());
    // Every field, which the text comparison above cannot see if both sides drop one.
    const auto lost = [](const SynthesisResult& a, const SynthesisResult& b) {
      return QString::fromStdString(joined(test_support::resultDifferences(a, b)));
    };
    QCOMPARE(lost(window->session().result, reopened.session().result), QString());
    QCOMPARE(reopened.problemPanel()->jointTable()->item(1, ProblemPanel::kJointStiffness)->text(),
             QString("310.5"));

    // A result in which every field holds a value of its own (a symmetric copy, self-clearances
    // of "no such pair" and "not computed", a best infeasible attempt, a diagnosis, stats),
    // through a session file the workbench opens.
    QVERIFY(window->session().result.solutions.size() >= 2);
    for (const GraspSolution& s : window->session().result.solutions) {
      QVERIFY(std::isfinite(s.clearance_finger_finger));
      QVERIFY(std::isfinite(s.clearance_finger_palm));
    }
    Session every = window->session();
    every.result = test_support::withEveryFieldSet(every.result);
    const QString every_path = dir.filePath("every.json");
    writeTextFileAtomically(every_path, serializeSession(every, every_path.toStdString(),
                                                         plugin::defaultHandRegistry()));
    QVERIFY(reopened.openSession(every_path));
    QCOMPARE(lost(every.result, reopened.session().result), QString());
    QCOMPARE(reopened.session().selected, 1);
    QCOMPARE(reopened.session().result.solutions[1].symmetric_copy_of, 0);
    QVERIFY(std::isinf(reopened.session().result.solutions[1].clearance_finger_finger));
    QVERIFY(std::isnan(reopened.session().result.solutions[1].clearance_finger_palm));
    QVERIFY(reopened.recentFiles().contains(QFileInfo(path).absoluteFilePath()));
  }

  void sessionsOfTheFirstFormatStillOpen() {
    // Written by the workbench before sessions embedded the solution writer's result set.
    const QString dir = QStringLiteral(PREHENSILE_DATA_DIR "/tests/data/sessions/");
    const QString results = dir + "v1_example1_results.session.json";
    QCOMPARE(sniffFileKind(results.toStdString()), std::string("session"));
    const Session old = parseSession(readTextFile(results.toStdString()), results.toStdString(),
                                     plugin::defaultHandRegistry(), {dataDirs()});
    QVERIFY(old.has_result);
    QCOMPARE(old.result.solutions.size(), std::size_t{1});
    const GraspSolution& s = old.result.solutions[0];
    QCOMPARE(s.energy, 0.8907180473251627);
    QCOMPARE(s.q_touching[3], -1.5707963267948966);
    QCOMPARE(s.contacts.size(), std::size_t{2});
    QVERIFY(std::isnan(s.clearance_finger_finger));  // not kept then
    QCOMPARE(old.result.stats.starts, 8);
    QCOMPARE(old.selected, 0);
    // Saved again, it is a session of the current format with the same results.
    const std::string again =
        serializeSession(old, "/tmp/again.json", plugin::defaultHandRegistry());
    QVERIFY(again.find(kSessionFormat) != std::string::npos);
    const Session back =
        parseSession(again, "/tmp/again.json", plugin::defaultHandRegistry(), {dataDirs()});
    QCOMPARE(
        QString::fromStdString(joined(test_support::resultDifferences(old.result, back.result))),
        QString());

    const QString infeasible = dir + "v1_example1_infeasible.session.json";
    MainWindow window;
    window.setDialogsEnabled(false);
    QVERIFY(window.openSession(infeasible));
    const SynthesisResult& r = window.session().result;
    QVERIFY(r.solutions.empty() && r.has_best_infeasible);
    QVERIFY(r.diagnosis.ran);
    QCOMPARE(r.diagnosis.summary, std::string("torques too small"));
    QCOMPARE(window.resultsPanel()->count(), 1);
  }

  void brokenFilesShowAnErrorAndLeaveTheSessionUntouched() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    const std::string before =
        serializeSession(window->session(), "/tmp/x.json", plugin::defaultHandRegistry());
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
    QCOMPARE(serializeSession(window->session(), "/tmp/x.json", plugin::defaultHandRegistry()),
             before);
    QVERIFY(window->resultsPanel()->count() >= 1);
  }

  void packagePathsResolveAHandsMeshes() {
    // A hand whose URDF names its meshes by package://sah_metres_meshes/, copied where no
    // folder above it is that package: the problem cannot load until the workbench is told
    // where the package is; a malformed or missing entry is refused and changes nothing.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString data = QStringLiteral(PREHENSILE_DATA_DIR);
    const QString hands = data + "/tests/data/hands";
    for (const char* f : {"sah_package_uris.hand.json", "sah_package_uris.urdf"})
      QVERIFY(QFile::copy(hands + "/sah_package_uris/" + f, dir.filePath(f)));
    QFile problem_in(data + "/tests/data/problems/sah_m_meshes_ellipsoid.json");
    QVERIFY(problem_in.open(QIODevice::ReadOnly));
    QByteArray text = problem_in.readAll();
    text.replace("../hands/sah_metres_meshes/sah_metres_meshes.hand.json",
                 "sah_package_uris.hand.json");
    QFile problem_out(dir.filePath("problem.json"));
    QVERIFY(problem_out.open(QIODevice::WriteOnly));
    problem_out.write(text);
    problem_out.close();

    MainWindow window;
    window.setDialogsEnabled(false);
    QVERIFY(window.setPackagePaths({}, nullptr, false));
    QSignalSpy errors(&window, &MainWindow::errorReported);
    QVERIFY(!window.openProblem(dir.filePath("problem.json")));
    QVERIFY2(errors.last().at(0).toString().contains("package 'sah_metres_meshes' not found"),
             qPrintable(errors.last().at(0).toString()));

    QString error;
    QVERIFY(!window.setPackagePaths({"sah_metres_meshes"}, &error, false));
    QVERIFY2(error.contains("package path 1") && error.contains("NAME=DIR"), qPrintable(error));
    QVERIFY(!window.setPackagePaths({"", "sah_metres_meshes=" + dir.filePath("nowhere")}, &error,
                                    false));
    QVERIFY2(error.contains("package path 2") && error.contains("does not exist"),
             qPrintable(error));
    QVERIFY(window.packagePaths().isEmpty());

    QVERIFY(window.setPackagePaths({"sah_metres_meshes=" + hands + "/sah_metres_meshes"}, &error,
                                   false));
    QVERIFY2(window.openProblem(dir.filePath("problem.json")),
             qPrintable(errors.isEmpty() ? QString() : errors.last().at(0).toString()));
    QCOMPARE(QString::fromStdString(window.session().problem.hand->name),
             QString("sah_package_uris"));
  }

  // Found by fuzz_session: numbers a hand-edited session may hold that the reader once took
  // on trust (a count of 1e95, undefined behaviour as an int; a finger the hand lacks).
  void sessionNumbersOutOfRangeAreRefused() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    QVERIFY(window->resultsPanel()->count() >= 1);
    const std::string origin = "/tmp/edited.json";
    const nlohmann::json saved = nlohmann::json::parse(
        serializeSession(window->session(), origin, plugin::defaultHandRegistry()));
    auto refusal = [&](const std::function<void(nlohmann::json&)>& edit) {
      nlohmann::json j = saved;
      edit(j);
      try {
        parseSession(j.dump(), origin, plugin::defaultHandRegistry(), {dataDirs()});
      } catch (const std::exception& e) {
        return std::string(e.what());
      }
      return std::string("accepted");
    };
    QVERIFY(refusal([](nlohmann::json&) {}) == "accepted");
    const std::string huge =
        refusal([](nlohmann::json& j) { j["results"]["stats"]["starts"] = 8.9e94; });
    QVERIFY2(huge.find("/results/stats/starts: expected an integer") != std::string::npos,
             huge.c_str());
    const std::string finger = refusal([](nlohmann::json& j) {
      j["results"]["solutions"][0]["contacts"][0]["finger"] = "little";
    });
    QVERIFY2(finger.find("/results/solutions/0/contacts/0/finger: expected a finger of the hand") !=
                 std::string::npos,
             finger.c_str());
    const std::string selected = refusal([](nlohmann::json& j) { j["selected"] = 2.5; });
    QVERIFY2(selected.find("selected: expected a whole number") != std::string::npos,
             selected.c_str());
  }

  void problemFilesRoundTripThroughTheCliFormat() {
    auto window = example2Window(4);
    QVERIFY(window);
    QTemporaryDir dir;
    const QString path = dir.filePath("problem.json");
    QVERIFY(window->saveProblem(path));
    QCOMPARE(sniffFileKind(path.toStdString()), std::string("problem"));
    const GraspProblem read =
        readProblemFile(path.toStdString(), plugin::defaultHandRegistry(), {dataDirs()});
    GraspProblem original = window->session().problem;
    original.source_path = path.toStdString();
    GraspProblem again = read;
    again.source_path = path.toStdString();
    QCOMPARE(serializeProblem(again, plugin::defaultHandRegistry()),
             serializeProblem(original, plugin::defaultHandRegistry()));
  }

  void handsComeFromTheRegistryAndBadPluginsAreListed() {
    MainWindow window;
    window.setDialogsEnabled(false);
    HandCatalog catalog;
    bool plugin = false;
    for (const HandEntry& e : catalog.entries()) plugin = plugin || e.plugin;
    QVERIFY2(plugin, "the build's hand plugins are listed");
    bool labelled = false;
    for (int i = 0; i < window.problemPanel()->handCombo()->count(); ++i)
      labelled = labelled || window.problemPanel()->handCombo()->itemText(i).contains("(plugin)");
    QVERIFY(labelled);
    const QString about = aboutHtml(catalog, "test renderer");
    QVERIFY(about.contains("schunk_sah"));
    QVERIFY(about.contains("plugin API 1"));
    QVERIFY(about.contains("Eigen"));
    // A file that is no plugin in a plugin folder: reported, the other hands stay.
    QTemporaryDir dir;
    QFile bad(dir.filePath("libprehensile_hand_broken.so"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("not an ELF file");
    bad.close();
    const HandCatalog with_bad(plugin::HandSearchPaths{{dir.path().toStdString()}, dataDirs()});
    QVERIFY(!with_bad.entries().empty());
    QCOMPARE(with_bad.loadErrors().size(), 1);
    QVERIFY(with_bad.loadErrors().front().contains("libprehensile_hand_broken.so"));
  }

  void pickingRaysHitTheSurface() {
    // pixelRay inverts projectToPixel.
    render::Camera camera;
    camera.eye = {100, -200, 80};
    camera.target = {5, 0, -3};
    camera.up = {0, 0, 1};
    camera.lens_shift = {0.1, -0.05};
    const Eigen::Vector3d p(12, -7, 9);
    const auto pixel = render::projectToPixel(camera, 640, 480, p);
    QVERIFY(pixel);
    const Ray ray = pixelRay(camera, 640, 480, *pixel);
    const Eigen::Vector3d to_p = (p - ray.origin).normalized();
    QVERIFY((to_p - ray.direction).norm() < 1e-9);
    // A sphere: the first hit is at distance |o| - r along a ray through the centre, and its
    // parameters give back the point.
    const auto sphere = makeParametricSurface("sphere", {{"radius", {30.0}}});
    Ray axis{{0, -100, 0}, {0, 1, 0}};
    auto hit = pickSurface(*sphere, axis);
    QVERIFY(hit);
    QVERIFY(std::abs(hit->t - 70.0) < 1e-6);
    QVERIFY((hit->point - Eigen::Vector3d(0, -30, 0)).norm() < 1e-6);
    QVERIFY((sphere->evaluate(hit->patch, hit->gamma).p - hit->point).norm() < 1e-6);
    QVERIFY(hit->normal.dot(Eigen::Vector3d(0, -1, 0)) > 0.999);
    // An oblique ray onto an ellipsoid lands on the surface.
    const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {60.0, 40.0, 20.0}}});
    hit = pickSurface(*ellipsoid, Ray{{80, -90, 50}, Eigen::Vector3d(-80, 85, -45).normalized()});
    QVERIFY(hit);
    QVERIFY(std::abs(ellipsoid->insideOutside(hit->point).value) < 1e-6);
    // A miss.
    QVERIFY(!pickSurface(*sphere, Ray{{0, -100, 50}, {0, 1, 0}}));
    // Triangles: the nearer of two.
    const std::vector<Eigen::Vector3d> v = {{-1, 5, -1}, {1, 5, -1}, {0, 5, 1},
                                            {-1, 2, -1}, {1, 2, -1}, {0, 2, 1}};
    const std::vector<Eigen::Vector3i> t = {{0, 1, 2}, {3, 4, 5}};
    const auto th = intersectTriangles(Ray{{0, 0, 0}, {0, 1, 0}}, v, t);
    QVERIFY(th);
    QCOMPARE(th->triangle, 1);
    QVERIFY(std::abs(th->t - 2.0) < 1e-12);
    // A region around a hit lies in the patch's domain and contains the hit.
    const ParameterBox box = regionAround(*ellipsoid, hit->patch, hit->gamma, 5.0);
    QVERIFY(ellipsoid->domain(hit->patch).contains(box, 2));
    QVERIFY(box.lower[0] <= hit->gamma[0] && hit->gamma[0] <= box.upper[0]);
    QVERIFY(box.upper[0] - box.lower[0] < 1.0);
  }

  void clickingTheObjectSetsTheFingersRegion() {
    auto window = example2Window(4);
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    GraspView* view = window->view();
    QTest::qWait(50);
    const Eigen::Vector3d target = visibleObjectPoint(*window);
    const std::optional<QPoint> pixel = viewPixel(*view, target);
    QVERIFY(pixel);
    panel->setPickRow(1);  // index
    panel->setPickRadius(8.0);
    const int edits = window->undoStack()->count();
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, *pixel);
    const ContactSpec& c = window->session().problem.contacts.at(1);
    QCOMPARE(c.finger, 1);
    QVERIFY2(!isWholePatch(*window->session().problem.object, c.patch, c.region),
             qPrintable(window->statusBar()->currentMessage()));
    const SurfacePoint mid = window->session().problem.object->evaluate(
        c.patch, 0.5 * (c.region.lower + c.region.upper));
    QVERIFY2((mid.p - target).norm() < 3.0, "the region is centred where the click hit");
    QCOMPARE(window->undoStack()->count(), edits + 1);
    bool drawn = false;
    for (const auto& instance : view->scene().instances)
      drawn = drawn || instance.group == "region index";
    QVERIFY(drawn);
    // A larger radius widens it, and one undo takes the pick back.
    const double width = c.region.upper[0] - c.region.lower[0];
    panel->pickRadiusSpin()->setValue(16.0);
    const ContactSpec& wider = window->session().problem.contacts.at(1);
    QVERIFY(wider.region.upper[0] - wider.region.lower[0] > 1.5 * width);
    window->undoStack()->undo();
    window->undoStack()->undo();
    QVERIFY(isWholePatch(*window->session().problem.object,
                         window->session().problem.contacts[1].patch,
                         window->session().problem.contacts[1].region));
  }

  void meshObjectsLoadPickAndBrokenOnesChangeNothing() {
    auto window = example2Window(4);
    QVERIFY(window);
    QTemporaryDir dir;
    const QString sphere = writeSphereStl(dir.filePath("ball.stl"), 0.03, 64);  // metres
    QSignalSpy loaded(window.get(), &MainWindow::objectLoaded);
    QVERIFY(window->openObject(sphere, "m"));
    QVERIFY(loaded.wait(30000));
    const GraspProblem& p = window->session().problem;
    const auto* mesh = dynamic_cast<const MeshSurface*>(p.object.get());
    QVERIFY(mesh);
    QCOMPARE(mesh->spec().scale, 1000.0);  // m to the SAH's mm
    QVERIFY(std::abs(mesh->boundingRadius() - 30.0) < 1.5);
    QCOMPARE(mesh->patchCount(), 3);  // one region per finger
    for (const ContactSpec& c : p.contacts) {
      QCOMPARE(mesh->spec().regions[c.patch].name, p.hand->fingers[c.finger].name);
    }
    QCOMPARE(window->problemPanel()->objectTypeCombo()->currentText(), QString("mesh"));
    QVERIFY(window->recentObjects().contains(QFileInfo(sphere).absoluteFilePath()));
    int regions = 0;
    for (const auto& instance : window->view()->scene().instances)
      regions += instance.group.rfind("region ", 0) == 0;
    QCOMPARE(regions, 3);

    // Clicking moves the thumb's patch onto the click.
    GraspView* view = window->view();
    const Eigen::Vector3d target(0, -30, 0);  // faces the iso camera
    const auto pixel =
        render::projectToPixel(view->camera(), view->width(), view->height(), target);
    QVERIFY(pixel);
    window->problemPanel()->setPickRadius(8.0);
    QVERIFY2(window->pickAt(0, QPointF(pixel->x(), pixel->y())),
             qPrintable(window->statusBar()->currentMessage()));
    const auto* picked = dynamic_cast<const MeshSurface*>(window->session().problem.object.get());
    QVERIFY(picked);
    const MeshRegion& thumb = picked->spec().regions[window->session().problem.contacts[0].patch];
    QCOMPARE(thumb.name, std::string("thumb"));
    QVERIFY((thumb.center - target).norm() < 2.0);
    QCOMPARE(thumb.radius, 8.0);

    // The unit can be changed afterwards (here: the file is read as millimetres).
    QVERIFY(window->problemPanel()->meshUnitCombo());
    window->problemPanel()->meshUnitCombo()->setCurrentText("mm");
    QVERIFY(loaded.wait(30000));
    const auto* rescaled = dynamic_cast<const MeshSurface*>(window->session().problem.object.get());
    QVERIFY(rescaled);
    QCOMPARE(rescaled->spec().scale, 1.0);

    // Broken meshes: an error, and the session as it was.
    const QString before = problemText(window->session());
    QSignalSpy errors(window.get(), &MainWindow::errorReported);
    QFile garbage(dir.filePath("broken.stl"));
    QVERIFY(garbage.open(QIODevice::WriteOnly));
    garbage.write("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\nendsolid\n");
    garbage.close();
    QVERIFY(window->openObject(garbage.fileName(), "mm"));
    QVERIFY(errors.wait(30000));
    QVERIFY(errors.last().at(0).toString().contains("broken.stl"));
    QVERIFY(window->openObject(dir.filePath("missing.obj"), "mm"));
    QVERIFY(errors.wait(30000));
    QCOMPARE(problemText(window->session()), before);
    QCOMPARE(window->undoStack()->undoText(), QString("Rescale object"));
  }

  void qualityMeasuresFillColumnsAndRankTheList() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    ResultsPanel* results = window->resultsPanel();
    QSignalSpy computed(results, &ResultsPanel::qualitiesComputed);
    QVERIFY(!results->qualityPending() || computed.wait(120000));
    QVERIFY(results->count() >= 2);
    for (int i = 0; i < results->count(); ++i) {
      QVERIFY(results->quality(i));
      QVERIFY(results->quality(i)->robustness);
    }
    QTableWidget* table = results->table();
    QVERIFY(table->item(0, ResultsPanel::kEpsilon)->data(Qt::UserRole + 1).canConvert<double>());
    results->setRankBy(QualityMeasure::kEpsilon);
    // Row 0 holds rank 1: the largest epsilon among the feasible grasps.
    QCOMPARE(table->item(0, ResultsPanel::kRank)->data(Qt::DisplayRole).toInt(), 1);
    const int best = table->item(0, ResultsPanel::kRank)->data(Qt::UserRole).toInt();
    for (int i = 0; i < results->count(); ++i) {
      QVERIFY(results->quality(best)->epsilon >= results->quality(i)->epsilon);
    }
    QCOMPARE(results->rankOrder().front(), best);
  }

  void autosaveRestoresTheSessionAfterAKill() {
#ifndef PREHENSILE_GUI_EXE
    QSKIP("no workbench executable");
#else
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    // Example 2 with many starts on two threads, so that the kill lands mid-solve.
    GraspProblem problem =
        readProblemFile(kExample2.toStdString(), plugin::defaultHandRegistry(), {dataDirs()});
    problem.solver.starts = 400;
    problem.solver.threads = 2;
    problem.joint_stiffness[1] = 310.5;
    problem.source_path.clear();
    const QString problem_path = dir.filePath("problem.json");
    writeTextFileAtomically(problem_path, serializeProblem(problem, plugin::defaultHandRegistry()));
    const QString autosave_dir = dir.filePath("autosave");
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("PREHENSILE_AUTOSAVE_DIR", autosave_dir);
    const auto launch = [&](QProcess& p, const QStringList& args) {
      p.setProcessEnvironment(env);
      p.setProcessChannelMode(QProcess::ForwardedErrorChannel);
      p.start(PREHENSILE_GUI_EXE, args);
      return p.waitForStarted(10000);
    };
    const auto autosaves = [&] {
      return QDir(autosave_dir).entryInfoList({"autosave-*.json"}, QDir::Files);
    };
    const auto readJson = [](const QString& path) {
      QFile f(path);
      if (!f.open(QIODevice::ReadOnly)) return nlohmann::json();
      try {
        return nlohmann::json::parse(f.readAll().toStdString());
      } catch (const std::exception&) {
        return nlohmann::json();
      }
    };
    QElapsedTimer clock;
    clock.start();
    QProcess first;
    QVERIFY(launch(first, {problem_path, "--solve"}));
    // Wait for an autosave that holds the running solve's best grasp.
    nlohmann::json before;
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
          const auto files = autosaves();
          if (files.size() != 1) return false;
          before = readJson(files.front().absoluteFilePath());
          return before.contains("results") && !before["results"]["solutions"].empty();
        }(),
        40000);
    QCOMPARE(first.state(), QProcess::Running);
    first.kill();  // SIGKILL: no clean exit, the lock file stays
    QVERIFY(first.waitForFinished(10000));
    QCOMPARE(QDir(autosave_dir).entryList({"autosave-*.lock"}).size(), 1);
    // The killed session read back: the problem as loaded, and a best-so-far result.
    const std::string killed_path = autosaves().front().absoluteFilePath().toStdString();
    const Session killed =
        parseSession(before.dump(), killed_path, plugin::defaultHandRegistry(), {dataDirs()});
    QCOMPARE(killed.problem.joint_stiffness[1], 310.5);
    QCOMPARE(killed.problem.solver.starts, 400);
    QVERIFY(killed.has_result && killed.result.stats.cancelled);
    QVERIFY(killed.result.solutions.front().feasible);

    QProcess second;
    QVERIFY(launch(second, {"--restore-autosave"}));
    // The restored window autosaves at once into its own slot; the old one is gone.
    nlohmann::json after;
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
          const auto files = autosaves();
          if (files.size() != 1 || files.front().absoluteFilePath().toStdString() == killed_path)
            return false;
          after = readJson(files.front().absoluteFilePath());
          return after.contains("problem");
        }(),
        30000);
    second.kill();
    second.waitForFinished(10000);
    QCOMPARE(after["problem"].dump(), before["problem"].dump());
    QCOMPARE(after["results"].dump(), before["results"].dump());
    QVERIFY(after["selected"] == before["selected"]);
    qInfo("autosave kill and restore: %lld ms", static_cast<long long>(clock.elapsed()));
#endif
  }

  void resultsGoStaleOnAnEditAndUndoBringsThemBack() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    GraspView* view = window->view();
    ResultsPanel* results = window->resultsPanel();
    const int drawn = handInstances(*view);
    QVERIFY(drawn > 0);
    QVERIFY(!window->resultsStale());
    QVERIFY(window->isWindowModified());  // the results are in no file yet
    QTemporaryDir dir;
    QVERIFY(window->saveSession(dir.filePath("fresh.json")));
    QVERIFY(!window->isWindowModified());

    // A friction coefficient changes what a grasp is: the list is greyed, no hand is drawn.
    QTableWidget* contacts = window->problemPanel()->contactTable();
    contacts->item(0, ProblemPanel::kFriction)->setText("0.3");
    QVERIFY(window->resultsStale());
    QVERIFY(window->staleBanner()->isVisibleTo(window.get()));
    QVERIFY(!results->table()->isEnabled());
    QCOMPARE(handInstances(*view), 0);
    QVERIFY(window->progressLabel()->text().contains("earlier problem"));
    window->grab().toImage().save(QString(GUI_OUTPUT_DIR) + "/stale-results.png");  // to look at
    QVERIFY(!window->exportSolution(dir.filePath("stale-solution.json")));
    // Saved now, the session holds the edited problem and no results of the other one.
    QVERIFY(window->saveSession(dir.filePath("stale.json")));
    const Session saved = parseSession(readTextFile(dir.filePath("stale.json").toStdString()),
                                       dir.filePath("stale.json").toStdString(),
                                       plugin::defaultHandRegistry(), {dataDirs()});
    QVERIFY(!saved.has_result);
    QCOMPARE(saved.problem.contacts[0].friction, 0.3);
    QVERIFY(results->count() >= 1);  // still listed in the window, for undo

    // Undo restores the problem the grasps solve: drawn and current again.
    window->undo();
    QVERIFY(!window->resultsStale());
    QVERIFY(!window->staleBanner()->isVisibleTo(window.get()));
    QVERIFY(results->table()->isEnabled());
    QCOMPARE(handInstances(*view), drawn);
    QVERIFY(window->exportSolution(dir.filePath("solution.json")));

    // Search settings alone do not make them stale.
    window->problemPanel()->seedSpin()->setValue(99);
    QVERIFY(!window->resultsStale());

    // Another object: stale, and the problem is named after it.
    const QString ball = writeSphereStl(dir.filePath("ball.stl"), 0.03, 32);
    QSignalSpy loaded(window.get(), &MainWindow::objectLoaded);
    QVERIFY(window->openObject(ball, "m"));
    QVERIFY(loaded.wait(30000));
    QVERIFY(window->resultsStale());
    QCOMPARE(handInstances(*view), 0);
    QVERIFY2(!window->windowTitle().contains("example2"), qPrintable(window->windowTitle()));
    QVERIFY2(window->windowTitle().contains("ball"), qPrintable(window->windowTitle()));
    QVERIFY(window->suggestedFileName("session").contains("ball"));
    window->undo();  // the ellipsoid again, and its name
    QCOMPARE(window->session().problem.name, std::string("example2"));
    QVERIFY(window->windowTitle().startsWith("example2"));
    QVERIFY(!window->resultsStale());
  }

  void closingWithUnsavedChangesAsksAndKeepsTheAutosave() {
    QTemporaryDir dir;
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(window->saveSession(dir.filePath("s.json")));
    QVERIFY(!window->unsavedChanges());
    QVERIFY(!window->isWindowModified());
    window->problemPanel()->jointTable()->item(0, ProblemPanel::kJointStiffness)->setText("450");
    QVERIFY(window->unsavedChanges());
    QVERIFY(window->isWindowModified());
    int asked = 0;
    QMessageBox::StandardButton answer = QMessageBox::Cancel;
    window->setUnsavedChangesAnswer([&] {
      ++asked;
      return answer;
    });
    QVERIFY(!window->close());  // Cancel: the window stays
    QCOMPARE(asked, 1);
    QVERIFY(window->isVisible());
    // Save: written to the session's file, then closed.
    window->problemPanel()->jointTable()->item(0, ProblemPanel::kJointStiffness)->setText("460");
    answer = QMessageBox::Save;
    QVERIFY(window->close());
    QCOMPARE(asked, 2);
    const Session saved = parseSession(readTextFile(dir.filePath("s.json").toStdString()),
                                       dir.filePath("s.json").toStdString(),
                                       plugin::defaultHandRegistry(), {dataDirs()});
    QCOMPARE(saved.problem.joint_stiffness[0], 460.0);

    // Nobody to ask (no dialogs, no answer): it closes, and the autosave stays for the next
    // start; after Discard it goes.
    QString kept;
    {
      auto quiet = example2Window(4);
      QVERIFY(quiet);
      quiet->problemPanel()->jointTable()->item(0, ProblemPanel::kJointStiffness)->setText("470");
      kept = quiet->autosavePath();
      QVERIFY(!kept.isEmpty());
      QVERIFY(quiet->close());
    }
    QVERIFY(QFile::exists(kept));
    QFile::remove(kept);
    QFile::remove(QString(kept).replace(".json", ".lock"));
    QString discarded;
    {
      auto discarding = example2Window(4);
      QVERIFY(discarding);
      discarding->problemPanel()
          ->jointTable()
          ->item(0, ProblemPanel::kJointStiffness)
          ->setText("480");
      discarding->autosaveNow();
      discarded = discarding->autosavePath();
      QVERIFY(QFile::exists(discarded));
      discarding->setUnsavedChangesAnswer([] { return QMessageBox::Discard; });
      QVERIFY(discarding->close());
    }
    QVERIFY(!QFile::exists(discarded));
  }

  void pickingIsOneShotAndEscOrOpeningAFileEndsIt() {
    auto window = example2Window(4);
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    GraspView* view = window->view();
    QTest::qWait(50);
    const std::optional<QPoint> pixel = viewPixel(*view, visibleObjectPoint(*window));
    QVERIFY(pixel);
    const QPoint at = *pixel;
    panel->setPickRow(1);
    QCOMPARE(window->pickingRow(), 1);
    QCOMPARE(view->cursor().shape(), Qt::CrossCursor);
    const int edits = window->undoStack()->count();
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
    QCOMPARE(window->undoStack()->count(), edits + 1);
    QCOMPARE(window->pickingRow(), -1);  // one click, one region
    QVERIFY(view->cursor().shape() != Qt::CrossCursor);
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
    QCOMPARE(window->undoStack()->count(), edits + 1);  // a click is the view's again
    // Esc ends picking.
    panel->setPickRow(2);
    QAction* stop = menuAction(*window, "Stop picking");
    QVERIFY(stop);
    QCOMPARE(stop->shortcut(), QKeySequence(Qt::Key_Escape));
    QVERIFY(stop->isEnabled());
    stop->trigger();
    QCOMPARE(window->pickingRow(), -1);
    QVERIFY(!stop->isEnabled());
    // So does opening a file.
    panel->setPickRow(2);
    QVERIFY(window->openProblem(kExample2));
    QCOMPARE(window->pickingRow(), -1);
    QVERIFY(view->cursor().shape() != Qt::CrossCursor);
  }

  void spinBoxesTakeTheWheelOnlyWithFocus() {
    auto window = example2Window(4);
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    window->view()->setFocus();
    const int edits = window->undoStack()->count();
    for (QAbstractSpinBox* spin : std::initializer_list<QAbstractSpinBox*>{
             panel->pickRadiusSpin(), panel->startsSpin(), panel->seedSpin()}) {
      QVERIFY(!spin->hasFocus());
      const QString before = spin->text();
      const QPointF centre(spin->width() / 2.0, spin->height() / 2.0);
      QWheelEvent wheel(centre, spin->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton,
                        Qt::NoModifier, Qt::NoScrollPhase, false);
      QCoreApplication::sendEvent(spin, &wheel);
      QCOMPARE(spin->text(), before);
    }
    QCOMPARE(window->undoStack()->count(), edits);
  }

  void undoAfterARefusedCellTakesBackTheRefusedTextFirst() {
    auto window = example2Window(4);
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    QTableWidget* contacts = panel->contactTable();
    contacts->item(0, ProblemPanel::kFriction)->setText("0.3");
    QCOMPARE(window->session().problem.contacts[0].friction, 0.3);
    contacts->item(1, ProblemPanel::kFriction)->setText("abc");
    QVERIFY(panel->hasErrors());
    QVERIFY(window->undoAction()->isEnabled());
    window->undoAction()->trigger();
    QVERIFY(!panel->hasErrors());
    QCOMPARE(contacts->item(1, ProblemPanel::kFriction)->text(), QString("0.25"));
    QCOMPARE(contacts->item(0, ProblemPanel::kFriction)->text(), QString("0.3"));
    QCOMPARE(window->session().problem.contacts[0].friction, 0.3);
    window->undoAction()->trigger();  // now the valid edit
    QCOMPARE(contacts->item(0, ProblemPanel::kFriction)->text(), QString("0.25"));
    QCOMPARE(window->session().problem.contacts[0].friction, 0.25);
  }

  void countersComeFromOneSourceAndSayWhyTheListIsShort() {
    {
      MainWindow fresh;
      fresh.setDialogsEnabled(false);
      const int starts = fresh.problemPanel()->startsSpin()->value();
      QCOMPARE(fresh.progressBar()->maximum(), starts);
      QCOMPARE(fresh.progressBar()->format(), QString("0 / %1 starts").arg(starts));
      QCOMPARE(fresh.progressLabel()->text(), QString("Not solved yet"));
    }
    // A result keeps at most max_solutions grasps: the line says so.
    GraspProblem capped =
        readProblemFile(kExample2.toStdString(), plugin::defaultHandRegistry(), {dataDirs()});
    capped.solver.max_solutions = 1;
    capped.solver.starts = 6;
    capped.solver.threads = 2;
    capped.source_path.clear();
    QTemporaryDir dir;
    const QString path = dir.filePath("capped.json");
    writeTextFileAtomically(path, serializeProblem(capped, plugin::defaultHandRegistry()));
    MainWindow window;
    window.setDialogsEnabled(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY2(window.openProblem(path), qPrintable(window.statusBar()->currentMessage()));
    QCOMPARE(window.progressBar()->format(), QString("0 / 6 starts"));
    QVERIFY(solveAndWait(window));
    const SynthesisStats& st = window.session().result.stats;
    QVERIFY2(st.distinct > 1, "6 starts of example 2 find several distinct grasps");
    QCOMPARE(window.resultsPanel()->count(), 1);
    QCOMPARE(window.progressBar()->format(), QString("6 / 6 starts"));
    QCOMPARE(window.progressBar()->value(), 6);
    const QString line = window.progressLabel()->text();
    QVERIFY2(line.contains(QString("%1 of 6 starts feasible, %2 distinct, 1 listed")
                               .arg(st.feasible)
                               .arg(st.distinct)),
             qPrintable(line));
    QVERIFY2(line.contains("at most 1"), qPrintable(line));
    // Saved and reopened: the same counts, and where they came from.
    QVERIFY(window.saveSession(dir.filePath("capped.session.json")));
    QVERIFY(window.openSession(dir.filePath("capped.session.json")));
    QCOMPARE(window.progressBar()->format(), QString("6 / 6 starts"));
    QVERIFY(window.progressLabel()->text().contains("loaded from file"));
    QVERIFY(window.progressLabel()->text().contains(QString("%1 distinct").arg(st.distinct)));
  }

  void errorMessagesSayWhatKindOfFileAndWhere() {
    auto window = example2Window(4);
    QVERIFY(window);
    QTemporaryDir dir;
    QFile example(kExample2);
    QVERIFY(example.open(QIODevice::ReadOnly));
    const QByteArray text = example.readAll();
    QSignalSpy errors(window.get(), &MainWindow::errorReported);
    {
      QFile cut(dir.filePath("cut.json"));
      QVERIFY(cut.open(QIODevice::WriteOnly));
      cut.write(text.left(text.size() / 2));
    }
    QVERIFY(!window->openFile(dir.filePath("cut.json")));
    QCOMPARE(errors.count(), 1);
    const QString message = errors.at(0).at(0).toString();
    QVERIFY2(!message.contains("[json.exception"), qPrintable(message));
    QVERIFY2(
        message.contains("the problem file cut.json") && message.contains("not valid JSON at line"),
        qPrintable(message));
    QVERIFY2(message.size() < 300, qPrintable(message));
    qInfo("%s", qPrintable(message));
    // Random bytes named .stl.
    {
      QFile noise(dir.filePath("noise.stl"));
      QVERIFY(noise.open(QIODevice::WriteOnly));
      QByteArray bytes(4000, '\0');
      QRandomGenerator random(7);
      for (char& c : bytes) c = char(random.bounded(256));
      bytes[0] = 'x';  // never "solid"
      noise.write(bytes);
    }
    QVERIFY(window->openObject(dir.filePath("noise.stl"), "mm"));
    QVERIFY(errors.wait(30000));
    QVERIFY2(errors.last().at(0).toString().contains("not an STL file"),
             qPrintable(errors.last().at(0).toString()));
  }

  void exportPictureAtAChosenSizeWithASuggestedName() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    QCOMPARE(window->suggestedFileName("session"), QString("example2.session.json"));
    QCOMPARE(window->suggestedFileName("problem"), QString("example2.json"));
    QCOMPARE(window->suggestedFileName("solution"), QString("example2.solution.json"));
    QCOMPARE(window->suggestedFileName("picture"), QString("example2-grasp1.png"));
    QCOMPARE(parseImageSize("1920x1080"), std::optional<QSize>(QSize(1920, 1080)));
    QCOMPARE(parseImageSize(" 640 x 480 "), std::optional<QSize>(QSize(640, 480)));
    QVERIFY(!parseImageSize("abc"));
    QVERIFY(!parseImageSize("0x5"));
    QVERIFY(!parseImageSize("100000x100"));
    const QString out = QString(GUI_OUTPUT_DIR) + "/export-1000x500.png";
    QVERIFY(window->exportPng(out, QSize(1000, 500)));
    const QImage image(out);
    QCOMPARE(image.size(), QSize(1000, 500));
    // The hand is in it: green (grasping) pixels, not only the white background.
    int green = 0;
    for (int y = 0; y < image.height(); y += 2) {
      for (int x = 0; x < image.width(); x += 2) {
        const QColor c = image.pixelColor(x, y);
        green += c.green() > c.red() + 40 && c.green() > c.blue() + 40;
      }
    }
    QVERIFY2(green > 50, qPrintable(QString("%1 green samples").arg(green)));
    QVERIFY(window->exportPng(QString(GUI_OUTPUT_DIR) + "/export-view.png"));
    QCOMPARE(QImage(QString(GUI_OUTPUT_DIR) + "/export-view.png").size(),
             window->view()->size() * window->view()->devicePixelRatioF());
  }

  void fileNewAndGettingStarted() {
    auto window = example2Window(4);
    QVERIFY(window);
    window->problemPanel()->jointTable()->item(0, ProblemPanel::kJointStiffness)->setText("450");
    window->setUnsavedChangesAnswer([] { return QMessageBox::Discard; });
    QVERIFY(window->newSession());
    QVERIFY(!window->unsavedChanges());
    QCOMPARE(window->undoStack()->count(), 0);
    // Back to the hand's default problem (for the SAH, example 2 itself), as a new session.
    QVERIFY(window->sessionPath().isEmpty());
    QCOMPARE(window->session().problem.joint_stiffness(0), 400.0);
    QVERIFY(window->session().result.solutions.empty());
    QAction* help = menuAction(*window, "Getting started");
    QVERIFY(help);
    help->trigger();
    QMessageBox* box = window->findChild<QMessageBox*>("gettingStartedBox");
    QVERIFY(box);
    QVERIFY(box->text().contains("Solve"));
    QVERIFY(box->text().contains("workbench.md"));
    box->close();
  }

  void fieldsShowFourDigitsAndKeepTheExactValue() {
    auto window = example2Window(4);
    QVERIFY(window);
    QTableWidget* contacts = window->problemPanel()->contactTable();
    contacts->item(0, ProblemPanel::kWhole)->setCheckState(Qt::Unchecked);
    const double upper1 = window->session().problem.contacts[0].region.upper[1];
    contacts->item(0, ProblemPanel::kLower)->setText("0.123456789 0.5");
    QCOMPARE(window->session().problem.contacts[0].region.lower[0], 0.123456789);
    window->undoStack()->undo();
    window->undoStack()->redo();  // the table is filled again from the problem
    QCOMPARE(contacts->item(0, ProblemPanel::kLower)->text(), QString("0.1235 0.5"));
    QCOMPARE(contacts->item(0, ProblemPanel::kLower)->toolTip(), QString("0.123456789 0.5"));
    // Another cell's edit re-reads this one: the exact value stays, not the rounded text.
    contacts->item(1, ProblemPanel::kFriction)->setText("0.3");
    QCOMPARE(window->session().problem.contacts[1].friction, 0.3);
    QCOMPARE(window->session().problem.contacts[0].region.lower[0], 0.123456789);
    QCOMPARE(window->session().problem.contacts[0].region.upper[1], upper1);
  }

  void layoutFitsSmallScreensWithoutSidewaysScrolling() {
    auto window = example2Window(4);
    QVERIFY(window);
    auto* scroll = window->findChild<QScrollArea*>("problemScroll");
    QVERIFY(scroll);
    for (const QSize size : {QSize(1280, 800), QSize(1024, 700)}) {
      window->resize(size);
      QTest::qWait(100);
      QVERIFY2(!scroll->horizontalScrollBar()->isVisible(),
               qPrintable(QString("sideways scrolling at %1x%2: panel needs %3 px, has %4")
                              .arg(size.width())
                              .arg(size.height())
                              .arg(window->problemPanel()->minimumSizeHint().width())
                              .arg(scroll->viewport()->width())));
      QVERIFY(window->view()->width() >= 320);
    }
  }

  void anInfeasibleRunSaysWhyUnderTheBar() {
    MainWindow window;
    window.setDialogsEnabled(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Example 1 as printed asks for a minimum torque that no grasp of the ellipse meets.
    QVERIFY(window.openProblem(
        QStringLiteral(PREHENSILE_DATA_DIR "/resources/problems/example1_paper.json")));
    window.problemPanel()->startsSpin()->setValue(4);
    window.problemPanel()->threadsSpin()->setValue(2);
    QVERIFY(solveAndWait(window));
    QVERIFY(window.session().result.solutions.empty());
    const std::string& why = window.session().result.diagnosis.summary;
    QVERIFY(!why.empty());
    const QString line = window.progressLabel()->text();
    QVERIFY2(line.startsWith("None of 4 starts feasible"), qPrintable(line));
    QVERIFY2(line.contains(QString::fromStdString(why)), qPrintable(line));
  }

  void choosingAHandStartsFromItsDefaultProblem() {
    auto shown = windowWithHand("planar_two_finger");
    QVERIFY(shown);
    MainWindow& window = *shown;
    // The sidecar's default_problem: Example 1 with the minimum torque that solves (0.5).
    const GraspProblem& p = window.session().problem;
    QCOMPARE(QString::fromStdString(p.hand->name), QString("planar_two_finger"));
    QCOMPARE(QString::fromStdString(p.object->type()), QString("ellipse"));
    QVERIFY(std::abs(p.torque_min(0) - 0.5) < 1e-12);
    window.problemPanel()->startsSpin()->setValue(4);
    window.problemPanel()->threadsSpin()->setValue(2);
    QVERIFY(solveAndWait(window));
    QVERIFY(!window.session().result.solutions.empty());
  }

  void graspDetailsShowTheSynergyCoordinates() {
    GraspProblem problem = readProblemFile(
        std::filesystem::path(PREHENSILE_DATA_DIR) / "resources/problems/example2.json",
        plugin::defaultHandRegistry(), {dataDirs()});
    problem.synergies = problem.hand->synergies.first(2);
    const int m = problem.hand->dofCount();
    GraspSolution s;
    s.q_touching = s.q_grasping = s.torques = Eigen::VectorXd::Zero(m);
    s.synergy_z = Eigen::Vector2d(0.5, -0.25);
    s.q_reference = problem.synergies.reference(s.synergy_z);
    const QString html = graspDetailsHtml(problem, s);
    QVERIFY2(html.contains("q reference = mean + S z"), qPrintable(html));
    QVERIFY2(html.contains(QString::fromStdString(problem.synergies.names[1])), qPrintable(html));
    QVERIFY2(html.contains("z = 0.5") && html.contains("z = -0.25"), qPrintable(html));
    // Without synergies the line is not there.
    problem.synergies = SynergyBasis{};
    s.synergy_z.resize(0);
    QVERIFY(!graspDetailsHtml(problem, s).contains("mean + S z"));
  }

  void theGraspIsFramedWholeAndBesideTheLegend() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    // A narrow view: framed on the whole picture, the grasp would reach under the legend.
    window->resize(900, 860);
    QTest::qWait(100);
    GraspView* view = window->view();
    view->fitToScene();
    QWidget* legend = nullptr;
    for (QWidget* child : view->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly))
      legend = child->isVisible() ? child : legend;
    QVERIFY(legend);
    const QRect covered = legend->geometry();
    int inside = 0, under_legend = 0, points = 0;
    for (const Eigen::Vector3d& p : render::framingPoints(view->scene())) {
      const auto pixel = render::projectToPixel(view->camera(), view->width(), view->height(), p);
      QVERIFY(pixel);
      ++points;
      inside += pixel->x() >= 0 && pixel->x() < view->width() && pixel->y() >= 0 &&
                pixel->y() < view->height();
      under_legend += covered.contains(QPoint(int(pixel->x()), int(pixel->y())));
    }
    QVERIFY(points > 100);
    QCOMPARE(inside, points);   // the whole hand and object in the picture
    QCOMPARE(under_legend, 0);  // none of it under the legend
  }

  // The grasp view (the default) is chosen to show every contact: each contact marker
  // projects into the view and the ray from it to the eye passes neither the palm nor the
  // object, and the whole scene is in the picture.
  void theGraspViewShowsEveryContact() {
    auto window = example2Window(4);
    QVERIFY(window);
    QVERIFY(solveAndWait(*window));
    GraspView* view = window->view();
    view->setViewPreset(render::ViewPreset::kGrasp);
    QVERIFY(view->followsGrasp());
    const render::Scene& scene = view->scene();
    QVERIFY(scene.camera.grasp_forward.has_value());
    const render::Camera camera = view->camera();
    const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
    QVERIFY(forward.isApprox(scene.camera.grasp_forward->normalized(), 1e-9));
    const render::TriangleTree occluders =
        render::TriangleTree::fromInstances(scene, render::graspOccluders(scene));
    QVERIFY(occluders.triangleCount() > 1000);
    QVERIFY(scene.points.size() >= 3);
    for (const render::PointMarker& contact : scene.points) {
      const auto pixel = viewPixel(*view, contact.position);
      QVERIFY(pixel);
      QVERIFY2(view->rect().contains(*pixel), "a contact outside the view");
      const Eigen::Vector3d to_eye = camera.eye - contact.position;
      const render::Ray ray{contact.position + contact.radius * to_eye.normalized(),
                            to_eye.normalized()};
      QVERIFY2(!occluders.firstHit(ray, to_eye.norm()), "a contact hidden by the palm or object");
    }
    for (const Eigen::Vector3d& p : render::framingPoints(scene)) {
      const auto pixel = viewPixel(*view, p);
      QVERIFY(pixel);
      QVERIFY(QRect(-1, -1, view->width() + 2, view->height() + 2).contains(*pixel));
    }
  }

  void siteContactsOfALoadedProblemShowAndSolvingKeepsThem() {
    MainWindow window;
    window.setDialogsEnabled(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openProblem(kPowerGrasp));
    ProblemPanel* panel = window.problemPanel();
    const HandModel& hand = *window.session().problem.hand;
    QTableWidget* table = panel->contactTable();
    QCOMPARE(table->rowCount(), hand.fingerCount() + int(hand.sites.size()));
    const GraspProblem loaded = window.session().problem;
    for (const std::string name : {"palm", "index_proximal", "middle_proximal"}) {
      const int row = panel->siteRow(hand.findSite(name));
      QCOMPARE(table->item(row, ProblemPanel::kUse)->text(), QString::fromStdString(name));
      QCOMPARE(table->item(row, ProblemPanel::kUse)->checkState(), Qt::Checked);
      const auto* model = qobject_cast<QComboBox*>(table->cellWidget(row, ProblemPanel::kModel));
      QCOMPARE(model->currentText(), QString("PCWF"));
      QCOMPARE(table->item(row, ProblemPanel::kAlign)->checkState(), Qt::Checked);
    }
    QCOMPARE(table->item(panel->siteRow(hand.findSite("palm")), ProblemPanel::kLower)->text(),
             QString("2.6 -40"));
    QCOMPARE(table->item(panel->siteRow(hand.findSite("thumb_middle")), ProblemPanel::kUse)
                 ->checkState(),
             Qt::Unchecked);
    // An edit of a fingertip row keeps the sites, in their places.
    table->item(hand.findFinger("thumb"), ProblemPanel::kFriction)->setText("0.6");
    const GraspProblem& edited = window.session().problem;
    QCOMPARE(edited.contacts.size(), loaded.contacts.size());
    for (std::size_t c = 0; c < loaded.contacts.size(); ++c) {
      QCOMPARE(edited.contacts[c].site, loaded.contacts[c].site);
      QCOMPARE(edited.contacts[c].finger, loaded.contacts[c].finger);
      QVERIFY(edited.contacts[c].region.lower == loaded.contacts[c].region.lower);
    }
    window.undoStack()->undo();
    QCOMPARE(problemText({window.session().problem, {}, false, -1}),
             problemText({loaded, {}, false, -1}));
    panel->startsSpin()->setValue(2);
    panel->threadsSpin()->setValue(2);
    QVERIFY(solveAndWait(window, 300000));
    QVERIFY(!window.resultsStale());
    QVERIFY(siteContact(window.session().problem, "palm"));
    QVERIFY(siteContact(window.session().problem, "index_proximal"));
    const auto listed = listedSolutions(window.session().result);
    QVERIFY(!listed.empty());
    int at_sites = 0;
    for (const SolvedContact& c : listed.front()->contacts) at_sites += c.site >= 0;
    QCOMPARE(at_sites, 3);
  }

  void clickingALinkThenTheObjectPlacesItsSitesRegion() {
    auto window = example2Window(4);
    QVERIFY(window);
    const HandModel& hand = *window->session().problem.hand;
    ProblemPanel* panel = window->problemPanel();
    GraspView* view = window->view();
    QTest::qWait(50);  // the view's first frame sets its camera
    const int site = hand.findSite("index_proximal");
    QVERIFY(site >= 0);
    QVERIFY(!siteContact(window->session().problem, "index_proximal"));
    // A link without a site says so and chooses nothing.
    const auto tip = linkPixel(*view, hand.fingers[hand.findFinger("index")].tip_link);
    QVERIFY(tip);
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, *tip);
    QCOMPARE(window->pickingRow(), -1);
    QVERIFY2(window->statusBar()->currentMessage().contains("has no contact site"),
             qPrintable(window->statusBar()->currentMessage()));
    // The site's link: its row is chosen for the next click.
    const auto link = linkPixel(*view, hand.sites[site].link);
    QVERIFY(link);
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, *link);
    QCOMPARE(window->pickingRow(), panel->siteRow(site));
    QVERIFY(window->logPanel()->toPlainText().contains("index_proximal"));
    const int edits = window->undoStack()->count();
    const Eigen::Vector3d target = visibleObjectPoint(*window);
    const auto pixel = viewPixel(*view, target);
    QVERIFY(pixel);
    panel->setPickRadius(8.0);
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, *pixel);
    QCOMPARE(window->pickingRow(), -1);
    QCOMPARE(window->undoStack()->count(), edits + 1);
    const ContactSpec* c = siteContact(window->session().problem, "index_proximal");
    QVERIFY2(c, qPrintable(window->statusBar()->currentMessage()));
    QCOMPARE(c->finger, hand.findFinger("index"));
    QVERIFY(!isWholePatch(*window->session().problem.object, c->patch, c->region));
    const SurfacePoint mid = window->session().problem.object->evaluate(
        c->patch, 0.5 * (c->region.lower + c->region.upper));
    QVERIFY((mid.p - target).norm() < 3.0);
    QCOMPARE(panel->contactTable()->item(panel->siteRow(site), ProblemPanel::kUse)->checkState(),
             Qt::Checked);
    // The problem file names the site; reopened, the contact is there again.
    QTemporaryDir dir;
    const QString path = dir.filePath("sites.json");
    QVERIFY(window->saveProblem(path));
    const auto json = nlohmann::json::parse(readTextFile(path.toStdString()));
    bool named = false;
    for (const auto& contact : json["contacts"])
      named = named || contact.value("site", "") == "index_proximal";
    QVERIFY2(named, json["contacts"].dump().c_str());
    const QString session_path = dir.filePath("sites.prehensile.json");
    QVERIFY(window->saveSession(session_path));
    const GraspProblem before = window->session().problem;
    window->undoStack()->undo();
    QVERIFY(!siteContact(window->session().problem, "index_proximal"));
    QVERIFY(window->openSession(session_path));
    QCOMPARE(problemText({window->session().problem, {}, false, -1}),
             problemText({before, {}, false, -1}));
    // Ticking another site's row uses it with its whole patch.
    const int middle = hand.findSite("middle_middle");
    panel->contactTable()
        ->item(panel->siteRow(middle), ProblemPanel::kUse)
        ->setCheckState(Qt::Checked);
    const ContactSpec* ticked = siteContact(window->session().problem, "middle_middle");
    QVERIFY2(ticked, qPrintable(panel->errorText()));
    QVERIFY(ticked->align_normal);
    QCOMPARE(window->session().problem.contacts.back().site, middle);
  }

  void aPalmSiteRefusesSF() {
    auto window = example2Window(4);
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    const HandModel& hand = *window->session().problem.hand;
    const int row = panel->siteRow(hand.findSite("palm"));
    auto* model =
        qobject_cast<QComboBox*>(panel->contactTable()->cellWidget(row, ProblemPanel::kModel));
    QVERIFY(model);
    const int sf = model->findText("SF");
    QVERIFY(sf >= 0);
    // Not offered in the list...
    QVERIFY(!(model->model()->flags(model->model()->index(sf, 0)) & Qt::ItemIsEnabled));
    const auto* fingertip =
        qobject_cast<QComboBox*>(panel->contactTable()->cellWidget(0, ProblemPanel::kModel));
    QVERIFY(fingertip->model()->flags(fingertip->model()->index(fingertip->findText("SF"), 0)) &
            Qt::ItemIsEnabled);
    // ... and refused, readably, when it is chosen anyway.
    panel->contactTable()->item(row, ProblemPanel::kUse)->setCheckState(Qt::Checked);
    QVERIFY(siteContact(window->session().problem, "palm"));
    const int edits = window->undoStack()->count();
    model->setCurrentIndex(sf);
    QVERIFY(panel->hasErrors());
    QVERIFY2(panel->errorText().contains("palm: a palm site takes PC or PCWF only"),
             qPrintable(panel->errorText()));
    QCOMPARE(window->undoStack()->count(), edits);
    QVERIFY(siteContact(window->session().problem, "palm")->model != ContactModel::kSF);
    QVERIFY(!window->solveButton()->isEnabled());
    model->setCurrentText("PC");
    QVERIFY(!panel->hasErrors());
    QVERIFY(siteContact(window->session().problem, "palm")->model == ContactModel::kPC);
  }

  void aHandWithoutSitesOrSynergiesSaysSo() {
    auto shown = windowWithHand("allegro_class");
    QVERIFY(shown);
    MainWindow& window = *shown;
    const HandModel& hand = *window.session().problem.hand;
    QVERIFY(hand.sites.empty() && hand.synergies.empty());
    ProblemPanel* panel = window.problemPanel();
    QCOMPARE(panel->contactTable()->rowCount(), hand.fingerCount());
    auto* note = panel->findChild<QLabel*>("siteNote");
    QVERIFY(note && note->text().contains("names no contact sites"));
    QVERIFY(!panel->synergyCombo()->isEnabled());
    QVERIFY(panel->synergyCombo()->toolTip().contains("ships no synergy basis"));
    QCOMPARE(panel->synergyCombo()->currentText(), QString("free"));
  }

  void twoSynergiesGiveGraspsWithTwoCoordinates() {
    auto window = example2Window(4);
    QVERIFY(window);
    ProblemPanel* panel = window->problemPanel();
    QComboBox* synergies = panel->synergyCombo();
    const HandModel& hand = *window->session().problem.hand;
    QVERIFY(synergies->isEnabled());
    QCOMPARE(synergies->count(), 1 + hand.synergies.count());
    QVERIFY(window->session().problem.synergies.empty());
    QVERIFY(solveAndWait(*window));
    const int edits = window->undoStack()->count();
    synergies->setCurrentIndex(synergies->findData(2));
    QCOMPARE(synergies->currentText(), QString("on 2 synergies"));
    QCOMPARE(window->session().problem.synergies.count(), 2);
    QVERIFY(window->session().problem.synergies.names == hand.synergies.first(2).names);
    QCOMPARE(window->undoStack()->count(), edits + 1);
    QVERIFY(window->resultsStale());
    QVERIFY(solveAndWait(*window));
    QVERIFY(!window->resultsStale());
    const SynthesisResult& result = window->session().result;
    QVERIFY(!result.solutions.empty() || result.has_best_infeasible);
    for (const GraspSolution& s : result.solutions) QCOMPARE(int(s.synergy_z.size()), 2);
    if (result.has_best_infeasible) QCOMPARE(int(result.best_infeasible.synergy_z.size()), 2);
    // The view's legend shows the shown grasp's coordinates as bars, too.
    QCOMPARE(window->view()->scene().legend_bars.size(), std::size_t(2));
    window->grab().toImage().save(QString(GUI_OUTPUT_DIR) + "/synergies.png");  // to look at
    // Saved and reopened, the session keeps the choice; undo frees the hand again.
    QTemporaryDir dir;
    const QString path = dir.filePath("synergies.prehensile.json");
    QVERIFY(window->saveSession(path));
    QVERIFY(window->openSession(path));
    QCOMPARE(window->session().problem.synergies.count(), 2);
    QCOMPARE(synergies->currentText(), QString("on 2 synergies"));
    QVERIFY(window->openProblem(kExample2));
    synergies->setCurrentIndex(synergies->findData(2));
    window->undoStack()->undo();
    QVERIFY(window->session().problem.synergies.empty());
    QCOMPARE(synergies->currentText(), QString("free"));
  }

  void screenshotAfterASolveMatchesTheGolden() {
    auto window = example2Window(4);
    QVERIFY(window);
    window->resize(1280, 860);
    QVERIFY(solveAndWait(*window));
    // The quality columns fill in from a worker thread: wait for them.
    QSignalSpy computed(window->resultsPanel(), &ResultsPanel::qualitiesComputed);
    QVERIFY(!window->resultsPanel()->qualityPending() || computed.wait(120000));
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
#ifdef PREHENSILE_SANITIZED_BUILD
    // The solve, the drawing and the grab ran under the sanitizer; the picture is the release
    // build's to compare (see tests/gui/CMakeLists.txt).
    QSKIP("sanitizer build: its -O1 solve may list other grasps than the golden's");
#endif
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

 private:
  QTemporaryDir autosave_dir_;
};

QTEST_MAIN(GuiTests)
#include "gui_tests.moc"
