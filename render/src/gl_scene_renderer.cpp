#include "prehensile/render/gl_scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include "embedded_shaders.hpp"
#include "gl/gl_functions.hpp"
#include "prehensile/render/primitives.hpp"
#include "prehensile/render/shaders.hpp"

namespace prehensile::render {

namespace internal {

std::string_view embeddedShader(std::string_view name) {
  for (int i = 0; i < kEmbeddedShaderCount; ++i) {
    if (name == kEmbeddedShaders[i].name) return kEmbeddedShaders[i].source;
  }
  throw std::runtime_error("no embedded shader named " + std::string(name));
}

}  // namespace internal

std::string_view shaderSource(std::string_view name) { return internal::embeddedShader(name); }

namespace {

using internal::GlFunctions;

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  ///< Box centre, for depth sorting.
};

struct DrawItem {
  const GpuMesh* mesh = nullptr;
  Eigen::Matrix4f X_WM = Eigen::Matrix4f::Identity();
  Color color;
  bool lit = true;
  float depth = 0.0f;  ///< Distance along the view direction, for sorting.
  std::size_t order = 0;
};

// Rotation taking +z to the unit vector d (any twist), for arrows.
Eigen::Matrix3d rotationFromZ(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
}

}  // namespace

struct GlSceneRenderer::Impl {
  GlFunctions gl;
  GLuint mesh_program = 0, line_program = 0;
  GLint u_model_view = -1, u_projection = -1, u_normal_matrix = -1, u_color = -1, u_lit = -1;
  GLint u_line_mvp = -1, u_line_color = -1;
  GpuMesh unit_cylinder, unit_cone, unit_sphere;
  GLint max_samples = 0, max_renderbuffer = 0;
  float line_width_range[2] = {1.0f, 1.0f};
  std::string gl_renderer, gl_version, antialiasing = "none yet";

  // Offscreen targets of renderToImage(), kept between calls of the same size.
  GLuint draw_fbo = 0, draw_color = 0, draw_depth = 0, resolve_fbo = 0, resolve_color = 0;
  int fbo_width = 0, fbo_height = 0, fbo_samples = -1;

  explicit Impl(const GlProcAddress& get_proc_address) {
    gl.load(get_proc_address);
    const auto text = [&](GLenum name) {
      const auto* s = reinterpret_cast<const char*>(gl.GetString(name));
      return std::string(s ? s : "?");
    };
    gl_renderer = text(GL_RENDERER);
    gl_version = text(GL_VERSION);
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
    gl.GetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, line_width_range);
    mesh_program = linkProgram("mesh.vert", "mesh.frag");
    u_model_view = gl.GetUniformLocation(mesh_program, "u_model_view");
    u_projection = gl.GetUniformLocation(mesh_program, "u_projection");
    u_normal_matrix = gl.GetUniformLocation(mesh_program, "u_normal_matrix");
    u_color = gl.GetUniformLocation(mesh_program, "u_color");
    u_lit = gl.GetUniformLocation(mesh_program, "u_lit");
    line_program = linkProgram("line.vert", "line.frag");
    u_line_mvp = gl.GetUniformLocation(line_program, "u_model_view_projection");
    u_line_color = gl.GetUniformLocation(line_program, "u_color");

    // Arrows and markers are instances of these: cylinder and cone of unit radius along
    // z in [0, 1], sphere of unit radius.
    Mesh cylinder = makeCylinder(1.0, 1.0, 24);
    for (auto& p : cylinder.positions) p.z() += 0.5f;
    unit_cylinder = upload(cylinder);
    unit_cone = upload(makeCone(1.0, 1.0, 24));
    unit_sphere = upload(makeSphere(1.0, 24));
    checkError("initialisation");
  }

  ~Impl() {
    for (GpuMesh* m : {&unit_cylinder, &unit_cone, &unit_sphere}) release(*m);
    releaseFramebuffers();
    gl.DeleteProgram(mesh_program);
    gl.DeleteProgram(line_program);
  }

  void checkError(const char* where) {
    const GLenum error = gl.GetError();
    if (error != GL_NO_ERROR) {
      std::ostringstream message;
      message << "OpenGL error 0x" << std::hex << error << " during " << where;
      throw std::runtime_error(message.str());
    }
  }

  GLuint compileShader(GLenum type, const char* name) {
    const std::string_view source = internal::embeddedShader(name);
    const GLuint shader = gl.CreateShader(type);
    const GLchar* text = source.data();
    const auto length = static_cast<GLint>(source.size());
    gl.ShaderSource(shader, 1, &text, &length);
    gl.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {};
      gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("cannot compile shader ") + name + ": " + log);
    }
    return shader;
  }

  GLuint linkProgram(const char* vertex, const char* fragment) {
    const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex);
    const GLuint fs = compileShader(GL_FRAGMENT_SHADER, fragment);
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);  // Flagged; freed with the program.
    gl.DeleteShader(fs);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {};
      gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
      gl.DeleteProgram(program);
      throw std::runtime_error(std::string("cannot link ") + vertex + " + " + fragment + ": " +
                               log);
    }
    return program;
  }

  GpuMesh upload(const Mesh& mesh) {
    GpuMesh gpu;
    const InterleavedVertices vertices = interleavedVertices(mesh);
    if (vertices.data.empty()) return gpu;
    gpu.centre = vertices.centre;
    gl.GenVertexArrays(1, &gpu.vao);
    gl.BindVertexArray(gpu.vao);
    gl.GenBuffers(1, &gpu.vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.data.size() * sizeof(float)),
                  vertices.data.data(), GL_STATIC_DRAW);
    gl.GenBuffers(1, &gpu.ebo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ebo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                  static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                  mesh.indices.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           reinterpret_cast<const void*>(3 * sizeof(float)));
    gl.BindVertexArray(0);
    gpu.index_count = static_cast<GLsizei>(mesh.indices.size());
    return gpu;
  }

  void release(GpuMesh& gpu) {
    if (gpu.vao) gl.DeleteVertexArrays(1, &gpu.vao);
    if (gpu.vbo) gl.DeleteBuffers(1, &gpu.vbo);
    if (gpu.ebo) gl.DeleteBuffers(1, &gpu.ebo);
    gpu = GpuMesh{};
  }

  void releaseFramebuffers() {
    if (draw_fbo) gl.DeleteFramebuffers(1, &draw_fbo);
    if (resolve_fbo) gl.DeleteFramebuffers(1, &resolve_fbo);
    for (GLuint* rb : {&draw_color, &draw_depth, &resolve_color}) {
      if (*rb) gl.DeleteRenderbuffers(1, rb);
      *rb = 0;
    }
    draw_fbo = resolve_fbo = 0;
    fbo_width = fbo_height = 0;
    fbo_samples = -1;
  }

  GLuint makeRenderbuffer(GLenum format, int width, int height, int samples) {
    GLuint rb = 0;
    gl.GenRenderbuffers(1, &rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 0) {
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    } else {
      gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    }
    return rb;
  }

  void ensureFramebuffers(int width, int height, int samples) {
    if (width == fbo_width && height == fbo_height && samples == fbo_samples) return;
    releaseFramebuffers();
    draw_color = makeRenderbuffer(GL_RGBA8, width, height, samples);
    draw_depth = makeRenderbuffer(GL_DEPTH_COMPONENT24, width, height, samples);
    gl.GenFramebuffers(1, &draw_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_color);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      releaseFramebuffers();
      throw std::runtime_error("incomplete offscreen framebuffer (" + std::to_string(width) + "x" +
                               std::to_string(height) + ", " + std::to_string(samples) +
                               " samples)");
    }
    if (samples > 0) {
      resolve_color = makeRenderbuffer(GL_RGBA8, width, height, 0);
      gl.GenFramebuffers(1, &resolve_fbo);
      gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                 resolve_color);
      if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        releaseFramebuffers();
        throw std::runtime_error("incomplete resolve framebuffer");
      }
    }
    fbo_width = width;
    fbo_height = height;
    fbo_samples = samples;
    checkError("framebuffer allocation");
  }

  void drawItem(const DrawItem& item, const Eigen::Matrix4f& V) {
    const Eigen::Matrix4f model_view = V * item.X_WM;
    const Eigen::Matrix3f normal_matrix = model_view.topLeftCorner<3, 3>().inverse().transpose();
    gl.UniformMatrix4fv(u_model_view, 1, GL_FALSE, model_view.data());
    gl.UniformMatrix3fv(u_normal_matrix, 1, GL_FALSE, normal_matrix.data());
    const float color[4] = {item.color.r, item.color.g, item.color.b, item.color.a};
    gl.Uniform4fv(u_color, 1, color);
    gl.Uniform1i(u_lit, item.lit ? 1 : 0);
    gl.BindVertexArray(item.mesh->vao);
    gl.DrawElements(GL_TRIANGLES, item.mesh->index_count, GL_UNSIGNED_INT, nullptr);
  }

  void drawLines(const Scene& scene, const Eigen::Matrix4f& VP) {
    if (scene.lines.empty()) return;
    gl.UseProgram(line_program);
    gl.UniformMatrix4fv(u_line_mvp, 1, GL_FALSE, VP.data());
    GLuint vao = 0, vbo = 0;
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    std::vector<float> xyz;
    for (const auto& set : scene.lines) {
      if (set.points.size() < 2) continue;
      xyz.clear();
      for (const auto& p : set.points) {
        xyz.insert(xyz.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())});
      }
      gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)),
                    xyz.data(), GL_STREAM_DRAW);
      const float color[4] = {set.color.r, set.color.g, set.color.b, set.color.a};
      gl.Uniform4fv(u_line_color, 1, color);
      gl.LineWidth(std::clamp(set.width_px, line_width_range[0], line_width_range[1]));
      if (set.color.a < 1.0f) {
        gl.Enable(GL_BLEND);
      } else {
        gl.Disable(GL_BLEND);
      }
      gl.DrawArrays(GL_LINES, 0, static_cast<GLsizei>(set.points.size() / 2 * 2));
    }
    gl.LineWidth(1.0f);
    gl.Disable(GL_BLEND);
    gl.BindVertexArray(0);
    gl.DeleteBuffers(1, &vbo);
    gl.DeleteVertexArrays(1, &vao);
  }

  void draw(const Scene& scene, int width, int height, GLuint framebuffer) {
    const Camera camera = sceneCamera(scene, width, height);
    const Eigen::Matrix4f V = viewMatrix(camera).cast<float>();
    const Eigen::Matrix4f P =
        projectionMatrix(camera, static_cast<double>(width) / height).cast<float>();
    const Eigen::Vector3f eye = camera.eye.cast<float>();
    const Eigen::Vector3f forward = (camera.target - camera.eye).normalized().cast<float>();

    std::vector<GpuMesh> meshes;
    meshes.reserve(scene.meshes.size());
    for (const auto& mesh : scene.meshes) meshes.push_back(upload(mesh));

    std::vector<DrawItem> items;
    const auto add = [&](const GpuMesh* mesh, const Eigen::Matrix4f& X, const Color& color,
                         bool lit) {
      if (mesh == nullptr || mesh->index_count == 0) return;
      DrawItem item{mesh, X, color, lit, 0.0f, items.size()};
      const Eigen::Vector3f centre = (X * mesh->centre.homogeneous()).head<3>();
      item.depth = forward.dot(centre - eye);
      items.push_back(item);
    };
    for (const auto& instance : scene.instances) {
      if (instance.mesh < 0 || instance.mesh >= static_cast<int>(meshes.size())) continue;
      add(&meshes[instance.mesh], instance.X_WM.matrix().cast<float>(), instance.color,
          instance.lit);
    }
    for (const auto& arrow : scene.arrows) {
      const Eigen::Vector3d d = arrow.to - arrow.from;
      const double length = d.norm();
      if (length <= 0.0 || arrow.shaft_radius <= 0.0) continue;
      const double head_radius = 2.2 * arrow.shaft_radius;
      const double head = std::min(0.4 * length, 3.0 * head_radius);
      Eigen::Affine3d X = Eigen::Affine3d::Identity();
      X.linear() = rotationFromZ(d / length);
      X.translation() = arrow.from;
      Eigen::Affine3d shaft =
          X * Eigen::Scaling(arrow.shaft_radius, arrow.shaft_radius, length - head);
      Eigen::Affine3d tip = X * Eigen::Translation3d(0, 0, length - head) *
                            Eigen::Scaling(head_radius, head_radius, head);
      add(&unit_cylinder, shaft.matrix().cast<float>(), arrow.color, true);
      add(&unit_cone, tip.matrix().cast<float>(), arrow.color, true);
    }
    for (const auto& point : scene.points) {
      const Eigen::Affine3d X = Eigen::Translation3d(point.position) * Eigen::Scaling(point.radius);
      add(&unit_sphere, X.matrix().cast<float>(), point.color, true);
    }

    std::vector<const DrawItem*> opaque, translucent;
    for (const auto& item : items) {
      (item.color.a >= 1.0f ? opaque : translucent).push_back(&item);
    }
    // Far to near; ties keep scene order so the output is deterministic.
    std::stable_sort(translucent.begin(), translucent.end(),
                     [](const DrawItem* a, const DrawItem* b) { return a->depth > b->depth; });

    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl.Viewport(0, 0, width, height);
    gl.ClearColor(scene.background.r, scene.background.g, scene.background.b, scene.background.a);
    gl.ClearDepth(1.0);
    gl.DepthMask(GL_TRUE);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LEQUAL);
    gl.Disable(GL_CULL_FACE);  // Opaque meshes may be open (thin planar bands).
    gl.Disable(GL_BLEND);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

    gl.UseProgram(mesh_program);
    gl.UniformMatrix4fv(u_projection, 1, GL_FALSE, P.data());
    for (const DrawItem* item : opaque) drawItem(*item, V);

    drawLines(scene, P * V);

    if (!translucent.empty()) {
      gl.UseProgram(mesh_program);
      gl.Enable(GL_BLEND);
      gl.DepthMask(GL_FALSE);
      gl.Enable(GL_CULL_FACE);
      // Configurations often coincide (touching vs grasping): pulling translucent surfaces
      // slightly forward makes them win depth ties cleanly instead of z-fighting.
      gl.Enable(GL_POLYGON_OFFSET_FILL);
      gl.PolygonOffset(0.0f, -8.0f);
      // Back faces first, then front faces: correct for convex meshes, good enough for
      // the rest.
      for (const DrawItem* item : translucent) {
        gl.CullFace(GL_FRONT);
        drawItem(*item, V);
        gl.CullFace(GL_BACK);
        drawItem(*item, V);
      }
      gl.Disable(GL_POLYGON_OFFSET_FILL);
      gl.Disable(GL_CULL_FACE);
      gl.DepthMask(GL_TRUE);
      gl.Disable(GL_BLEND);
    }
    gl.BindVertexArray(0);
    gl.UseProgram(0);
    for (auto& mesh : meshes) release(mesh);
    checkError("drawing");
  }

  Image renderToImage(const Scene& scene, int width, int height, int samples, int supersample) {
    int use_samples = std::min(samples, static_cast<int>(max_samples));
    int factor = 1;
    if (use_samples < 2) {
      use_samples = 0;
      factor = std::max(1, supersample);
      while (factor > 1 && std::max(width, height) * factor > max_renderbuffer) --factor;
    }
    const int w = width * factor, h = height * factor;
    if (w > max_renderbuffer || h > max_renderbuffer) {
      throw std::runtime_error("image " + std::to_string(width) + "x" + std::to_string(height) +
                               " exceeds GL_MAX_RENDERBUFFER_SIZE " +
                               std::to_string(max_renderbuffer));
    }
    ensureFramebuffers(w, h, use_samples);
    antialiasing = use_samples > 0 ? std::to_string(use_samples) + "x MSAA"
                   : factor > 1    ? std::to_string(factor) + "x supersampling"
                                   : "none";
    draw(scene, w, h, draw_fbo);
    GLuint read_fbo = draw_fbo;
    if (use_samples > 0) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
      gl.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      read_fbo = resolve_fbo;
    }
    Image image(w, h);
    gl.BindFramebuffer(GL_FRAMEBUFFER, read_fbo);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<std::uint8_t> bottom_up(image.rgba.size());
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    checkError("read-back");
    // GL rows start at the bottom; Image rows start at the top.
    const std::size_t row = 4 * static_cast<std::size_t>(w);
    for (int y = 0; y < h; ++y) {
      std::memcpy(image.pixel(0, y), bottom_up.data() + (h - 1 - y) * row, row);
    }
    return downsample(image, factor);
  }
};

GlSceneRenderer::GlSceneRenderer(const GlProcAddress& get_proc_address)
    : impl_(std::make_unique<Impl>(get_proc_address)) {}
GlSceneRenderer::~GlSceneRenderer() = default;
GlSceneRenderer::GlSceneRenderer(GlSceneRenderer&&) noexcept = default;
GlSceneRenderer& GlSceneRenderer::operator=(GlSceneRenderer&&) noexcept = default;

void GlSceneRenderer::draw(const Scene& scene, int width, int height, unsigned framebuffer) {
  impl_->draw(scene, width, height, framebuffer);
}

Image GlSceneRenderer::renderToImage(const Scene& scene, int width, int height, int samples,
                                     int supersample) {
  return impl_->renderToImage(scene, width, height, samples, supersample);
}

std::string GlSceneRenderer::description() const {
  return impl_->gl_renderer + ", " + impl_->gl_version + ", " + impl_->antialiasing;
}

}  // namespace prehensile::render
