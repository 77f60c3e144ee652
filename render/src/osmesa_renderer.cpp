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

}  // namespace

struct OsMesaContext::Impl {
  std::vector<unsigned char> dummy = std::vector<unsigned char>(4 * kDummySize * kDummySize);
  OSMesaContext context = nullptr;
};

OsMesaContext::OsMesaContext() : impl_(std::make_unique<Impl>()) {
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
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error("OSMesa cannot create an OpenGL 3.3 core context");
  }
  try {
    makeCurrent();
  } catch (...) {
    OSMesaDestroyContext(impl_->context);
    throw;
  }
}

OsMesaContext::~OsMesaContext() { OSMesaDestroyContext(impl_->context); }

void OsMesaContext::makeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, kDummySize,
                         kDummySize)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

void* OsMesaContext::procAddress(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

namespace {

class OsMesaRenderer final : public Renderer {
 public:
  explicit OsMesaRenderer(const OsMesaRendererOptions& options)
      : options_(options), gl_(std::make_unique<GlSceneRenderer>(&OsMesaContext::procAddress)) {}

  ~OsMesaRenderer() override {
    // GL objects are freed while their context is current (when it cannot be made current,
    // the deletions do nothing and the context's destruction frees them).
    try {
      context_.makeCurrent();
    } catch (const std::exception&) {
    }
    gl_.reset();
  }
  OsMesaRenderer(const OsMesaRenderer&) = delete;
  OsMesaRenderer& operator=(const OsMesaRenderer&) = delete;

 private:
  Image doRender(const Scene& scene, int width, int height) override {
    context_.makeCurrent();  // Another renderer may have taken this thread's current context.
    return gl_->renderToImage(scene, width, height, options_.samples, options_.supersample);
  }

  std::string doDescription() const override { return "OSMesa: " + gl_->description(); }

  OsMesaRendererOptions options_;
  OsMesaContext context_;  // Made (and current) before gl_, destroyed after it.
  std::unique_ptr<GlSceneRenderer> gl_;
};

}  // namespace

std::unique_ptr<Renderer> makeOsMesaRenderer(const OsMesaRendererOptions& options) {
  return std::make_unique<OsMesaRenderer>(options);
}

}  // namespace prehensile::render
