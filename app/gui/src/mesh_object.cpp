#include "mesh_object.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace prehensile::gui {

namespace fs = std::filesystem;

const std::vector<std::string>& meshUnits() {
  static const std::vector<std::string> units = {"m", "cm", "mm", "um", "in", "ft"};
  return units;
}

namespace {

// The regions of the object, by name.
int regionIndex(const MeshObjectSpec& spec, const std::string& name) {
  for (std::size_t i = 0; i < spec.regions.size(); ++i) {
    if (spec.regions[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// One region per finger spread around the object's belt (the horizontal plane through its
// box centre), each projected onto the mesh; a region whose chart does not fit (across an
// edge) is shrunk, then moved round, then left out.
std::vector<MeshRegion> defaultRegions(const std::shared_ptr<const MeshDistanceField>& field,
                                       const MeshObjectSpec& base,
                                       const std::vector<std::string>& fingers) {
  const Eigen::AlignedBox3d& box = field->stats().bounds;
  const Eigen::Vector3d centre = box.center();
  const Eigen::Vector3d half = 0.5 * box.sizes();
  const double size = half.norm();
  std::vector<MeshRegion> regions;
  const int n = std::max<int>(1, static_cast<int>(fingers.size()));
  for (int f = 0; f < n; ++f) {
    const std::string name = fingers.empty() ? "region0" : fingerRegionName(fingers[f]);
    bool placed = false;
    for (int turn = 0; turn < 8 && !placed; ++turn) {
      const double angle = -0.5 * std::numbers::pi + 2.0 * std::numbers::pi * f / n +
                           (turn % 2 ? 1 : -1) * ((turn + 1) / 2) * std::numbers::pi / 8;
      const Eigen::Vector3d probe =
          centre + 2.0 * Eigen::Vector3d(half.x() * std::cos(angle), half.y() * std::sin(angle), 0);
      const Eigen::Vector3d on = field->closest(probe).point;
      for (double radius = 0.2 * size; radius > 0.02 * size && !placed; radius *= 0.6) {
        MeshObjectSpec spec = base;
        spec.regions = regions;
        spec.regions.push_back({name, on, radius});
        try {
          MeshSurface trial(field, spec);
          regions = spec.regions;
          placed = true;
        } catch (const std::exception&) {
        }
      }
    }
  }
  return regions;
}

}  // namespace

MeshLoadResult loadMeshObject(const MeshLoadRequest& request) {
  MeshLoadResult result;
  try {
    const auto hand_unit = lengthUnitInMetres(request.hand_unit);
    MeshRepairReport report;
    Mesh mesh = loadMesh(request.file, {}, &report);
    double scale = request.scale;
    std::string unit = request.unit;
    std::ostringstream note;
    if (unit == "auto") {
      // Objects to grasp are centimetres to a metre across: a file whose box diagonal is
      // above 3 units is in millimetres, else in metres.
      const MeshStats raw = meshStats(mesh);
      const double diagonal = raw.bounds.sizes().norm();
      unit = diagonal > 3.0 ? "mm" : "m";
      note << "unit guessed as " << unit << " (box diagonal " << diagonal << " file units); ";
    }
    if (!unit.empty()) {
      const auto file_unit = lengthUnitInMetres(unit);
      if (!file_unit) throw std::invalid_argument("unknown length unit \"" + unit + "\"");
      if (!hand_unit) {
        throw std::invalid_argument("the hand's length unit \"" + request.hand_unit +
                                    "\" has no conversion; give a scale");
      }
      scale = *file_unit / *hand_unit;
    }
    if (!(scale > 0.0) || !std::isfinite(scale)) {
      throw std::invalid_argument("the scale must be a positive number");
    }
    for (Eigen::Vector3d& v : mesh.vertices) v *= scale;
    auto field = std::make_shared<const MeshDistanceField>(std::move(mesh));
    const MeshStats& s = field->stats();
    if (!s.watertight) {
      throw MeshError(request.file.string() + ": not watertight after repair (" +
                      std::to_string(s.boundary_edges) + " boundary edges, " +
                      std::to_string(s.non_manifold_edges) +
                      " non-manifold edges): the inside/outside test needs closed shells");
    }
    MeshObjectSpec spec;
    spec.file = fs::absolute(request.file).lexically_normal();
    spec.file_text = spec.file.string();
    spec.scale = scale;
    if (!request.regions.empty()) {
      const double ratio = request.previous_scale > 0.0 ? scale / request.previous_scale : 1.0;
      spec.regions = request.regions;
      for (MeshRegion& r : spec.regions) {
        r.center *= ratio;
        r.radius *= ratio;
      }
      try {
        result.object = std::make_shared<const MeshSurface>(field, spec);
      } catch (const std::exception& e) {
        note << "the previous regions do not fit (" << e.what() << "); placed new ones; ";
        spec.regions.clear();
      }
    }
    if (!result.object) {
      spec.regions = defaultRegions(field, spec, request.finger_names);
      if (spec.regions.empty()) {
        throw std::invalid_argument(request.file.string() +
                                    ": no smooth contact region fits this mesh");
      }
      result.object = std::make_shared<const MeshSurface>(field, spec);
    }
    note << s.triangles << " triangles, " << s.vertices << " vertices after repair ("
         << report.merged_vertices << " welded, " << report.degenerate_faces << " degenerate and "
         << report.duplicate_faces << " duplicate faces dropped), scale " << scale;
    result.unit = unit;
    result.note = note.str();
  } catch (const std::exception& e) {
    result.object.reset();
    result.error = e.what();
  }
  return result;
}

std::shared_ptr<const MeshSurface> withRegion(const MeshSurface& mesh,
                                              const std::string& finger_name,
                                              const Eigen::Vector3d& center, double radius,
                                              int* patch) {
  MeshObjectSpec spec = mesh.spec();
  const std::string name = fingerRegionName(finger_name);
  int index = regionIndex(spec, name);
  if (index < 0) {
    spec.regions.push_back({name, center, radius});
    index = static_cast<int>(spec.regions.size()) - 1;
  } else {
    spec.regions[static_cast<std::size_t>(index)].center = center;
    spec.regions[static_cast<std::size_t>(index)].radius = radius;
  }
  auto out = std::make_shared<const MeshSurface>(mesh.field(), spec);
  if (patch) *patch = index;
  return out;
}

GraspProblem withObject(const GraspProblem& problem,
                        std::shared_ptr<const ParametricSurface> object) {
  GraspProblem p = problem;
  p.object = std::move(object);
  const auto* mesh = dynamic_cast<const MeshSurface*>(p.object.get());
  for (ContactSpec& c : p.contacts) {
    int patch = c.patch;
    const bool named = p.hand && (c.site >= 0 ? c.site < static_cast<int>(p.hand->sites.size())
                                              : c.finger >= 0 && c.finger < p.hand->fingerCount());
    if (mesh && named) {
      const int own = regionIndex(mesh->spec(), fingerRegionName(contactName(*p.hand, c)));
      if (own >= 0) patch = own;
    }
    if (patch < 0 || patch >= p.object->patchCount()) patch = 0;
    c.patch = patch;
    c.region = p.object->domain(patch);
  }
  return p;
}

}  // namespace prehensile::gui
