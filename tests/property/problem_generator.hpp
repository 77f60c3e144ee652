#pragma once
// A seeded generator of random, valid grasp synthesis problems ("prehensile-problem/1") for the
// solver property runner (property_runner.cpp). Every problem it makes is meant to be accepted
// by readProblemFile: a problem the reader refuses is a bug of the generator (or of the
// reader), and the runner reports it as such.
//
// What it draws (docs/fuzzing.md, "Solver properties", has the ranges):
//  - a hand: the shipped planar two-finger hand, the SAH and the Barrett-like hand (by
//    sidecar path or by plugin id), the data-only barrett_bh_inner, the one-finger test
//    hand tests/data/hands/mini, and less often the 16-dof allegro_class (in metres, slow);
//    sometimes a millimetre hand rescaled to metres (a URDF and a sidecar written beside the
//    problem);
//  - an object for it: an ellipse for planar hands; an ellipsoid, sphere, capped cylinder,
//    superquadric or a mesh it writes itself (a box, a bent tube, a concave cup; OBJ or ASCII
//    STL, in the hand's unit or another one) for spatial hands, small enough to sit in the
//    hand or large beside the palm;
//  - a non-empty subset of the fingers, in any order, each with a contact model (PC, PCWF,
//    SF), friction, springs, alignment, a fixed point or the pad, a region (the whole patch
//    or a part of it);
//  - joint stiffness, torque limits, an external wrench (gravity of a mass at an offset),
//    palm bounds, the solver method and staging.
// Given (seed, index) the text and the files are always the same.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prehensile::property {

struct GeneratorOptions {
  int starts = 2;  ///< solver.starts written into each problem.
  /// The repository: the hands' sidecars and URDFs are read from it (for the rescaled hands).
  std::filesystem::path repo_root;
};

/// A file the problem needs beside it (a mesh, a rescaled hand).
struct GeneratedFile {
  std::string name;  ///< File name, relative to the problem's folder.
  std::string text;
};

struct GeneratedProblem {
  std::string name;     ///< e.g. "s1-i42".
  std::string json;     ///< The problem file's text.
  std::string summary;  ///< One line: hand, object, contacts, what was drawn.
  std::vector<GeneratedFile> files;
};

/// Problem `index` of the sequence seeded by `seed`. Hand sidecars and the hands' URDFs are
/// named relative to the repository root (ProblemSearchPaths with the root finds them).
GeneratedProblem generateProblem(std::uint64_t seed, std::uint64_t index,
                                 const GeneratorOptions& options = {});

/// Writes problem.json and its files into `folder` (created). @return problem.json's path.
std::filesystem::path writeProblem(const GeneratedProblem& problem,
                                   const std::filesystem::path& folder);

}  // namespace prehensile::property
