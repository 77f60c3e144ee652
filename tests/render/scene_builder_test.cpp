#include "prehensile/render/scene_builder.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "grasp_scenes.hpp"
#include "prehensile/core/object/parametric_surface.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "render_test_support.hpp"

namespace prehensile::render {
namespace {

using test::loadShippedHand;

int countGroup(const Scene& scene, const std::string& group) {
  return static_cast<int>(std::count_if(scene.instances.begin(), scene.instances.end(),
                                        [&](const MeshInstance& i) { return i.group == group; }));
}

TEST(ConfigurationNames, ParseAndList) {
  EXPECT_EQ(parseHandConfiguration("grasping"), HandConfiguration::kGrasping);
  try {
    parseHandConfiguration("holding");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("touching, grasping, reference"), std::string::npos);
  }
}

TEST(GraspScene, HasEveryPartAndThePalmOnce) {
  const HandModel hand = loadShippedHand("planar_two_finger");
  GraspSolution solution = test::planarSolution(hand);
  test::addTipContacts(hand, solution, 1.0);
  const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {0.8, 0.7}}});
  const Scene scene = buildGraspScene(hand, ellipse.get(), solution, {0.5, 0.5});
  // Palm + 4 phalanges for touching; the palm does not move, so grasping and reference
  // add only their 4 phalanges.
  EXPECT_EQ(countGroup(scene, "touching"), 5);
  EXPECT_EQ(countGroup(scene, "grasping"), 4);
  EXPECT_EQ(countGroup(scene, "reference"), 4);
  EXPECT_EQ(countGroup(scene, "object"), 1);
  EXPECT_EQ(countGroup(scene, "cone"), 2);
  EXPECT_EQ(scene.points.size(), 2u);
  EXPECT_EQ(scene.arrows.size(), 2u + 2u + 3u);  // normals, forces, palm axes
  ASSERT_EQ(scene.lines.size(), 1u);
  EXPECT_FALSE(scene.lines[0].affects_framing);
  ASSERT_GE(scene.legend.size(), 3u);
  EXPECT_EQ(scene.legend[0].label, "touching");
  EXPECT_EQ(scene.legend[1].label, "grasping");
  EXPECT_EQ(scene.legend[2].label, "reference");
  // The largest force arrow has the default length, 0.7 x the bounding radius.
  double longest = 0.0;
  for (const auto& a : scene.arrows) longest = std::max(longest, (a.to - a.from).norm());
  EXPECT_GE(longest + 1e-12, 0.7 * ellipse->boundingRadius());
}

TEST(GraspScene, GraspViewHasThePalmBehindTheContacts) {
  const HandModel hand = loadShippedHand("schunk_sah");
  GraspSolution solution = test::sahSolution(hand);
  test::addTipContacts(hand, solution, 1.0);
  const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {60.0, 40.0, 20.0}}});
  Scene scene = buildGraspScene(hand, ellipsoid.get(), solution, {0.25, 0.25, 0.25});
  ASSERT_TRUE(scene.camera.grasp_forward.has_value());
  scene.camera.preset = ViewPreset::kGrasp;
  const Camera camera = sceneCamera(scene, 640, 480);
  const Eigen::Vector3d f = (camera.target - camera.eye).normalized();
  EXPECT_TRUE(f.isApprox(scene.camera.grasp_forward->normalized(), 1e-9));
  // The palm box's centre is farther from the eye than every contact.
  Eigen::Vector3d palm = Eigen::Vector3d::Zero();
  for (const LinkShape& s : hand.links[0].visuals) palm += s.X_LS.translation();
  palm = solution.X_WP * Eigen::Vector3d(palm / double(hand.links[0].visuals.size()));
  for (const SolvedContact& c : solution.contacts)
    EXPECT_GT(f.dot(palm - camera.eye), f.dot(c.point - camera.eye));

  // A planar hand is seen in its plane, from above.
  const HandModel planar = loadShippedHand("planar_two_finger");
  GraspSolution planar_solution = test::planarSolution(planar);
  const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {0.8, 0.7}}});
  const Scene top = buildGraspScene(planar, ellipse.get(), planar_solution, {0.5, 0.5});
  ASSERT_TRUE(top.camera.grasp_forward.has_value());
  EXPECT_TRUE(top.camera.grasp_forward->isApprox(-Eigen::Vector3d::UnitZ()));
}

TEST(GraspScene, OptionsRemoveParts) {
  const HandModel hand = loadShippedHand("planar_two_finger");
  GraspSolution solution = test::planarSolution(hand);
  test::addTipContacts(hand, solution, 1.0);
  GraspSceneOptions options;
  options.configurations = {HandConfiguration::kReference};
  options.show_cones = false;
  options.show_forces = false;
  options.show_grid = false;
  options.show_legend = false;
  const Scene scene = buildGraspScene(hand, nullptr, solution, {0.5, 0.5}, options);
  EXPECT_EQ(countGroup(scene, "touching"), 0);
  EXPECT_EQ(countGroup(scene, "reference"), 5);
  EXPECT_EQ(countGroup(scene, "cone"), 0);
  EXPECT_TRUE(scene.lines.empty());
  EXPECT_TRUE(scene.legend.empty());
  EXPECT_EQ(scene.arrows.size(), 2u + 3u);  // normals and palm axes only
}

TEST(GraspScene, RejectsWrongJointVector) {
  const HandModel hand = loadShippedHand("planar_two_finger");
  GraspSolution solution = test::planarSolution(hand);
  solution.q_grasping = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(buildGraspScene(hand, nullptr, solution, {}), std::invalid_argument);
}

TEST(GraspScene, FingertipsLandOnTheirConfigurationColour) {
  const HandModel hand = loadShippedHand("planar_two_finger");
  const GraspSolution solution = test::planarSolution(hand);
  GraspSceneOptions options;
  options.configurations = {HandConfiguration::kTouching, HandConfiguration::kGrasping};
  options.configuration_alpha = {1.0f, 1.0f, 1.0f};
  options.show_grid = false;
  options.show_legend = false;
  options.show_palm_axes = false;
  options.camera.preset = ViewPreset::kTop;
  const Scene scene = buildGraspScene(hand, nullptr, solution, {}, options);
  const int w = 480, h = 360;
  const Image image = test::sharedRenderer().render(scene, w, h);
  const Camera camera = sceneCamera(scene, w, h);

  for (const auto& [q, green] :
       {std::pair{solution.q_touching, false}, std::pair{solution.q_grasping, true}}) {
    HandState state(hand);
    forwardKinematics(hand, q, state);
    for (const Finger& finger : hand.fingers) {
      // The contact point sits on the tip's end cap; a point just inside it projects onto the
      // tip rather than onto its silhouette.
      const Eigen::Vector3d p_T = finger.contact.p_T - 0.03 * finger.contact.n_T;
      const Eigen::Vector3d p_W = solution.X_WP * state.X_PL[finger.tip_link] * p_T;
      const auto px = projectToPixel(camera, w, h, p_W);
      ASSERT_TRUE(px.has_value());
      ASSERT_TRUE(px->x() >= 0 && px->x() < w && px->y() >= 0 && px->y() < h);
      const std::uint8_t* p = image.pixel(static_cast<int>(px->x()), static_cast<int>(px->y()));
      SCOPED_TRACE(finger.name + (green ? " grasping" : " touching") + " at " +
                   std::to_string(px->x()) + ", " + std::to_string(px->y()));
      if (green) {
        EXPECT_GT(p[1], p[0] + 40);
        EXPECT_GT(p[1], p[2] + 40);
      } else {
        EXPECT_LT(std::max({p[0], p[1], p[2]}), 110);
      }
    }
  }
}

// A narrow contact region is drawn on the object in its finger's colour: its vertices lie on
// the surface (lifted by the stated offset), and the region's centre, seen from the camera,
// shows the region colour.
TEST(GraspScene, ContactRegionsAreDrawnOnTheObject) {
  const HandModel hand = loadShippedHand("schunk_sah");
  GraspProblem problem;
  problem.hand = std::make_shared<const HandModel>(hand);
  problem.object = makeParametricSurface("ellipsoid", {{"semi_axes", {60.0, 40.0, 20.0}}});
  ContactSpec contact;
  contact.finger = 0;
  contact.region = problem.object->domain(0);
  problem.contacts.push_back(contact);  // whole surface: not drawn
  // The top of the ellipsoid (g2 near 0, normal +z), seen by the top view.
  contact.finger = 1;
  contact.region.lower = Eigen::Vector2d(0.0, 0.05);
  contact.region.upper = Eigen::Vector2d(2 * M_PI, 0.6);
  problem.contacts.push_back(contact);
  GraspSceneOptions options;
  options.configurations = {};
  options.show_grid = false;
  options.show_legend = false;
  options.show_palm_axes = false;
  options.show_contacts = false;
  options.show_forces = false;
  options.show_cones = false;
  options.camera.preset = ViewPreset::kTop;
  const Scene scene = buildGraspScene(problem, test::sahSolution(hand), options);
  int regions = 0;
  for (const MeshInstance& instance : scene.instances) {
    if (instance.group.rfind("region", 0) != 0) continue;
    ++regions;
    EXPECT_EQ(instance.group, "region index");
    for (const Eigen::Vector3f& v : scene.meshes[instance.mesh].positions)
      EXPECT_NEAR(problem.object->insideOutside(v.cast<double>()).value, 0.006 * 60.0, 0.25);
  }
  EXPECT_EQ(regions, 1);

  const int w = 320, h = 240;
  const Image image = test::sharedRenderer().render(scene, w, h);
  // A point inside the ring g2 in [0.05, 0.6]: g1 = 0, g2 = 0.3.
  const Eigen::Vector3d inside(60.0 * std::sin(0.3), 0.0, 20.0 * std::cos(0.3));
  const auto px = projectToPixel(sceneCamera(scene, w, h), w, h, inside);
  ASSERT_TRUE(px.has_value());
  const std::uint8_t* p = image.pixel(static_cast<int>(px->x()), static_cast<int>(px->y()));
  const Color c = regionColor(1);  // teal: green and blue well above red
  ASSERT_GT(c.g, c.r);
  EXPECT_GT(p[1], p[0] + 30);
  EXPECT_GT(p[2], p[0] + 30);
}

// Example 2 of the paper: SAH (three fingers) and an ellipsoid, three configurations.
TEST(GraspScene, SahEllipsoidSceneRendersDeterministically) {
  const HandModel hand = loadShippedHand("schunk_sah");
  const GraspSolution solution = test::sahSolution(hand);
  const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {60.0, 40.0, 20.0}}});
  const auto t0 = std::chrono::steady_clock::now();
  const Scene scene = buildGraspScene(hand, ellipsoid.get(), solution, {0.25, 0.25, 0.25});
  const auto t1 = std::chrono::steady_clock::now();
  auto renderer = makeOsMesaRenderer();
  const auto t2 = std::chrono::steady_clock::now();
  const Image first = renderer->render(scene, 1280, 960);
  const auto t3 = std::chrono::steady_clock::now();
  const Image second = renderer->render(scene, 1280, 960);
  const auto t4 = std::chrono::steady_clock::now();
  EXPECT_TRUE(first == second);
  const auto ms = [](auto a, auto b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::size_t triangles = 0;
  for (const auto& instance : scene.instances) {
    triangles += scene.meshes[instance.mesh].triangleCount();
  }
  std::cout << "SAH + ellipsoid, 1280x960, " << triangles << " triangles: scene " << ms(t0, t1)
            << " ms, context " << ms(t1, t2) << " ms, first render " << ms(t2, t3)
            << " ms, second render " << ms(t3, t4) << " ms (" << renderer->description() << ")\n";
  RecordProperty("warm_render_ms", std::to_string(ms(t3, t4)));
  const auto out = std::filesystem::path(PREHENSILE_RENDER_TEST_OUTPUT);
  std::filesystem::create_directories(out);
  writePng(first, out / "sah_ellipsoid_1280x960.png");
}

}  // namespace
}  // namespace prehensile::render

namespace prehensile::render {
namespace {

// A hand made of meshes is drawn from its files: every shape of the metres-and-meshes test
// hand becomes an instance, none is skipped, and the instances span the hand.
TEST(GraspScene, MeshLinksAreDrawnFromTheirFiles) {
  const HandModel hand = loadHand(std::filesystem::path(PREHENSILE_DATA_DIR) /
                                  "tests/data/hands/sah_metres_meshes/sah_metres_meshes.hand.json");
  Scene scene;
  const Eigen::VectorXd q =
      Eigen::VectorXd::Zero(hand.dofCount()).cwiseMax(hand.dof_lower).cwiseMin(hand.dof_upper);
  EXPECT_EQ(addHand(scene, hand, Eigen::Isometry3d::Identity(), q, {0, 0, 0, 1}, "hand"), 0);
  std::size_t shapes = 0;
  for (const Link& l : hand.links)
    shapes += l.visuals.empty() ? l.collisions.size() : l.visuals.size();
  EXPECT_EQ(scene.instances.size(), shapes);
  Eigen::AlignedBox3d box;
  for (const MeshInstance& i : scene.instances)
    for (const Eigen::Vector3f& p : scene.meshes[static_cast<std::size_t>(i.mesh)].positions)
      box.extend(i.X_WM * p.cast<double>());
  // The SAH is about 0.3 m across: drawn in metres, not skipped nor in millimetres.
  EXPECT_GT(box.diagonal().norm(), 0.15);
  EXPECT_LT(box.diagonal().norm(), 0.6);
}

}  // namespace
}  // namespace prehensile::render
