#pragma once
// An independent geometric check of solution files ("prehensile-solution/1"): does any part
// of the hand pass through the object, or through itself? From the file and the hand's URDF
// alone (the checkers' own URDF reading and forward kinematics, support/urdf_model.hpp), FCL
// on the exact collision shapes, and its own object geometry and mesh reading: it shares no
// code with core's kinematics, objects or clearance, so that a bug there cannot hide here.
//
// What is measured, per feasible solution:
//  - hand vs object at q_touching: every collision shape of every link, except, for a
//    contact at a fixed fingertip point (no "beta"), the tip link's geometry near the contact
//    point (the exclusion below); a rounded-pad contact ("beta") touches tangentially, so its
//    tip counts whole (only a ball of the tolerance around the contact is left out);
//  - hand vs object at q_grasping: every shape except the contacts' tip links, which the
//    contact springs push in (they stand for the pad's indentation, kinestatic-model.md (3));
//  - self-collision at q_touching and q_grasping: links of different fingers, and finger
//    links vs the palm, except pairs adjacent in the tree (fixed joints merge links) and pairs
//    that already overlap at the zero configuration clamped into the joint limits.
//
// The exclusion radius is max(2 r_tip, |local_point| / 4), r_tip the largest radius of the
// tip link's cylinders and spheres. The geometry left out is the part of the shape whose axis
// lies within that radius of the contact point: spheres whose centre does, the pieces of a
// cylinder's (a box's longest) axis that do, mesh triangles whose centroid does.
//
// Distances: FCL decides whether two shapes overlap (collide) and gives their distance when
// apart (GJK, exact). FCL's signed distance is not used: Debian's libfcl 0.7 aborts on an
// assertion in its EPA for some primitive pairs (a phalanx against a cylinder object), and
// is unreliable with meshes. The penetration depth of an overlapping pair is the checker's
// own:
//  - two convex shapes (box, sphere, cylinder, ellipsoid, the elliptic prism of a planar
//    object, a closed mesh with no vertex beyond any face's plane): exact, the distance from
//    the origin to the boundary of their Minkowski difference, minimised over directions from
//    their support functions;
//  - otherwise (non-convex meshes, a tessellated superquadric): an estimate.
//    Surface samples of each shape that lie inside the other (a winding-number ray test for
//    meshes, formulas otherwise; the overlap's bounding box only), the largest distance from
//    such a sample to the other's surface, refined 8 times finer around the deepest sample.
//    It is a lower bound of the true depth, exact when a face, an edge or a vertex of one is
//    the deepest part inside the other (a phalanx or a palm face pressed into a surface); it
//    falls short when no single point is as deep as the whole overlap (a palm sunk 25 mm
//    across a box's edge reads about 16, a wall thinner than the shape it crosses reads as
//    the depth of its deeper side). With no crossing surfaces, a shape wholly inside the
//    other is caught by testing one of its points.

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace prehensile::checker {

struct GeometryOptions {
  /// Penetration depth above which a failure is reported, in the hand's length unit.
  /// Negative: 1e-3 of the hand's size (the largest extent of the bounding box of its
  /// collision geometry at the zero configuration).
  double tolerance = -1.0;
  /// Spacing of the surface samples of the depth estimate (mesh pairs). Negative: 1/20 of
  /// the smaller shape's smallest dimension, at least a quarter of the tolerance.
  double sample_spacing = -1.0;
  /// Exact depths for closed convex meshes (a box), from their vertices; false: the sample
  /// estimate for every mesh (to test the estimate).
  bool convex_meshes = true;
};

/// One penetration beyond the tolerance, or a file that cannot be checked (`check` "file").
struct GeometryFailure {
  int solution = -1;   ///< Index in the file's "solutions"; -1 for the file itself.
  std::string check;   ///< "hand-object touching", "hand-object grasping",
                       ///< "self-collision touching", "self-collision grasping", "file".
  std::string link;    ///< The hand link (the first link of a self-collision pair).
  std::string other;   ///< "object", or the second link of a self-collision pair.
  double depth = 0.0;  ///< Penetration depth (hand length unit).
  double tolerance = 0.0;
  std::string detail;
};

inline constexpr double kNoGeometry = std::numeric_limits<double>::infinity();

/// A link's smallest signed distance to the object (negative: penetration); kNoGeometry
/// when nothing of the link is counted in that configuration.
struct LinkDistance {
  std::string link;
  double touching = kNoGeometry;
  double grasping = kNoGeometry;
};

struct SolutionGeometry {
  int solution = -1;
  double min_touching = kNoGeometry;  ///< Hand vs object at q_touching.
  std::string link_touching;
  double min_grasping = kNoGeometry;  ///< Hand vs object at q_grasping.
  std::string link_grasping;
  double min_self = kNoGeometry;  ///< Smallest self distance over both configurations.
  std::string self_link_a, self_link_b, self_configuration;
  std::vector<LinkDistance> links;
  std::vector<GeometryFailure> failures;
};

struct GeometryReport {
  double hand_size = 0.0;
  double tolerance = 0.0;
  /// Link pairs of the self-collision check (after the exclusions), "a|b".
  std::vector<std::string> self_pairs;
  std::vector<SolutionGeometry> solutions;  ///< The feasible solutions, in file order.
  std::vector<GeometryFailure> failures;    ///< Every failure, file errors included.
};

/// Checks every feasible solution of `solution`. hand.description and a mesh object's
/// file are taken relative to `repo_root` when relative (a mesh file also beside the
/// solution file); mesh URIs in the URDF relative to the URDF's folder.
GeometryReport checkSolutionGeometry(const std::filesystem::path& solution,
                                     const std::filesystem::path& repo_root,
                                     const GeometryOptions& options = {});

/// One line per solution (smallest distances and their links), then one per failure.
std::string formatGeometryReport(const GeometryReport& report);

}  // namespace prehensile::checker
