#pragma once
// Triangle meshes read from files (assimp: STL, OBJ, PLY, OFF, 3DS, glTF, COLLADA, ...), their
// repair and their statistics. assimp stays inside mesh_io.cpp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace prehensile {

/// An indexed triangle mesh with welded vertices (no normals: they come from the faces).
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< Counter-clockwise seen from outside.
};

/// A mesh file that cannot be read or holds no usable surface. what() names the file.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What repairMesh changed and what it could not fix.
struct MeshRepairReport {
  std::size_t input_triangles = 0;
  std::size_t merged_vertices = 0;     ///< Vertices welded into another one.
  std::size_t degenerate_faces = 0;    ///< Dropped: repeated vertex or zero area.
  std::size_t duplicate_faces = 0;     ///< Dropped: same three vertices as another face.
  std::size_t flipped_faces = 0;       ///< Reoriented to agree with their neighbours / outside.
  std::size_t boundary_edges = 0;      ///< Edges of one face (holes): not fixed.
  std::size_t non_manifold_edges = 0;  ///< Edges of three or more faces: not fixed.
  bool orientable = true;              ///< False if some component is not orientable.
};

/// Factor from a length unit ("m", "cm", "mm", "um", "in", "ft") to metres, or nullopt.
std::optional<double> lengthUnitInMetres(const std::string& unit);

struct MeshImportOptions {
  /// Multiplies the file's coordinates (e.g. 1000 for a file in metres and a hand in mm).
  double scale = 1.0;
  /// Vertices closer than this fraction of the bounding-box diagonal are welded.
  double weld_tolerance = 1e-7;
};

/// Limits of mesh import, checked before the mesh is allocated: a file (or the header of a
/// binary STL, PLY or OFF file) declaring more is refused, so that a corrupt count cannot
/// exhaust memory.
inline constexpr std::size_t kMaxMeshTriangles = 20'000'000;
inline constexpr std::size_t kMaxMeshVertices = 3 * kMaxMeshTriangles;
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{2} << 30;  ///< 2 GiB
/// Vertex coordinates beyond this magnitude (after scaling) are refused: nothing that size
/// is grasped, and squared distances of such points lose all precision.
inline constexpr double kMaxMeshCoordinate = 1e9;

/// Reads a mesh file with assimp (every mesh of the scene, node transforms applied, points and
/// lines dropped), scales it and repairs it (repairMesh).
/// @throws MeshError naming the file: unreadable, not a regular file, over the limits above,
/// not a mesh format, a face referring to a missing vertex, a non-finite or absurd
/// coordinate, or no triangle left.
Mesh loadMesh(const std::filesystem::path& path, const MeshImportOptions& options = {},
              MeshRepairReport* report = nullptr);

/// As loadMesh, from the bytes of a file held in memory. `format` is the file extension that
/// names the format ("stl", "obj", "ply", "off", ...); `name` names the data in errors.
Mesh loadMeshFromMemory(const void* data, std::size_t size, const std::string& format,
                        const std::string& name, const MeshImportOptions& options = {},
                        MeshRepairReport* report = nullptr);

/// Welds vertices closer than `weld_distance`, drops degenerate and duplicate faces and
/// unreferenced vertices, orients each connected component consistently and outwards
/// (positive volume) where its edges allow. Linear in the size up to a sort.
/// @throws MeshError if a triangle refers to a vertex the mesh does not have.
MeshRepairReport repairMesh(Mesh& mesh, double weld_distance);

struct MeshStats {
  std::size_t vertices = 0, triangles = 0;
  Eigen::AlignedBox3d bounds;
  std::size_t components = 0;  ///< Edge-connected pieces (shells).
  std::size_t boundary_edges = 0, non_manifold_edges = 0;
  bool watertight = false;  ///< Every edge has exactly two faces of opposite directions.
  double area = 0.0;
  /// Signed volume enclosed (divergence theorem); meaningful when watertight. Overlapping
  /// shells are counted once each.
  double volume = 0.0;
};

MeshStats meshStats(const Mesh& mesh);

/// For each triangle, the triangle across its edge k (from vertex k to vertex k+1), or -1
/// where that edge is a boundary or non-manifold edge.
std::vector<Eigen::Vector3i> faceNeighbours(const Mesh& mesh);

}  // namespace prehensile
