// Mesh files through assimp. The only translation unit that includes assimp.

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <cmath>
#include <system_error>

#include "prehensile/core/object/mesh.hpp"

namespace prehensile {

std::optional<double> lengthUnitInMetres(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "um") return 1e-6;
  if (unit == "in") return 0.0254;
  if (unit == "ft") return 0.3048;
  return std::nullopt;
}

namespace {

/// Appends every triangle of the node's subtree, its accumulated transform applied. Walking
/// the nodes ourselves (instead of aiProcess_PreTransformVertices) keeps one copy of the data.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale,
             Mesh& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
    const int base = static_cast<int>(out.vertices.size());
    out.vertices.reserve(out.vertices.size() + m.mNumVertices);
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D p = X * m.mVertices[v];
      out.vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    out.triangles.reserve(out.triangles.size() + m.mNumFaces);
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], X, scale, out);
}

}  // namespace

Mesh loadMesh(const std::filesystem::path& path, const MeshImportOptions& options,
              MeshRepairReport* report) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw MeshError(name + ": no such mesh file");
  }
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    throw MeshError(name + ": the scale must be a positive number");
  }
  Mesh mesh;
  {
    Assimp::Importer importer;
    // Points and lines are removed rather than split off: only faces bound an object.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    // No JoinIdenticalVertices: it compares normals and UVs too, so it would not weld an STL's
    // faces; repairMesh welds by position, faster.
    const aiScene* scene = importer.ReadFile(name, aiProcess_Triangulate | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode) {
      const std::string reason = importer.GetErrorString();
      // assimp's words for a file with vertices but no faces.
      if (reason.find("No meshes remaining") != std::string::npos)
        throw MeshError(name + ": the file holds no triangles");
      throw MeshError(name + ": cannot read the mesh: " + reason);
    }
    collect(*scene, *scene->mRootNode, aiMatrix4x4(), options.scale, mesh);
  }  // the importer's copy is freed before repair allocates its work arrays
  if (mesh.triangles.empty()) throw MeshError(name + ": the file holds no triangles");
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw MeshError(name + ": a vertex coordinate is not a finite number");
    box.extend(v);
  }
  const double diagonal = box.diagonal().norm();
  if (!(diagonal > 0.0)) throw MeshError(name + ": every vertex is at the same point");
  MeshRepairReport r = repairMesh(mesh, options.weld_tolerance * diagonal);
  if (mesh.triangles.empty()) {
    throw MeshError(name + ": no triangle is left after dropping " +
                    std::to_string(r.degenerate_faces) + " degenerate faces");
  }
  if (report) *report = r;
  return mesh;
}

}  // namespace prehensile
