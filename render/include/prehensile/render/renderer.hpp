#pragma once
// Offscreen renderers of a Scene to an Image. Backends sit behind the non-virtual render()
// and are made by one factory each (makeOsMesaRenderer() here).

#include <memory>
#include <string>

#include "prehensile/render/image.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {

inline constexpr int kMinImageSize = 16;
inline constexpr int kMaxImageSize = 8192;

class Renderer {
 public:
  virtual ~Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) = delete;
  Renderer& operator=(Renderer&&) = delete;

  /// Draws the scene (and its legend) into a width x height RGBA picture. The output depends
  /// only on the scene and the size (same scene, same size, same pixels).
  /// @throws std::invalid_argument when width or height is outside [16, 8192].
  /// @throws std::runtime_error when the backend fails (GL errors, out of memory).
  Image render(const Scene& scene, int width, int height);

  /// What the backend runs on, e.g. "OSMesa: llvmpipe (LLVM 15, 256 bits), 4.5 (Core
  /// Profile) Mesa 22.3.6, 4x MSAA".
  std::string description() const { return doDescription(); }

 protected:
  Renderer() = default;

 private:
  virtual Image doRender(const Scene& scene, int width, int height) = 0;
  virtual std::string doDescription() const = 0;
};

struct OsMesaRendererOptions {
  /// Multisample count wanted; clamped to GL_MAX_SAMPLES. When the context offers fewer than
  /// 2, the renderer draws at supersample x the size and averages instead.
  int samples = 4;
  int supersample = 2;
};

/// A headless renderer: an OpenGL 3.3 core context from OSMesa (software, llvmpipe), every GL
/// function resolved through OSMesaGetProcAddress. Not thread-safe: one renderer per thread.
/// @throws std::runtime_error when OSMesa cannot create a 3.3 core context.
std::unique_ptr<Renderer> makeOsMesaRenderer(const OsMesaRendererOptions& options = {});

/// An OpenGL 3.3 core context from OSMesa (software, llvmpipe), for drawing with
/// GlSceneRenderer without a display: the one makeOsMesaRenderer() draws with.
class OsMesaContext {
 public:
  /// Creates the context and makes it current on this thread.
  /// @throws std::runtime_error when OSMesa cannot create a 3.3 core context.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes it current on this thread (drawing goes to framebuffer objects; the context's own
  /// buffer is a 16x16 stand-in). @throws std::runtime_error when OSMesa refuses.
  void makeCurrent();
  /// The address of a GL function by name, for GlSceneRenderer (OSMesaGetProcAddress).
  static void* procAddress(const char* name);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Draws the legend of `scene` into the top-left corner of `image` (render() does this).
void drawLegend(const Scene& scene, Image& image);

}  // namespace prehensile::render
