// `prehensile-cli render`: draw one solution of a solution file to a PNG, headless (OSMesa).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/render/image.hpp"
#include "prehensile/render/renderer.hpp"
#include "prehensile/render/scene_builder.hpp"

namespace prehensile::cli {
namespace {

namespace pr = prehensile::render;

const char* kRenderHelp =
    "usage: prehensile-cli render SOL.json --out grasp.png [options]\n"
    "\n"
    "  --out PNG            the picture to write\n"
    "  --size WxH           picture size in pixels, 16..8192 each (default 1280x960)\n"
    "  --view V             front, side, top, iso, grasp (the direction, near the one from\n"
    "                       the object's side towards the palm and above at an angle, that\n"
    "                       shows the most contacts and fingertips past the palm and the\n"
    "                       object), or all (a 2x2 sheet of the first four); default grasp\n"
    "                       (top for a planar hand)\n"
    "  --show LIST          configurations to draw, comma-separated from touching,grasping,\n"
    "                       reference (default all three: black, green, blue)\n"
    "  --solution K         which solution of the file, 0 = best (default 0), or best-attempt:\n"
    "                       the closest attempt of a search with no feasible grasp (the\n"
    "                       default for such a file)\n"
    "  --no-cones           no friction cones\n"
    "  --no-forces          no contact force arrows\n"
    "  --time               print the render time\n"
    "\n"
    "exit status: 0 written, 1 rendering or writing the picture failed, 2 bad input.\n";

int usageError(const std::string& message) {
  std::fprintf(stderr, "prehensile-cli render: %s\n(see prehensile-cli help render)\n",
               message.c_str());
  return 2;
}

bool parseSize(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  try {
    std::size_t used_w = 0, used_h = 0;
    const std::string w = text.substr(0, x), h = text.substr(x + 1);
    width = std::stoi(w, &used_w);
    height = std::stoi(h, &used_h);
    return used_w == w.size() && used_h == h.size() && !w.empty() && !h.empty();
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

}  // namespace

int runRender(const std::vector<std::string>& args) {
  std::string solution_path, out;
  std::string size_text = "1280x960", view_text, show_text;
  std::string solution_text;  // empty: 0, or the best attempt of a file with no feasible grasp
  bool cones = true, forces = true, timing = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kRenderHelp, stdout);
      return 0;
    } else if (arg == "--no-cones") {
      cones = false;
    } else if (arg == "--no-forces") {
      forces = false;
    } else if (arg == "--time") {
      timing = true;
    } else if (arg == "--out" || arg == "--size" || arg == "--view" || arg == "--show" ||
               arg == "--solution") {
      if (i + 1 >= args.size()) return usageError(arg + " needs a value");
      const std::string& v = args[++i];
      if (arg == "--out") out = v;
      if (arg == "--size") size_text = v;
      if (arg == "--view") view_text = v;
      if (arg == "--show") show_text = v;
      if (arg == "--solution") solution_text = v;
    } else if (!arg.empty() && arg[0] == '-') {
      return usageError("unknown option '" + arg + "'");
    } else if (solution_path.empty()) {
      solution_path = arg;
    } else {
      return usageError("more than one solution file given ('" + solution_path + "', '" + arg +
                        "')");
    }
  }
  if (solution_path.empty()) return usageError("give a solution file (SOL.json)");
  if (out.empty()) return usageError("give the picture to write with --out grasp.png");

  int width = 0, height = 0;
  if (!parseSize(size_text, width, height)) {
    return usageError("--size expects WxH such as 1280x960, got '" + size_text + "'");
  }
  const bool sheet = view_text == "all";
  for (int v : {width, height}) {
    // A sheet's tiles are half the size each and must still be valid pictures.
    const int lowest = sheet ? 2 * pr::kMinImageSize : pr::kMinImageSize;
    if (v < lowest || v > pr::kMaxImageSize) {
      return usageError("--size " + size_text + ": width and height must be from " +
                        std::to_string(lowest) + " to " + std::to_string(pr::kMaxImageSize) +
                        " pixels");
    }
  }
  std::optional<pr::ViewPreset> view;
  if (!view_text.empty() && !sheet) {
    try {
      view = pr::parseViewPreset(view_text);
    } catch (const std::invalid_argument&) {
      std::string known;
      for (pr::ViewPreset preset : pr::kNamedViewPresets) {
        known += std::string(pr::toString(preset)) + ", ";
      }
      return usageError("unknown view '" + view_text + "' (known: " + known + "all)");
    }
  }
  pr::GraspSceneOptions options;
  options.show_cones = cones;
  options.show_forces = forces;
  if (!show_text.empty()) {
    options.configurations.clear();
    try {
      for (const auto& name : splitCommas(show_text)) {
        options.configurations.push_back(pr::parseHandConfiguration(name));
      }
    } catch (const std::invalid_argument& e) {
      return usageError(std::string("--show: ") + e.what());
    }
  }
  int index = 0;
  const bool best_attempt = solution_text == "best-attempt";
  if (!solution_text.empty() && !best_attempt) {
    try {
      std::size_t used = 0;
      index = std::stoi(solution_text, &used);
      if (used != solution_text.size() || index < 0) throw std::invalid_argument(solution_text);
    } catch (const std::exception&) {
      return usageError("--solution expects a whole number >= 0 or best-attempt, got '" +
                        solution_text + "'");
    }
  }

  SolutionDocument document;
  try {
    document = readSolutionFile(solution_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli render: %s\n", e.what());
    return 2;
  }
  // The best attempt of an infeasible search, when asked for, or when the file has nothing
  // else and no solution was named.
  std::vector<GraspSolution> solutions = document.result.solutions;
  if (best_attempt ||
      (solution_text.empty() && solutions.empty() && document.result.has_best_infeasible)) {
    if (!document.result.has_best_infeasible)
      return usageError(solution_path +
                        " holds no best attempt (its search found feasible grasps)");
    std::fprintf(stderr, "prehensile-cli render: drawing the best attempt of %s (not feasible)\n",
                 solution_path.c_str());
    solutions = {document.result.best_infeasible};
    index = 0;
  }
  if (index >= static_cast<int>(solutions.size())) {
    return usageError("--solution " + std::to_string(index) + " is out of range: " + solution_path +
                      " holds " + std::to_string(solutions.size()) + " solution" +
                      (solutions.size() == 1 ? "" : "s"));
  }
  if (!document.problem.hand) {
    std::fprintf(stderr, "prehensile-cli render: %s names no usable hand\n", solution_path.c_str());
    return 2;
  }

  try {
    const auto start = std::chrono::steady_clock::now();
    auto renderer = pr::makeOsMesaRenderer();
    pr::Image image;
    if (sheet) {
      std::vector<pr::Image> tiles;
      for (pr::ViewPreset preset : pr::kAllViewPresets) {
        options.camera.preset = preset;
        const pr::Scene scene = pr::buildGraspScene(document.problem, solutions[index], options);
        tiles.push_back(renderer->render(scene, width / 2, height / 2));
      }
      // Odd sizes: the 2x2 tiles leave a one-pixel strip, kept white.
      const pr::Image sheet_image = pr::contactSheet(tiles, 2);
      image = pr::Image(width, height, 255, 255, 255);
      for (int y = 0; y < sheet_image.height; ++y) {
        std::copy_n(sheet_image.pixel(0, y), 4 * sheet_image.width, image.pixel(0, y));
      }
    } else {
      options.camera.preset = view.value_or(pr::ViewPreset::kGrasp);
      const pr::Scene scene = pr::buildGraspScene(document.problem, solutions[index], options);
      image = renderer->render(scene, width, height);
    }
    pr::writePng(image, out);
    if (timing) {
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      std::fprintf(stderr, "rendered %dx%d in %.0f ms (%s)\n", image.width, image.height, ms,
                   renderer->description().c_str());
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "prehensile-cli render: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli render: %s\n", e.what());
    return 1;
  }
  return 0;
}

namespace {
const CommandRegistration kRender{"render", "draw a solution file to PNG (headless, OSMesa)", 20,
                                  &runRender};
}  // namespace

}  // namespace prehensile::cli
