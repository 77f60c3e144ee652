#pragma once
// Mesh objects for the workbench: loading a mesh file as a graspable object with a unit or
// scale and one contact region per finger, and moving or resizing a finger's region. Plain
// functions (no widgets), safe to run on a worker thread.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"

namespace prehensile::gui {

/// The units the object panel offers for a mesh file ("" means "the hand's unit").
const std::vector<std::string>& meshUnits();

struct MeshLoadRequest {
  std::filesystem::path file;
  /// The file's length unit ("m", "mm", ...), "auto" to guess it from the mesh's size, or
  /// empty to use `scale`.
  std::string unit = "auto";
  double scale = 1.0;  ///< File coordinates times this = hand unit (when unit is empty).
  std::string hand_unit = "mm";
  std::vector<std::string> finger_names;  ///< One default region per finger.
  /// Regions to keep (a reload at another scale: they are scaled with the mesh); empty:
  /// place one per finger around the object.
  std::vector<MeshRegion> regions;
  double previous_scale = 0.0;  ///< Scale `regions` were made for (0: as given).
};

struct MeshLoadResult {
  std::shared_ptr<const MeshSurface> object;  ///< Null on failure.
  std::string error;                          ///< Why, naming the file.
  std::string unit;                           ///< The unit used ("" when a bare scale).
  std::string note;                           ///< What was guessed or repaired, for the log.
};

/// Reads, repairs and checks the mesh (watertight), scales it and fits the regions. Never
/// throws: failures come back in `error`.
MeshLoadResult loadMeshObject(const MeshLoadRequest& request);

/// The name of the region a finger's picks go to.
inline std::string fingerRegionName(const std::string& finger) { return finger; }

/// The mesh object with finger `finger_name`'s region centred at `center` with `radius`
/// (added when the finger has none yet); the index of that region in `*patch`.
/// @throws std::invalid_argument (from the chart fit) naming the region.
std::shared_ptr<const MeshSurface> withRegion(const MeshSurface& mesh,
                                              const std::string& finger_name,
                                              const Eigen::Vector3d& center, double radius,
                                              int* patch);

/// `problem` on a new object: every contact takes a whole patch, its finger's region for a
/// mesh (else its old patch if it exists, else patch 0).
GraspProblem withObject(const GraspProblem& problem,
                        std::shared_ptr<const ParametricSurface> object);

}  // namespace prehensile::gui
