// prehensile-cli hand import: a first sidecar (and a problem to try it on) for a URDF hand.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "hand_show.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/kinematics/hand_import.hpp"

namespace prehensile::cli {
namespace {

const char* kHandHelp =
    "usage: prehensile-cli hand import ROBOT.urdf --out DIR [options]\n"
    "       prehensile-cli hand show ID|SIDECAR --out PNG [--posture zero|open|mid|closed|\n"
    "                                  J=RAD,...] [--view iso|front|side|top] [--size WxH]\n"
    "                                  [--plugin-path DIR]...\n"
    "\n"
    "show draws the hand alone at a posture, with its link frames (x red, y green, z blue;\n"
    "the fingertips' longer), each fingertip's contact point and normal, and its pad. An ID\n"
    "is looked up among the hands `prehensile-cli hands` lists (--plugin-path as there).\n"
    "\n"
    "Writes DIR/NAME.hand.json, a sidecar guessed from the URDF (fingers: the leaf links\n"
    "moved by a revolute joint; each tip's contact point, normal and pad from its geometry;\n"
    "the length unit from the hand's size; default joint stiffness and torque limits, the\n"
    "URDF's effort as the maximum where given), and DIR/NAME_sphere.json, a problem that\n"
    "pinches a sphere sized to the hand with every finger. Prints what it guessed. The\n"
    "sidecar is loaded back before the command ends, so a written one always loads.\n"
    "\n"
    "  --out DIR            where the files go (made if missing)\n"
    "  --name NAME          the hand's name (default: the URDF file's name)\n"
    "  --unit m|cm|mm       the URDF's length unit (default: guessed)\n"
    "  --package-path NAME=DIR  where the URDF's package://NAME/ meshes are (repeatable)\n"
    "\n"
    "exit status: 0 written, 2 bad input (nothing written).\n";

int usageError(const std::string& message) {
  std::fprintf(stderr, "prehensile-cli hand: %s\n(see prehensile-cli help hand)\n",
               message.c_str());
  return 2;
}

int runHand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kHandHelp, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "show") {
#ifdef PREHENSILE_HAS_RENDER
    return runHandShow({args.begin() + 1, args.end()});
#else
    std::fputs("prehensile-cli hand show: this build has no renderer (OSMesa was not found)\n",
               stderr);
    return 2;
#endif
  }
  if (args[0] != "import")
    return usageError("unknown sub-command '" + args[0] + "' (import, show)");
  std::string urdf, out;
  HandImportOptions options;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--out" || arg == "--name" || arg == "--unit" || arg == "--package-path") {
      if (i + 1 >= args.size()) return usageError(arg + " needs a value");
      const std::string v = args[++i];
      if (arg == "--out") out = v;
      if (arg == "--name") options.name = v;
      if (arg == "--unit") {
        if (v != "m" && v != "cm" && v != "mm")
          return usageError("--unit expects m, cm or mm, got '" + v + "'");
        options.length_unit = v;
      }
      if (arg == "--package-path") {
        std::string error;
        if (!addPackagePath(v, options.packages, error)) return usageError(error);
      }
    } else if (arg == "--help" || arg == "-h") {
      std::fputs(kHandHelp, stdout);
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return usageError("unknown option '" + arg + "'");
    } else if (urdf.empty()) {
      urdf = arg;
    } else {
      return usageError("more than one URDF given ('" + urdf + "', '" + arg + "')");
    }
  }
  if (urdf.empty()) return usageError("give the URDF to import");
  if (out.empty()) return usageError("give --out DIR");
  namespace fs = std::filesystem;
  try {
    fs::create_directories(out);
    const ImportedHand hand = importHand(urdf, out, options);
    const fs::path sidecar = fs::path(out) / (hand.name + ".hand.json");
    const fs::path problem = fs::path(out) / (hand.name + "_sphere.json");
    writeFileAtomically(sidecar, hand.sidecar_json);
    try {
      (void)loadHand(sidecar, options.packages);
    } catch (const std::exception& e) {
      fs::remove(sidecar);
      throw std::runtime_error(std::string("the guessed sidecar does not load: ") + e.what());
    }
    writeFileAtomically(problem, hand.problem_json);
    for (const std::string& note : hand.notes) std::printf("- %s\n", note.c_str());
    std::printf("wrote %s\n      %s\nnext: prehensile-cli solve %s\n", sidecar.string().c_str(),
                problem.string().c_str(), problem.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli hand import: %s\n", e.what());
    return 2;
  }
}

const CommandRegistration kHand{"hand", "import a URDF hand (a sidecar to start from), or draw one",
                                35, &runHand};

}  // namespace
}  // namespace prehensile::cli
