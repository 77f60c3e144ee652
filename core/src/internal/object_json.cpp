#include "internal/object_json.hpp"

#include <system_error>
#include <utility>

#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile::internal {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const ParametricSurface> readMeshObject(const Json& value, const Pointer& at,
                                                        const JsonReader& r,
                                                        const ObjectReadContext& context) {
  r.requireObject(value, at, {"type", "file", "scale", "unit", "regions"});
  MeshObjectSpec spec;
  spec.file_text = r.path(r.member(value, at, "file", "the path of a mesh file"), at / "file");
  const fs::path rel(spec.file_text);
  std::vector<fs::path> candidates;
  if (rel.is_absolute()) {
    candidates.push_back(rel);
  } else if (!spec.file_text.empty()) {
    for (const auto& dir : context.mesh_dirs) candidates.push_back(dir / rel);
  }
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) {
      spec.file = fs::absolute(c).lexically_normal();
      break;
    }
  }
  if (spec.file.empty()) {
    std::string where;
    for (const auto& c : candidates) where += (where.empty() ? "" : ", ") + c.string();
    r.fail(
        at / "file",
        "an existing mesh file" + (where.empty() ? std::string() : " (looked for " + where + ")"),
        value["file"].dump() + ", which was not found");
  }
  if (value.contains("scale") && value.contains("unit")) {
    r.failMessage(at / "unit", "give \"scale\" or \"unit\", not both");
  }
  if (value.contains("scale")) {
    spec.scale = r.number(value["scale"], at / "scale");
    if (!(spec.scale > 0.0)) r.fail(at / "scale", "a positive number", Json(spec.scale).dump());
  } else if (value.contains("unit")) {
    const std::string unit = r.string(value["unit"], at / "unit");
    const auto file_unit = lengthUnitInMetres(unit);
    if (!file_unit) {
      r.failValue(at / "unit", "\"m\", \"cm\", \"mm\", \"um\", \"in\" or \"ft\"", value["unit"]);
    }
    const auto hand_unit = lengthUnitInMetres(context.hand_length_unit);
    if (!hand_unit) {
      r.failMessage(at / "unit", "the hand's length unit \"" + context.hand_length_unit +
                                     "\" is not one a mesh unit converts to; give \"scale\"");
    }
    spec.scale = *file_unit / *hand_unit;
  }
  const Json& regions = r.member(
      value, at, "regions", "an array of contact regions {\"center\": [x, y, z], \"radius\": r}");
  if (!regions.is_array() || regions.empty()) {
    r.failValue(at / "regions", "a non-empty array of contact regions", regions);
  }
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const Pointer rat = at / "regions" / i;
    r.requireObject(regions[i], rat, {"name", "center", "radius"});
    MeshRegion region;
    region.name = regions[i].contains("name") ? r.string(regions[i]["name"], rat / "name")
                                              : "region" + std::to_string(i);
    region.center = r.vector(r.member(regions[i], rat, "center", "[x, y, z]"), rat / "center", 3);
    region.radius =
        r.number(r.member(regions[i], rat, "radius", "a positive length"), rat / "radius");
    if (!(region.radius > 0.0)) {
      r.fail(rat / "radius", "a positive length", Json(region.radius).dump());
    }
    spec.regions.push_back(region);
  }
  try {
    return loadMeshSurface(spec);
  } catch (const MeshError& e) {
    r.failMessage(at / "file", e.what());
  } catch (const std::exception& e) {
    // Region errors start with "region N" or "region 'name'": point at that region.
    Pointer where = at / "regions";
    const std::string msg = e.what();
    for (std::size_t i = 0; i < spec.regions.size(); ++i) {
      if (msg.rfind("region '" + spec.regions[i].name + "'", 0) == 0 ||
          msg.rfind("region " + std::to_string(i) + " ", 0) == 0)
        where = at / "regions" / i;
    }
    r.failMessage(where, msg);
  }
}

}  // namespace

std::shared_ptr<const ParametricSurface> readObjectJson(const Json& value, const Pointer& at,
                                                        const JsonReader& r,
                                                        const ObjectReadContext& context) {
  if (!value.is_object()) r.failValue(at, "an object with a \"type\"", value);
  const std::string type =
      r.string(r.member(value, at, "type", "the object type such as \"ellipsoid\""), at / "type");
  if (type == "mesh") return readMeshObject(value, at, r, context);
  std::vector<std::pair<std::string, std::vector<double>>> dims;
  for (const auto& item : value.items()) {
    if (item.key() == "type") continue;
    const Eigen::VectorXd v = r.vector(item.value(), at / item.key(), -1, true);
    dims.emplace_back(item.key(), std::vector<double>(v.data(), v.data() + v.size()));
  }
  std::shared_ptr<const ParametricSurface> object;
  try {
    object = makeParametricSurface(type, dims);
  } catch (const std::exception& e) {
    // Point at the dimension the message names, else at the type.
    Pointer where = at / "type";
    const std::string msg = e.what();
    for (const auto& d : dims) {
      if (msg.find(d.first) != std::string::npos) where = at / d.first;
    }
    r.failMessage(where, msg);
  }
  if (!object) r.failMessage(at / "type", "unknown object type " + Json(type).dump());
  return object;
}

Json objectJson(const ParametricSurface& object) {
  Json j;
  j["type"] = object.type();
  if (const auto* mesh = dynamic_cast<const MeshSurface*>(&object)) {
    // The resolved path, so that the file reads back from wherever it is written.
    j["file"] = mesh->spec().file.string();
    j["scale"] = mesh->spec().scale;
    j["regions"] = Json::array();
    for (const MeshRegion& r : mesh->spec().regions)
      j["regions"].push_back(
          {{"name", r.name}, {"center", vectorJson(r.center)}, {"radius", r.radius}});
  }
  for (const auto& [key, values] : object.parameters()) {
    if (j.contains(key)) continue;  // written above
    j[key] = values.size() == 1 ? numberJson(values[0])
                                : vectorJson(Eigen::Map<const Eigen::VectorXd>(
                                      values.data(), static_cast<Eigen::Index>(values.size())));
  }
  return j;
}

}  // namespace prehensile::internal
