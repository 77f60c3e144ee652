// `prehensile-cli object info FILE`: what a mesh file holds once read and repaired.
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "prehensile/core/object/mesh.hpp"

namespace prehensile::cli {
namespace {

const char* kObjectHelp =
    "usage: prehensile-cli object info MESH [--scale S | --unit U]\n"
    "\n"
    "  Reads a mesh (STL, OBJ, PLY, OFF, glTF, COLLADA, 3DS and the other formats assimp\n"
    "  reads), welds and cleans it as a problem file's mesh object would, and prints its\n"
    "  triangles, bounds, watertightness, volume and what the repair changed.\n"
    "  --scale S   multiply the file's coordinates by S\n"
    "  --unit U    the file's unit (m, cm, mm, um, in, ft); sizes are then printed in mm\n"
    "\n"
    "exit status: 0 read, 2 unreadable file or bad arguments.\n";

int usageError(const std::string& message) {
  std::fprintf(stderr, "prehensile-cli object: %s\n(see prehensile-cli help object)\n",
               message.c_str());
  return 2;
}

int runObject(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kObjectHelp, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] != "info") return usageError("unknown sub-command '" + args[0] + "' (known: info)");
  std::string file;
  MeshImportOptions options;
  bool scaled = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if ((a == "--scale" || a == "--unit") && i + 1 < args.size()) {
      if (scaled) return usageError("give --scale or --unit, once");
      scaled = true;
      const std::string& v = args[++i];
      if (a == "--unit") {
        const auto metres = lengthUnitInMetres(v);
        if (!metres) return usageError("unknown unit '" + v + "' (m, cm, mm, um, in, ft)");
        options.scale = *metres / 0.001;
      } else {
        try {
          std::size_t used = 0;
          options.scale = std::stod(v, &used);
          if (used != v.size() || !(options.scale > 0.0)) throw std::invalid_argument(v);
        } catch (const std::exception&) {
          return usageError("--scale needs a positive number, got '" + v + "'");
        }
      }
    } else if (!a.empty() && a[0] == '-') {
      return usageError("unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return usageError("one mesh file only");
    }
  }
  if (file.empty()) return usageError("no mesh file given");
  try {
    const auto t0 = std::chrono::steady_clock::now();
    MeshRepairReport repair;
    const Mesh mesh = loadMesh(file, options, &repair);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const MeshStats s = meshStats(mesh);
    const Eigen::Vector3d lo = s.bounds.min(), hi = s.bounds.max(), size = hi - lo;
    std::printf("file:         %s\n", file.c_str());
    std::printf("triangles:    %zu (of %zu read)\n", s.triangles, repair.input_triangles);
    std::printf("vertices:     %zu\n", s.vertices);
    std::printf("bounds:       [%g, %g, %g] .. [%g, %g, %g]\n", lo.x(), lo.y(), lo.z(), hi.x(),
                hi.y(), hi.z());
    std::printf("size:         %g x %g x %g\n", size.x(), size.y(), size.z());
    std::printf("shells:       %zu\n", s.components);
    std::printf("watertight:   %s", s.watertight ? "yes" : "no");
    if (!s.watertight) {
      std::printf(" (%zu boundary edges, %zu non-manifold edges%s)", s.boundary_edges,
                  s.non_manifold_edges, repair.orientable ? "" : ", not orientable");
    }
    std::printf("\n");
    std::printf("volume:       %g%s\n", s.volume,
                s.watertight ? "" : " (not closed: not meaningful)");
    std::printf("area:         %g\n", s.area);
    std::printf(
        "repairs:      %zu vertices merged, %zu degenerate and %zu duplicate faces "
        "dropped, %zu faces reoriented\n",
        repair.merged_vertices, repair.degenerate_faces, repair.duplicate_faces,
        repair.flipped_faces);
    std::printf("load time:    %.0f ms\n", ms);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli object: %s\n", e.what());
    return 2;
  }
}

const CommandRegistration kRegistration{"object", "inspect a mesh object file (object info FILE)",
                                        40, &runObject};

}  // namespace
}  // namespace prehensile::cli
