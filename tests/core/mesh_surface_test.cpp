// Mesh objects: signed distance, chart derivatives, region errors, contact checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/object/mesh_distance_grid.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;

/// Latitude-longitude ellipsoid mesh (welded).
Mesh ellipsoidMesh(const Eigen::Vector3d& axes, int nu, int nv) {
  Mesh m;
  m.vertices.push_back({0, 0, axes.z()});
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double t = 2 * std::numbers::pi * i / nu, s = std::numbers::pi * j / nv;
      m.vertices.push_back({axes.x() * std::cos(t) * std::sin(s),
                            axes.y() * std::sin(t) * std::sin(s), axes.z() * std::cos(s)});
    }
  m.vertices.push_back({0, 0, -axes.z()});
  const int last = static_cast<int>(m.vertices.size()) - 1;
  auto idx = [&](int i, int j) { return 1 + (j - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i) m.triangles.push_back({0, idx(i, 1), idx(i + 1, 1)});
  for (int j = 1; j < nv - 1; ++j)
    for (int i = 0; i < nu; ++i) {
      m.triangles.push_back({idx(i, j), idx(i, j + 1), idx(i + 1, j + 1)});
      m.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i + 1, j)});
    }
  for (int i = 0; i < nu; ++i) m.triangles.push_back({last, idx(i + 1, nv - 1), idx(i, nv - 1)});
  repairMesh(m, 0.0);
  return m;
}

TEST(MeshDistance, MatchesSphereSignedDistance) {
  const double R = 40.0;
  const MeshDistanceField field(ellipsoidMesh({R, R, R}, 256, 128));
  ASSERT_TRUE(field.stats().watertight);
  const double sagitta = R * (1 - std::cos(std::numbers::pi / 128));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-70.0, 70.0);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    const InsideOutside io = field.signedDistance(x);
    const double exact = x.norm() - R;
    EXPECT_NEAR(io.value, exact, sagitta + 1e-9) << x.transpose();
    if (std::abs(exact) > 1.0) {
      EXPECT_GT(io.gradient.dot(x.normalized()), 0.999) << x.transpose();
    }
  }
}

TEST(MeshDistanceGrid, ExactNearTheThresholdAndAboveItElsewhere) {
  // Random points from inside to far beyond the grid: wherever the signed distance may be at
  // or below the threshold the query is the exact one, elsewhere it is above the threshold and
  // within the interpolation's bound of the exact value.
  const MeshDistanceField field(ellipsoidMesh({50, 40, 30}, 96, 48));
  const double h = 4.0;
  const MeshDistanceGrid& grid = field.grid(h, 12.0);
  EXPECT_EQ(&grid, &field.grid(h, 12.0)) << "one grid per spacing and padding";
  EXPECT_DOUBLE_EQ(grid.spacing(), h);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-110.0, 110.0);
  int shortcut = 0, total = 0;
  for (int k = 0; k < 6000; ++k) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    const InsideOutside exact = field.signedDistance(x);
    for (const double threshold : {0.0, 8.0, 20.0}) {
      const InsideOutside io = grid.query(x, threshold);
      ++total;
      if (exact.value <= threshold) {
        ASSERT_EQ(io.value, exact.value) << x.transpose();
        ASSERT_EQ(io.gradient, exact.gradient) << x.transpose();
        continue;
      }
      ASSERT_GT(io.value, threshold) << x.transpose();
      if (io.value == exact.value) continue;
      ++shortcut;
      if (grid.bounds().contains(x)) {
        // Trilinear interpolation of a 1-Lipschitz function: off by at most the cell diagonal.
        EXPECT_NEAR(io.value, exact.value, std::sqrt(3.0) * h) << x.transpose();
        EXPECT_NEAR(io.gradient.norm(), 1.0, 0.3) << x.transpose();
      }
    }
  }
  EXPECT_GT(shortcut, total / 2) << "the grid should answer most far points";
  EXPECT_LT(grid.computedVertices(),
            static_cast<std::size_t>(grid.size().x()) * grid.size().y() * grid.size().z());
}

TEST(MeshDistanceGrid, SameValuesFromConcurrentQueries) {
  // Vertices are computed on first use by whichever thread needs them: the values must not
  // depend on that.
  const MeshDistanceField a(ellipsoidMesh({50, 40, 30}, 64, 32)),
      b(ellipsoidMesh({50, 40, 30}, 64, 32));
  const MeshDistanceGrid& ga = a.grid(5.0, 15.0);
  const MeshDistanceGrid& gb = b.grid(5.0, 15.0);
  std::vector<Eigen::Vector3d> points;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-90.0, 90.0);
  for (int k = 0; k < 4000; ++k) points.emplace_back(u(rng), u(rng), u(rng));
  std::vector<double> serial, parallel(points.size());
  for (const Eigen::Vector3d& x : points) serial.push_back(ga.query(x, 5.0).value);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < points.size(); i += 4)
        parallel[i] = gb.query(points[(i * 7919) % points.size()], 5.0).value;
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < points.size(); ++i)
    ASSERT_EQ(parallel[i], serial[(i * 7919) % points.size()]);
}

TEST(MeshDistance, OverlappingShellsActAsUnion) {
  // Two cubes of side 2, the second shifted by 1 in x: the union spans x in [-1, 2].
  Mesh a = loadMesh(fs::path(PREHENSILE_DATA_DIR) / "tests/data/meshes/cube.obj");
  Mesh m = a;
  for (const Eigen::Vector3d& v : a.vertices) m.vertices.push_back(v + Eigen::Vector3d(1, 0, 0));
  for (const Eigen::Vector3i& t : a.triangles)
    m.triangles.push_back(t + Eigen::Vector3i::Constant(8));
  const MeshDistanceField field(std::move(m));
  EXPECT_LT(field.signedDistance({0.9, 0, 0}).value, 0.0);  // inside both, near the buried face
  EXPECT_LT(field.signedDistance({1.1, 0, 0}).value, 0.0);  // inside the second only
  EXPECT_NEAR(field.signedDistance({2.5, 0, 0}).value, 0.5, 1e-12);
  EXPECT_NEAR(field.signedDistance({-1.5, 0, 0}).value, 0.5, 1e-12);
}

std::shared_ptr<const MeshSurface> ellipsoidSurface(std::vector<MeshRegion> regions) {
  auto field = std::make_shared<const MeshDistanceField>(ellipsoidMesh({60, 40, 20}, 240, 120));
  return std::make_shared<const MeshSurface>(field, MeshObjectSpec{"", "ellipsoid", 1.0, regions});
}

TEST(MeshSurfaceChart, DerivativesAreExactAndChartLiesOnMesh) {
  std::shared_ptr<const MeshSurface> s;
  try {
    s = ellipsoidSurface({{"side", {0, 40, 0}, 8.0}, {"flank", {15, 10, 20}, 15.0}});
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  ASSERT_EQ(s->patchCount(), 2);
  EXPECT_EQ(s->patchName(1), "flank");
  for (int patch = 0; patch < 2; ++patch) {
    const ParameterBox box = s->domain(patch);
    const ChartFit& fit = s->chartFit(patch);
    EXPECT_LT(fit.max_deviation, 0.05) << patch;  // mm, on a 60 mm object: the facets' sagitta
    EXPECT_LT(fit.max_normal_angle, 2.0 * std::numbers::pi / 180) << patch;
    std::mt19937 rng(7);
    for (int k = 0; k < 20; ++k) {
      Eigen::Vector2d g;
      for (int a = 0; a < 2; ++a)
        g(a) = std::uniform_real_distribution<double>(box.lower(a), box.upper(a))(rng);
      const SurfacePoint sp = s->evaluate(patch, g);
      EXPECT_NEAR(sp.n.norm(), 1.0, 1e-12);
      EXPECT_NEAR(sp.n.dot(sp.dp.col(0)), 0.0, 1e-10);
      EXPECT_NEAR(sp.n.dot(sp.dp.col(1)), 0.0, 1e-10);
      const double h = 1e-6;
      for (int a = 0; a < 2; ++a) {
        Eigen::Vector2d gp = g, gm = g;
        gp(a) += h;
        gm(a) -= h;
        const SurfacePoint p = s->evaluate(patch, gp), m = s->evaluate(patch, gm);
        EXPECT_LT((sp.dp.col(a) - (p.p - m.p) / (2 * h)).norm(), 1e-6);
        EXPECT_LT((sp.dn.col(a) - (p.n - m.n) / (2 * h)).norm(), 1e-6);
      }
      const MeshContactCheck c = checkMeshContact(*s->field(), sp.p, sp.n, 0.05, 0.035);
      EXPECT_TRUE(c.ok) << c.distance << " " << c.normal_angle;
      // The outward normal is outward: the analytic ellipsoid gradient agrees.
      const Eigen::Vector3d grad(sp.p.x() / 3600, sp.p.y() / 1600, sp.p.z() / 400);
      EXPECT_GT(sp.n.dot(grad.normalized()), 0.999);
    }
  }
}

TEST(MeshSurfaceChart, SharpBoxFaceIsExactPlane) {
  MeshObjectSpec spec;
  spec.file = fs::path(PREHENSILE_DATA_DIR) / "objects/box/box.obj";
  spec.file_text = "box.obj";
  spec.regions = {{"top", {5, 0, 20}, 12.0}};
  const auto s = loadMeshSurface(spec);
  EXPECT_LT(s->chartFit(0).max_deviation, 1e-9);
  const SurfacePoint sp = s->evaluate(0, {8.0, -8.0});
  EXPECT_NEAR(sp.p.z(), 20.0, 1e-9);
  EXPECT_NEAR(sp.n.z(), 1.0, 1e-12);
  EXPECT_LT(sp.dn.norm(), 1e-9);
  // Across an edge the mesh is no height field: a clear error naming the region.
  spec.regions = {{"corner", {35, 0, 20}, 10.0}};
  try {
    loadMeshSurface(spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("region 'corner'"), std::string::npos) << e.what();
  }
  spec.regions = {{"far", {200, 0, 0}, 10.0}};
  EXPECT_THROW(loadMeshSurface(spec), std::invalid_argument);
}

TEST(MeshSurfaceChart, ThinPartsKeepTheFarSideOut) {
  // On the 26 mm thick tool handle a 15 mm region's ball reaches the underside; the flood
  // through edge neighbours keeps it out, so the chart is the top alone.
  MeshObjectSpec spec;
  spec.file = fs::path(PREHENSILE_DATA_DIR) / "objects/tool_handle/tool_handle.ply";
  spec.regions = {{"top", {0, 0, 13}, 12.0}};
  const auto s = loadMeshSurface(spec);
  EXPECT_LT(s->chartFit(0).max_deviation, 0.02 * 12.0);
  EXPECT_GT(s->evaluate(0, {0, 0}).n.z(), 0.99);
}

TEST(MeshSurfaceChart, SegmentClearance) {
  const double R = 30.0;
  auto field = std::make_shared<const MeshDistanceField>(ellipsoidMesh({R, R, R}, 200, 100));
  const MeshSurface s(field, MeshObjectSpec{"", "sphere", 1.0, {{"a", {R, 0, 0}, 5.0}}});
  const Eigen::Vector3d a(40, -20, 0), b(40, 20, 0);
  const SegmentClearance c = segmentClearance(s, a, b, 4.0);
  EXPECT_NEAR(c.t, 0.5, 1e-4);
  EXPECT_NEAR(c.value, 40.0 - R - 4.0, 0.02);
  // Gradients: moving both ends by dx moves the clearance by dx along the gradient.
  EXPECT_NEAR((c.d_a + c.d_b).x(), 1.0, 1e-3);
  const double h = 1e-4;
  const SegmentClearance cp = segmentClearance(s, a + Eigen::Vector3d(h, 0, 0), b, 4.0);
  EXPECT_NEAR((cp.value - c.value) / h, c.d_a.x(), 1e-2);
}

}  // namespace
}  // namespace prehensile
