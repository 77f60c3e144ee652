#pragma once
// The 3D view's drawing: the same shaders, lighting, ordering and blending as
// render::GlSceneRenderer (so the view matches `prehensile-cli render`), but retained: a
// scene's meshes and lines go to GPU buffers once, in setScene(), and a frame only issues
// draw calls. GlSceneRenderer uploads and frees every mesh on every frame, which at 100k
// triangles costs more than the drawing itself. A mesh identical to one of the previous
// scene keeps its buffers, so a new grasp over a big object re-uploads only the hand.
// Meshes above kCoarseTriangles also get a coarse copy (vertex clustering), drawn instead while
// the camera moves (setInteractive), so that orbiting a big mesh stays smooth on software GL.
// On Mesa's software rasterisers the buffers are uploaded again before each frame, which
// measures faster there (see docs/workbench.md); PREHENSILE_VIEW_KEEP_BUFFERS=1 turns that off
// and PREHENSILE_VIEW_UPLOAD_EACH_FRAME=1 forces it.

#include <QOpenGLFunctions_3_3_Core>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/render/camera.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::gui {

class ViewRenderer {
 public:
  static constexpr std::size_t kCoarseTriangles = 20000;

  /// Compiles the shaders. @pre `gl`'s context is current (and stays the same one).
  /// @throws std::runtime_error on a shader error.
  explicit ViewRenderer(QOpenGLFunctions_3_3_Core* gl);
  /// @pre the context is current.
  ~ViewRenderer();
  ViewRenderer(const ViewRenderer&) = delete;
  ViewRenderer& operator=(const ViewRenderer&) = delete;

  /// Uploads the scene's geometry (the scene is copied; its camera is ignored). @pre current.
  void setScene(const render::Scene& scene);
  /// Draws the last scene with this camera (clip distances fitted to the scene when 0) into
  /// `framebuffer`, viewport width x height. @pre current.
  /// @throws std::runtime_error on a GL error.
  void draw(const render::Camera& camera, int width, int height, unsigned framebuffer);

  /// Draw coarse copies of big meshes (while the camera moves).
  void setInteractive(bool interactive) { interactive_ = interactive; }
  bool interactive() const { return interactive_; }

  /// True when meshes are uploaded before every frame (software rasterisers).
  bool uploadsEachFrame() const;
  /// GL_RENDERER and GL_VERSION.
  std::string description() const;
  /// Bytes sent to the GPU by the last setScene() (0 when every mesh was reused).
  std::size_t lastUploadBytes() const { return last_upload_bytes_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t last_upload_bytes_ = 0;
  bool interactive_ = false;
};

/// A coarser copy of `mesh` with about `target_triangles` faces: vertices clustered on a grid
/// over its box (positions averaged, normals summed), collapsed faces dropped.
render::Mesh coarseMesh(const render::Mesh& mesh, std::size_t target_triangles);

}  // namespace prehensile::gui
