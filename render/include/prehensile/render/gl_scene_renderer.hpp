#pragma once
// The OpenGL 3.3 core drawing of a Scene, independent of who made the context: OSMesa
// (renderer.hpp) or a Qt widget (pass QOpenGLContext::getProcAddress). It includes no GL
// header; every entry point comes from the get-proc-address callback.

#include <functional>
#include <memory>
#include <string>

#include "prehensile/render/image.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {

/// Returns the address of a GL function by name ("glDrawElements"), or nullptr.
using GlProcAddress = std::function<void*(const char* name)>;

class GlSceneRenderer {
 public:
  /// Resolves the GL functions and compiles the shaders.
  /// @pre a GL 3.3 core (or compatible) context is current on this thread.
  /// @throws std::runtime_error naming missing functions or shader compile errors.
  explicit GlSceneRenderer(const GlProcAddress& get_proc_address);
  ~GlSceneRenderer();
  GlSceneRenderer(const GlSceneRenderer&) = delete;
  GlSceneRenderer& operator=(const GlSceneRenderer&) = delete;
  GlSceneRenderer(GlSceneRenderer&&) noexcept;
  GlSceneRenderer& operator=(GlSceneRenderer&&) noexcept;

  /// Draws into `framebuffer` (0: the default one), viewport width x height, clearing it to
  /// the scene's background. Multisampling is whatever that framebuffer has.
  /// @pre the same context is current.
  void draw(const Scene& scene, int width, int height, unsigned framebuffer);

  /// Draws into an internal multisampled framebuffer (or a supersampled one when MSAA is not
  /// available) and reads it back, rows top-down. No legend (see drawLegend()).
  /// @pre the same context is current; 1 <= width, height <= the GL renderbuffer limit.
  Image renderToImage(const Scene& scene, int width, int height, int samples = 4,
                      int supersample = 2);

  /// GL_RENDERER, GL_VERSION and the antialiasing used by the last renderToImage().
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prehensile::render
