// Mesh import: formats, repair, clear errors, large meshes, `object info`.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;

fs::path meshData(const std::string& name) {
  return fs::path(PREHENSILE_DATA_DIR) / "tests" / "data" / "meshes" / name;
}

/// Binary STL of a latitude-longitude ellipsoid: a triangle soup, as CAD exporters write.
void writeEllipsoidStl(const fs::path& path, const Eigen::Vector3d& axes, int nu, int nv) {
  std::ofstream f(path, std::ios::binary);
  char header[80] = {};
  f.write(header, 80);
  const auto count = static_cast<std::uint32_t>(2 * nu * (nv - 1));
  f.write(reinterpret_cast<const char*>(&count), 4);
  auto p = [&](int i, int j) {
    const double t = 2 * std::numbers::pi * i / nu, s = std::numbers::pi * j / nv;
    return Eigen::Vector3f(static_cast<float>(axes.x() * std::cos(t) * std::sin(s)),
                           static_cast<float>(axes.y() * std::sin(t) * std::sin(s)),
                           static_cast<float>(axes.z() * std::cos(s)));
  };
  auto tri = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    f.write(reinterpret_cast<const char*>(n.data()), 12);
    f.write(reinterpret_cast<const char*>(a.data()), 12);
    f.write(reinterpret_cast<const char*>(b.data()), 12);
    f.write(reinterpret_cast<const char*>(c.data()), 12);
    const char attr[2] = {};
    f.write(attr, 2);
  };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      if (j > 0) tri(p(i, j), p(i + 1, j + 1), p(i + 1, j));
      if (j < nv - 1) tri(p(i, j), p(i, j + 1), p(i + 1, j + 1));
    }
  }
}

class CubeFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(CubeFormats, LoadsWeldedWatertightCube) {
  const Mesh mesh = loadMesh(meshData(GetParam()));
  const MeshStats s = meshStats(mesh);
  EXPECT_EQ(s.triangles, 12u);
  EXPECT_EQ(s.vertices, 8u);
  EXPECT_TRUE(s.watertight);
  EXPECT_EQ(s.components, 1u);
  EXPECT_NEAR(s.volume, 8.0, 1e-9);
  EXPECT_NEAR(s.area, 24.0, 1e-9);
  EXPECT_TRUE(s.bounds.min().isApprox(Eigen::Vector3d::Constant(-1.0)));
}

INSTANTIATE_TEST_SUITE_P(Formats, CubeFormats,
                         ::testing::Values("cube.obj", "cube_binary.ply", "cube_ascii.ply",
                                           "cube_binary.stl", "cube_ascii.stl", "cube.off"));

TEST(MeshImport, ScaleMultipliesCoordinates) {
  MeshImportOptions o;
  o.scale = 10.0;
  EXPECT_NEAR(meshStats(loadMesh(meshData("cube.obj"), o)).volume, 8000.0, 1e-6);
  ASSERT_TRUE(lengthUnitInMetres("mm"));
  EXPECT_DOUBLE_EQ(*lengthUnitInMetres("m") / *lengthUnitInMetres("mm"), 1000.0);
  EXPECT_FALSE(lengthUnitInMetres("furlong"));
}

TEST(MeshImport, RepairsDirtyInput) {
  MeshRepairReport r;
  const Mesh mesh = loadMesh(meshData("cube_dirty.obj"), {}, &r);
  EXPECT_GE(r.merged_vertices, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_GE(r.flipped_faces, 1u);
  const MeshStats s = meshStats(mesh);
  EXPECT_EQ(s.triangles, 12u);
  EXPECT_EQ(s.vertices, 8u);
  EXPECT_TRUE(s.watertight);
  EXPECT_NEAR(s.volume, 8.0, 1e-9);
}

TEST(MeshImport, InsideOutMeshIsTurnedOutwards) {
  Mesh m = loadMesh(meshData("cube.obj"));
  for (Eigen::Vector3i& t : m.triangles) std::swap(t[1], t[2]);
  const MeshRepairReport r = repairMesh(m, 0.0);
  EXPECT_EQ(r.flipped_faces, 12u);
  EXPECT_NEAR(meshStats(m).volume, 8.0, 1e-9);
}

void expectMeshError(const fs::path& path, const std::string& words) {
  try {
    loadMeshSurface(MeshObjectSpec{path, path.string(), 1.0, {MeshRegion{"a", {1, 0, 0}, 0.5}}});
    FAIL() << "no error for " << path;
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
    std::printf("[ mesh     ] %s\n", what.c_str());
  }
}

TEST(MeshImport, BrokenInputsGiveClearErrors) {
  expectMeshError(meshData("broken.stl"), "cannot read");
  expectMeshError(meshData("no_faces.obj"), "no triangles");
  expectMeshError(meshData("missing.stl"), "no such mesh file");
  expectMeshError(meshData("cube_open.obj"), "not watertight");
  const MeshStats open = meshStats(loadMesh(meshData("cube_open.obj")));
  EXPECT_FALSE(open.watertight);
  EXPECT_EQ(open.boundary_edges, 4u);
}

TEST(MeshImport, LargeMeshLoadsWatertightWithItsVolume) {
  // Import and repair of a large mesh keep every triangle and the closed surface. How long a
  // million triangles take, and how much memory, is measured by prehensile-bench
  // --example clearance, not here.
  const fs::path path = fs::temp_directory_path() / "prehensile_mesh_large.stl";
  writeEllipsoidStl(path, {60, 40, 20}, 400, 251);  // 200,000 triangles
  MeshRepairReport r;
  const Mesh mesh = loadMesh(path, {}, &r);
  const MeshDistanceField field{Mesh(mesh)};
  fs::remove(path);
  EXPECT_EQ(r.input_triangles, 200000u);
  EXPECT_TRUE(field.stats().watertight);
  // The tessellation is inscribed: its volume is a little below the ellipsoid's.
  const double exact = 4.0 / 3.0 * std::numbers::pi * 60 * 40 * 20;
  EXPECT_NEAR(field.stats().volume, exact, 0.002 * exact);
}

TEST(MeshImport, ObjectInfoCommand) {
  const std::string cmd = std::string(PREHENSILE_CLI) + " object info " +
                          meshData("cube_binary.stl").string() + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  EXPECT_EQ(pclose(pipe), 0) << out;
  EXPECT_NE(out.find("triangles:    12"), std::string::npos) << out;
  EXPECT_NE(out.find("watertight:   yes"), std::string::npos) << out;
  EXPECT_NE(out.find("volume:       8"), std::string::npos) << out;
  const std::string bad = std::string(PREHENSILE_CLI) + " object info " +
                          meshData("broken.stl").string() + " >/dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace prehensile
