#pragma once
// Mesh files as the independent checkers read them: assimp, every node's transform applied,
// then a per-axis scale. Shares nothing with core's mesh import.

#include <Eigen/Core>
#include <filesystem>
#include <vector>

namespace prehensile::checker {

struct MeshFile {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< Faces of three vertices; points and lines left out.
};

/// @throws FileError when assimp cannot read the file.
MeshFile readMeshFile(const std::filesystem::path& path, const Eigen::Vector3d& scale);

}  // namespace prehensile::checker
