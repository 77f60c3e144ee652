#pragma once
// An independent checker of solution files ("prehensile-solution/1"). It re-derives every
// constraint of the kinestatic model from the file and the URDF alone: its own URDF reading
// (urdfdom), its own forward kinematics, finite-difference Jacobians and surface formulas.
// It deliberately shares no code with core's kinematics, objects or solver, so that a bug
// there cannot hide itself here.

#include <filesystem>
#include <string>
#include <vector>

namespace prehensile::checker {

/// One violated check. `solution` is the index in the file's "solutions" array, or -1 for a
/// problem with the file itself (unreadable, missing field, unknown object type).
struct CheckFailure {
  int solution = -1;
  std::string constraint;  ///< e.g. "reachability (1)", "friction cone (10)", "file"
  double value = 0.0;      ///< Size of the violation, in the constraint's unit.
  double tolerance = 0.0;  ///< What it was compared with.
  std::string detail;      ///< Which contact/joint and which quantity.
};

/// Objects: the ellipse, circle, ellipsoid, sphere, capped cylinder and superquadric by the
/// checker's own formulas. A mesh's charts are core's own fit, which the checker does not
/// redo: for a mesh the file's contact points and normals are taken as they are (tests check
/// them against the mesh: tests/property/property_checks.cpp), the joint origins' inside test
/// is left to the geometry checker, and the length scale is the mesh's radius about the
/// origin (from the file, through assimp).
/// Checks every solution marked feasible in `solution`. Relative paths in the file
/// (hand.description) are taken relative to `repo_root`. Tolerances are 1e-6 relative to the
/// problem's scales: length L = largest object dimension, force F = largest contact stiffness
/// times L, torque T = largest torque_max; angles and unit vectors 1e-6 absolute.
/// @return the failures; empty when every feasible solution passes.
std::vector<CheckFailure> checkSolutionFile(const std::filesystem::path& solution,
                                            const std::filesystem::path& repo_root);

/// One line per failure, for test messages and the CLI's self-check.
std::string formatFailures(const std::vector<CheckFailure>& failures);

}  // namespace prehensile::checker
