#pragma once
// Triangle meshes read from files (assimp: STL, OBJ, PLY, OFF, 3DS, glTF, COLLADA, ...), their
// repair and their statistics. assimp stays inside mesh_io.cpp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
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

/// Reads a mesh file with assimp (every mesh of the scene, node transforms applied, points and
/// lines dropped), scales it and repairs it (repairMesh).
/// @throws MeshError naming the file: unreadable, not a mesh format, or no triangle left.
Mesh loadMesh(const std::filesystem::path& path, const MeshImportOptions& options = {},
              MeshRepairReport* report = nullptr);

/// Welds vertices closer than `weld_distance`, drops degenerate and duplicate faces and
/// unreferenced vertices, orients each connected component consistently and outwards
/// (positive volume) where its edges allow. Linear in the size up to a sort.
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
