#pragma once
// The OpenGL 3.3 core drawing of a Scene, independent of who made the context: OSMesa
// (renderer.hpp) or a GUI toolkit's widget (pass its context's get-proc-address function).
// It includes no GL header; every entry point comes from the get-proc-address callback.
//
// Retained: setScene() sends a scene's meshes and lines to GPU buffers once, and each draw()
// only issues draw calls, so a camera moving about a big scene does not upload it again. A
// mesh equal to one of the previous scene keeps its buffers, so a new grasp over a big object
// uploads only the hand. Meshes above kCoarseTriangles also get a coarse copy (vertex
// clustering), drawn instead while the caller says the camera moves (setInteractive()).

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "prehensile/render/camera.hpp"
#include "prehensile/render/image.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {

/// Returns the address of a GL function by name ("glDrawElements"), or nullptr.
using GlProcAddress = std::function<void*(const char* name)>;

class GlSceneRenderer {
 public:
  /// Meshes with more triangles than this get a coarse copy for interactive frames.
  static constexpr std::size_t kCoarseTriangles = 20000;

  /// Resolves the GL functions and compiles the shaders.
  /// @pre a GL 3.3 core (or compatible) context is current on this thread, and stays the
  /// context of every later call (GL objects belong to it).
  /// @throws std::runtime_error naming missing functions or shader compile errors.
  explicit GlSceneRenderer(const GlProcAddress& get_proc_address);
  /// @pre the context is current (the GL objects are deleted).
  ~GlSceneRenderer();
  GlSceneRenderer(const GlSceneRenderer&) = delete;
  GlSceneRenderer& operator=(const GlSceneRenderer&) = delete;
  GlSceneRenderer(GlSceneRenderer&&) noexcept;
  GlSceneRenderer& operator=(GlSceneRenderer&&) noexcept;

  /// Keeps `scene` for the following draws: its meshes and lines go to GPU buffers (meshes
  /// equal to one of the previous scene's keep theirs), the rest is copied.
  /// @pre the context is current. @throws std::runtime_error on a GL error.
  void setScene(const Scene& scene);
  /// True once setScene() has been called.
  bool hasScene() const;

  /// Draws the kept scene as `camera` sees it (clip distances left at 0 are fitted to the
  /// scene) into `framebuffer` (0: the default one; or a toolkit's framebuffer object),
  /// viewport width x height, clearing it to the scene's background. Multisampling is
  /// whatever that framebuffer has. Nothing happens when width or height is below 1.
  /// @pre the context is current and hasScene(). @throws std::runtime_error on a GL error.
  void draw(const Camera& camera, int width, int height, unsigned framebuffer);
  /// setScene(scene), then draw() with the scene's own camera: sceneCamera(scene, w, h).
  void draw(const Scene& scene, int width, int height, unsigned framebuffer);

  /// Draws the kept scene as `camera` sees it into an internal multisampled framebuffer (or a
  /// supersampled one when the context has no MSAA), resolves it and reads it back, rows
  /// top-down. No legend (see drawLegend()). Full meshes, never the coarse copies. The
  /// framebuffer bindings are as before the call when it returns.
  /// @pre the context is current, hasScene(), 1 <= width, height <= the GL renderbuffer limit.
  /// @throws std::runtime_error when the picture exceeds the GL limits or on a GL error.
  Image renderToImage(const Camera& camera, int width, int height, int samples = 4,
                      int supersample = 2);
  /// setScene(scene), then renderToImage() with the scene's own camera at the drawn size.
  Image renderToImage(const Scene& scene, int width, int height, int samples = 4,
                      int supersample = 2);

  /// While true, draw() draws the coarse copies of big meshes (a moving camera).
  void setInteractive(bool interactive);
  bool interactive() const;

  /// Mesa's software rasterisers (llvmpipe, softpipe) draw from buffers uploaded in the same
  /// frame about twice as fast as from buffers kept from earlier frames, so on them draw()
  /// uploads the full meshes again before each frame at rest (a mesh setScene() has just
  /// uploaded is not sent twice). On by default on those rasterisers only.
  void setUploadEachFrame(bool upload_each_frame);
  bool uploadsEachFrame() const;

  /// Bytes sent to the GPU by the last setScene() (0 when every mesh was kept).
  std::size_t lastUploadBytes() const;

  /// GL_RENDERER, GL_VERSION and, after a renderToImage(), the antialiasing it used.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prehensile::render
