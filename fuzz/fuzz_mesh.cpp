// Mesh import: the first byte picks the format (STL, OBJ, PLY or OFF, by its value mod 4),
// the rest is the file, read through loadMeshFromMemory. What it returns must be a usable
// mesh: triangles, indices in range, finite coordinates within the limits.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "prehensile/core/object/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace prehensile;
  if (size < 1) return 0;
  static const char* const kFormats[] = {"stl", "obj", "ply", "off"};
  const std::string format = kFormats[data[0] % 4];
  const std::string name = "fuzz-input." + format;
  fuzz::expectCleanRejection({name}, [&] {
    const Mesh mesh = loadMeshFromMemory(data + 1, size - 1, format, name);
    fuzz::require(!mesh.triangles.empty(), "an accepted mesh has triangles");
    const int nv = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      fuzz::require(t.minCoeff() >= 0 && t.maxCoeff() < nv, "triangle indices in range");
      fuzz::require(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "no repeated vertex");
    }
    for (const Eigen::Vector3d& v : mesh.vertices) {
      fuzz::require(v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxMeshCoordinate,
                    "finite coordinates within the limit");
    }
    const MeshStats stats = meshStats(mesh);
    fuzz::require(stats.triangles == mesh.triangles.size(), "stats count the triangles");
    fuzz::require(faceNeighbours(mesh).size() == mesh.triangles.size(), "one entry per face");
  });
  return 0;
}
