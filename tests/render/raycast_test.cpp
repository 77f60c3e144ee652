// Ray tests: the triangle tree finds what brute force finds, on a triangle soup and on scene
// instances placed in the world. (The pixel ray and hits on objects: tests/gui, picking.)
#include <gtest/gtest.h>

#include <random>

#include "prehensile/render/primitives.hpp"
#include "prehensile/render/raycast.hpp"

namespace prehensile::render {
namespace {

TEST(TriangleTree, FindsTheSameFirstHitAsBruteForce) {
  // A sphere and a box, as one triangle soup.
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  const auto append = [&](const Mesh& mesh, const Eigen::Vector3d& at) {
    const int offset = static_cast<int>(vertices.size());
    for (const auto& p : mesh.positions) vertices.push_back(p.cast<double>() + at);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      triangles.emplace_back(offset + int(mesh.indices[t]), offset + int(mesh.indices[t + 1]),
                             offset + int(mesh.indices[t + 2]));
    }
  };
  append(makeSphere(1.0, 24), Eigen::Vector3d::Zero());
  append(makeBox({0.5, 2.0, 0.3}), Eigen::Vector3d(1.5, 0.2, -0.4));
  const TriangleTree tree(vertices, triangles);
  EXPECT_EQ(tree.triangleCount(), triangles.size());
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    Ray ray;
    ray.origin = Eigen::Vector3d(uniform(random), uniform(random), uniform(random)) * 4.0;
    const Eigen::Vector3d aim = Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    ray.direction = (aim - ray.origin).normalized();
    const auto brute = intersectTriangles(ray, vertices, triangles);
    const auto fast = tree.firstHit(ray);
    ASSERT_EQ(brute.has_value(), fast.has_value()) << "ray " << i;
    if (!brute) {
      EXPECT_FALSE(tree.anyHit(ray)) << "ray " << i;
      continue;
    }
    ++hits;
    EXPECT_NEAR(brute->t, fast->t, 1e-9) << "ray " << i;
    EXPECT_TRUE(tree.anyHit(ray)) << "ray " << i;
    // Closer than the first hit: nothing.
    EXPECT_FALSE(tree.firstHit(ray, 0.999 * brute->t).has_value()) << "ray " << i;
    EXPECT_FALSE(tree.anyHit(ray, 0.999 * brute->t)) << "ray " << i;
  }
  EXPECT_GT(hits, 100);
}

TEST(TriangleTree, TakesInstancesWhereTheyArePlaced) {
  Scene scene;
  MeshInstance box;
  box.mesh = scene.addMesh(makeBox(Eigen::Vector3d::Ones()));
  box.X_WM = Eigen::Translation3d(0, 5, 0) * Eigen::Scaling(2.0);
  scene.instances.push_back(box);
  const TriangleTree tree = TriangleTree::fromInstances(scene, {0, 7});  // 7: skipped
  EXPECT_EQ(tree.triangleCount(), 12u);
  const auto hit = tree.firstHit(Ray{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY()});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 4.0, 1e-9);  // the scaled box's near face, y = 5 - 1
}

}  // namespace
}  // namespace prehensile::render
