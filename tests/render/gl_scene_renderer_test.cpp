// The retained engine itself, on an OSMesa context of the test's own (as a GUI toolkit would
// hand it one): meshes kept across scenes, drawing into the caller's framebuffer object the
// same picture as into its own, framebuffer bindings left as they were, coarse copies while
// interactive.
#include <GL/glcorearb.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "prehensile/render/gl_scene_renderer.hpp"
#include "prehensile/render/primitives.hpp"
#include "prehensile/render/renderer.hpp"
#include "render_test_support.hpp"

namespace prehensile::render {
namespace {

void* procAddress(const char* name) { return OsMesaContext::procAddress(name); }

template <typename F>
F function(const char* name) {
  F f = reinterpret_cast<F>(procAddress(name));
  if (!f) ADD_FAILURE() << "no " << name;
  return f;
}

// A framebuffer object of the caller's (no multisampling), read back rows top-down.
class CallerFramebuffer {
 public:
  CallerFramebuffer(int width, int height) : width_(width), height_(height) {
    function<PFNGLGENFRAMEBUFFERSPROC>("glGenFramebuffers")(1, &fbo_);
    function<PFNGLGENRENDERBUFFERSPROC>("glGenRenderbuffers")(2, rb_);
    const auto bind = function<PFNGLBINDRENDERBUFFERPROC>("glBindRenderbuffer");
    const auto storage = function<PFNGLRENDERBUFFERSTORAGEPROC>("glRenderbufferStorage");
    bind(GL_RENDERBUFFER, rb_[0]);
    storage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    bind(GL_RENDERBUFFER, rb_[1]);
    storage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    function<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer")(GL_FRAMEBUFFER, fbo_);
    const auto attach = function<PFNGLFRAMEBUFFERRENDERBUFFERPROC>("glFramebufferRenderbuffer");
    attach(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_[0]);
    attach(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_[1]);
  }
  ~CallerFramebuffer() {
    function<PFNGLDELETEFRAMEBUFFERSPROC>("glDeleteFramebuffers")(1, &fbo_);
    function<PFNGLDELETERENDERBUFFERSPROC>("glDeleteRenderbuffers")(2, rb_);
  }
  CallerFramebuffer(const CallerFramebuffer&) = delete;
  CallerFramebuffer& operator=(const CallerFramebuffer&) = delete;
  unsigned handle() const { return fbo_; }

  Image read() const {
    function<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer")(GL_READ_FRAMEBUFFER, fbo_);
    Image image(width_, height_);
    std::vector<std::uint8_t> rows(image.rgba.size());
    function<PFNGLPIXELSTOREIPROC>("glPixelStorei")(GL_PACK_ALIGNMENT, 1);
    function<PFNGLREADPIXELSPROC>("glReadPixels")(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE,
                                                  rows.data());
    const std::size_t row = 4 * static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
      std::copy_n(rows.data() + (height_ - 1 - y) * row, row, image.pixel(0, y));
    }
    return image;
  }

 private:
  int width_, height_;
  GLuint fbo_ = 0, rb_[2] = {0, 0};
};

int boundDrawFramebuffer() {
  GLint bound = -1;
  function<PFNGLGETINTEGERVPROC>("glGetIntegerv")(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  return bound;
}

Scene twoMeshScene(int sphere_segments = 24) {
  Scene scene = test::cubeScene({0.8f, 0.1f, 0.1f, 1.0f}, true, ViewPreset::kIso);
  MeshInstance sphere;
  sphere.mesh = scene.addMesh(makeSphere(0.6, sphere_segments));
  sphere.X_WM.translation() = Eigen::Vector3d(1.2, 0.0, 0.2);
  sphere.color = {0.2f, 0.4f, 0.9f, 0.5f};
  scene.instances.push_back(sphere);
  LineSet line;
  line.points = {Eigen::Vector3d(-1, -1, -0.5), Eigen::Vector3d(2, -1, -0.5)};
  scene.lines.push_back(line);
  return scene;
}

std::size_t differingPixels(const Image& a, const Image& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    n += !std::equal(a.rgba.begin() + i, a.rgba.begin() + i + 4, b.rgba.begin() + i);
  }
  return n;
}

TEST(GlSceneRenderer, KeepsEqualMeshesAcrossScenes) {
  const OsMesaContext context;
  GlSceneRenderer renderer(procAddress);
  EXPECT_FALSE(renderer.hasScene());
  Scene scene = twoMeshScene();
  renderer.setScene(scene);
  EXPECT_TRUE(renderer.hasScene());
  const std::size_t all = renderer.lastUploadBytes();
  const std::size_t line_bytes = 2 * 3 * sizeof(float);
  EXPECT_GT(all, 1000u);
  // The same meshes again (another pose, other colours): only the lines go up again.
  scene.instances[0].X_WM.translation() = Eigen::Vector3d(0, 0, 1);
  scene.instances[1].color.g = 0.9f;
  renderer.setScene(scene);
  EXPECT_EQ(renderer.lastUploadBytes(), line_bytes);
  // One mesh changed: that one only.
  scene.meshes[1] = makeSphere(0.6, 12);
  renderer.setScene(scene);
  EXPECT_GT(renderer.lastUploadBytes(), line_bytes);
  EXPECT_LT(renderer.lastUploadBytes(), all);
  // Software rasterisers upload before each frame by default; the caller may say otherwise.
  EXPECT_TRUE(renderer.uploadsEachFrame()) << renderer.description();
  renderer.setUploadEachFrame(false);
  EXPECT_FALSE(renderer.uploadsEachFrame());
}

TEST(GlSceneRenderer, DrawsIntoTheCallersFramebufferWhatItDrawsIntoItsOwn) {
  const OsMesaContext context;
  GlSceneRenderer renderer(procAddress);
  const int width = 96, height = 72;
  const Scene scene = twoMeshScene();
  renderer.setScene(scene);
  const Camera camera = sceneCamera(scene, width, height);
  const CallerFramebuffer target(width, height);
  renderer.draw(camera, width, height, target.handle());
  const Image drawn = target.read();
  // Its own framebuffer, without antialiasing: the same pixels. The caller's binding stays.
  function<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer")(GL_FRAMEBUFFER, target.handle());
  const Image own = renderer.renderToImage(camera, width, height, 0, 1);
  EXPECT_EQ(boundDrawFramebuffer(), static_cast<int>(target.handle()));
  EXPECT_EQ(differingPixels(drawn, own), 0u);
  EXPECT_NE(renderer.description().find("no antialiasing"), std::string::npos)
      << renderer.description();
  // Something besides the background was drawn.
  int background = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x)
      background += std::equal(drawn.pixel(x, y), drawn.pixel(x, y) + 4, drawn.pixel(0, 0));
  }
  EXPECT_LT(background, width * height * 9 / 10);

  // A scene's own camera through the retained path is the scene's picture.
  const Image whole = renderer.renderToImage(scene, width, height);
  renderer.setScene(scene);
  const Image retained = renderer.renderToImage(sceneCamera(scene, width, height), width, height);
  EXPECT_EQ(differingPixels(whole, retained), 0u);
  EXPECT_NE(renderer.description().find("MSAA"), std::string::npos) << renderer.description();
}

TEST(GlSceneRenderer, InteractiveFramesDrawTheCoarseCopyOfBigMeshes) {
  const OsMesaContext context;
  GlSceneRenderer renderer(procAddress);
  const Scene scene = twoMeshScene(160);
  ASSERT_GT(scene.meshes[1].triangleCount(), GlSceneRenderer::kCoarseTriangles);
  renderer.setScene(scene);
  const int width = 160, height = 120;
  const Camera camera = sceneCamera(scene, width, height);
  const CallerFramebuffer target(width, height);
  renderer.draw(camera, width, height, target.handle());
  const Image full = target.read();
  renderer.setInteractive(true);
  renderer.draw(camera, width, height, target.handle());
  const Image coarse = target.read();
  renderer.setInteractive(false);
  // Close to the full picture, but not the same triangles.
  EXPECT_GT(differingPixels(full, coarse), 0u);
  EXPECT_TRUE(compareImages(full, coarse, 24, 0.05).passed);
  // Offscreen pictures are always the full meshes.
  renderer.setInteractive(true);
  const Image picture = renderer.renderToImage(camera, width, height, 0, 1);
  EXPECT_EQ(differingPixels(full, picture), 0u);
}

TEST(CoarseMesh, HasAboutTheTargetTrianglesInTheSameBox) {
  const Mesh sphere = makeSphere(2.0, 220);
  ASSERT_GT(sphere.triangleCount(), 40000u);
  const Mesh coarse = coarseMesh(sphere, 10000);
  EXPECT_LT(coarse.triangleCount(), 15000u);
  EXPECT_GT(coarse.triangleCount(), 2000u);
  ASSERT_EQ(coarse.normals.size(), coarse.positions.size());
  for (const auto& p : coarse.positions) EXPECT_LE(p.norm(), 2.0f + 1e-4f);
  for (std::uint32_t i : coarse.indices) EXPECT_LT(i, coarse.positions.size());
}

}  // namespace
}  // namespace prehensile::render
