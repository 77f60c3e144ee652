// The OSMesa backend. GL/osmesa.h pulls in GL/gl.h, so this file makes no GL call itself:
// it creates the context and hands OSMesaGetProcAddress to GlSceneRenderer.
#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "prehensile/render/gl_scene_renderer.hpp"
#include "prehensile/render/renderer.hpp"

namespace prehensile::render {

namespace {

// Drawing goes to framebuffer objects; OSMesa only needs some buffer to make the context
// current.
constexpr int kDummySize = 16;

class OsMesaRenderer final : public Renderer {
 public:
  explicit OsMesaRenderer(const OsMesaRendererOptions& options)
      : options_(options), dummy_(4 * kDummySize * kDummySize) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) {
      throw std::runtime_error("OSMesa cannot create an OpenGL 3.3 core context");
    }
    try {
      makeCurrent();
      gl_ = std::make_unique<GlSceneRenderer>(
          [](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); });
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }

  ~OsMesaRenderer() override {
    // GL objects are freed while their context is current.
    if (OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize)) {
      gl_.reset();
    }
    OSMesaDestroyContext(context_);
  }

 private:
  void makeCurrent() {
    if (!OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

  Image doRender(const Scene& scene, int width, int height) override {
    makeCurrent();  // Another renderer may have taken this thread's current context.
    return gl_->renderToImage(scene, width, height, options_.samples, options_.supersample);
  }

  std::string doDescription() const override { return "OSMesa: " + gl_->description(); }

  OsMesaRendererOptions options_;
  std::vector<unsigned char> dummy_;
  OSMesaContext context_ = nullptr;
  std::unique_ptr<GlSceneRenderer> gl_;
};

}  // namespace

std::unique_ptr<Renderer> makeOsMesaRenderer(const OsMesaRendererOptions& options) {
  return std::make_unique<OsMesaRenderer>(options);
}

}  // namespace prehensile::render
