#pragma once
// A scene to draw, as plain data: meshes placed by per-instance transforms, line segments,
// arrows, point markers, a legend and a camera. Renderers only read it, so one Scene can be
// drawn at several sizes and views.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "prehensile/render/camera.hpp"

namespace prehensile::render {

/// Linear RGBA in [0, 1]. Alpha < 1 makes a mesh translucent (drawn after the opaque ones).
struct Color {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;

  bool operator==(const Color&) const = default;
};

/// Triangle geometry in the mesh's own frame. Normals per vertex (same count as positions);
/// a box has separate vertices per face so that its faces shade flat.
struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint32_t> indices;  ///< Three per triangle, counter-clockwise outside.

  std::size_t triangleCount() const { return indices.size() / 3; }
};

/// A mesh's vertices as the GL front ends upload them: position then normal, six floats a
/// vertex, and the centre of their bounding box (for sorting translucent meshes by depth).
struct InterleavedVertices {
  std::vector<float> data;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
};

/// Empty when the mesh has no vertices or its normals do not match its positions.
InterleavedVertices interleavedVertices(const Mesh& mesh);

/// One placement of a mesh.
struct MeshInstance {
  int mesh = -1;  ///< Index into Scene::meshes.
  /// Mesh frame in the world. Affine (not only rigid) so unit primitives can be scaled.
  Eigen::Affine3d X_WM = Eigen::Affine3d::Identity();
  Color color;
  bool lit = true;    ///< false: flat colour, no shading (for markers and tests).
  std::string group;  ///< What it shows ("touching", "object", ...), for callers and tests.
  int link = -1;      ///< The hand link it draws (0: the palm), or -1.
};

/// Thin line segments of one colour (grids, outlines), drawn with depth test.
struct LineSet {
  std::vector<Eigen::Vector3d> points;  ///< Segment i joins points[2i] and points[2i+1].
  Color color;
  float width_px = 1.0f;  ///< Clamped to what the GL implementation supports.
  /// false: ignored when a preset camera frames the scene (a ground grid should not shrink
  /// the subject), though it still sets the clip distances.
  bool affects_framing = true;
};

/// A shaded 3D arrow from `from` to `to` (the head ends at `to`).
struct Arrow {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::UnitX();
  double shaft_radius = 0.01;  ///< Scene length unit; the head is 2.2x wider.
  Color color;
};

/// A sphere marker.
struct PointMarker {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius = 0.01;  ///< Scene length unit.
  Color color;
};

struct LegendEntry {
  std::string label;  ///< Printable ASCII; other characters are drawn as '?'.
  Color color;
};

/// A value within its range, drawn as a bar under the legend's entries (e.g. a synergy
/// coordinate z_i within [z_lower_i, z_upper_i]): the range is the bar's track, filled from
/// zero (or the nearer end, when zero lies outside the range) to the value.
struct LegendBar {
  std::string label;  ///< Printable ASCII, as LegendEntry::label.
  double value = 0.0;
  double lower = 0.0, upper = 1.0;
  Color color;
};

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<MeshInstance> instances;
  std::vector<LineSet> lines;
  std::vector<Arrow> arrows;
  std::vector<PointMarker> points;
  std::vector<LegendEntry> legend;     ///< Drawn in the top-left corner, in order.
  std::vector<LegendBar> legend_bars;  ///< In the legend's panel, under its entries.
  Color background{1.0f, 1.0f, 1.0f, 1.0f};
  CameraSpec camera;

  /// Appends a mesh and returns its index.
  int addMesh(Mesh mesh);
};

/// Points a preset camera frames: every transformed mesh vertex, arrow end and marker extent,
/// and line points with affects_framing.
std::vector<Eigen::Vector3d> framingPoints(const Scene& scene);
/// Box around everything drawn (framed or not).
Bounds sceneBounds(const Scene& scene);
/// A pixel rectangle (x, y from the top-left corner).
struct PixelBox {
  int x = 0, y = 0, width = 0, height = 0;
};

/// Where the legend goes in a width x height picture (empty box when there is no legend).
PixelBox legendBox(const Scene& scene, int width, int height);

/// The camera a renderer uses for this scene at this picture size. Presets frame the subject
/// in the whole picture, or beside or below the legend when it would otherwise cover part of
/// the subject, whichever shows the subject larger.
/// @throws std::invalid_argument when the scene is empty and has no explicit camera pose.
Camera sceneCamera(const Scene& scene, int width, int height);

}  // namespace prehensile::render
