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
  Mesh source;                      ///< To recognise the same mesh again and to upload it again.
  std::unique_ptr<GpuMesh> coarse;  ///< Big meshes: drawn while the camera moves.
  bool fresh = false;  ///< Uploaded since the last frame (not uploaded again for the next).
};

struct DrawItem {
  const GpuMesh* mesh = nullptr;
  Eigen::Matrix4f X_WM = Eigen::Matrix4f::Identity();
  Color color;
  bool lit = true;
  float depth = 0.0f;  ///< Distance along the view direction, for sorting.
};

/// A line set's segments in the one line buffer.
struct LineRange {
  GLint first = 0;
  GLsizei count = 0;
  Color color;
  float width = 1.0f;
};

bool sameMesh(const Mesh& a, const Mesh& b) {
  const auto bytes = [](const auto& v) { return v.size() * sizeof(v[0]); };
  return a.positions.size() == b.positions.size() && a.normals.size() == b.normals.size() &&
         a.indices.size() == b.indices.size() &&
         std::memcmp(a.positions.data(), b.positions.data(), bytes(a.positions)) == 0 &&
         std::memcmp(a.normals.data(), b.normals.data(), bytes(a.normals)) == 0 &&
         std::memcmp(a.indices.data(), b.indices.data(), bytes(a.indices)) == 0;
}

// Rotation taking +z to the unit vector d (any twist), for arrows.
Eigen::Matrix3d rotationFromZ(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
}

bool isSoftwareRasteriser(const std::string& gl_renderer) {
  return gl_renderer.find("llvmpipe") != std::string::npos ||
         gl_renderer.find("softpipe") != std::string::npos;
}

}  // namespace

struct GlSceneRenderer::Impl {
  GlFunctions gl;
  GLuint mesh_program = 0, line_program = 0;
  GLint u_model_view = -1, u_projection = -1, u_normal_matrix = -1, u_color = -1, u_lit = -1;
  GLint u_line_mvp = -1, u_line_color = -1;
  std::unique_ptr<GpuMesh> unit_cylinder, unit_cone, unit_sphere;
  GLint max_samples = 0, max_renderbuffer = 0;
  float line_width_range[2] = {1.0f, 1.0f};
  std::string gl_renderer, gl_version, antialiasing;

  // The kept scene: its meshes on the GPU (by scene mesh index), its lines in one buffer, the
  // rest copied without the meshes.
  std::vector<std::unique_ptr<GpuMesh>> meshes;
  GLuint line_vao = 0, line_vbo = 0;
  std::vector<LineRange> lines;
  Scene scene;
  Bounds bounds;
  bool has_scene = false;
  bool interactive = false;
  bool upload_each_frame = false;
  std::size_t last_upload_bytes = 0;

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
    upload_each_frame = isSoftwareRasteriser(gl_renderer);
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
    unit_cylinder = upload(cylinder, nullptr);
    unit_cone = upload(makeCone(1.0, 1.0, 24), nullptr);
    unit_sphere = upload(makeSphere(1.0, 24), nullptr);
    gl.GenVertexArrays(1, &line_vao);
    gl.GenBuffers(1, &line_vbo);
    checkError("initialisation");
  }

  ~Impl() {
    for (auto* m : {&unit_cylinder, &unit_cone, &unit_sphere}) release(**m);
    for (auto& m : meshes) release(*m);
    releaseFramebuffers();
    gl.DeleteBuffers(1, &line_vbo);
    gl.DeleteVertexArrays(1, &line_vao);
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

  // Sends gpu.source to new buffers of `gpu` (whose own buffers are released first).
  std::size_t uploadBuffers(GpuMesh& gpu) {
    releaseBuffers(gpu);
    const InterleavedVertices vertices = interleavedVertices(gpu.source);
    if (vertices.data.empty()) return 0;
    gpu.centre = vertices.centre;
    gl.GenVertexArrays(1, &gpu.vao);
    gl.BindVertexArray(gpu.vao);
    gl.GenBuffers(1, &gpu.vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
    const auto vertex_bytes = static_cast<GLsizeiptr>(vertices.data.size() * sizeof(float));
    gl.BufferData(GL_ARRAY_BUFFER, vertex_bytes, vertices.data.data(), GL_STATIC_DRAW);
    gl.GenBuffers(1, &gpu.ebo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ebo);
    const auto index_bytes =
        static_cast<GLsizeiptr>(gpu.source.indices.size() * sizeof(std::uint32_t));
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, index_bytes, gpu.source.indices.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           reinterpret_cast<const void*>(3 * sizeof(float)));
    gl.BindVertexArray(0);
    gpu.index_count = static_cast<GLsizei>(gpu.source.indices.size());
    gpu.fresh = true;
    return static_cast<std::size_t>(vertex_bytes + index_bytes);
  }

  // A mesh on the GPU, with a coarse copy when it is big. Adds the bytes sent to `bytes`.
  std::unique_ptr<GpuMesh> upload(const Mesh& mesh, std::size_t* bytes) {
    auto gpu = std::make_unique<GpuMesh>();
    gpu->source = mesh;
    const std::size_t sent = uploadBuffers(*gpu);
    if (bytes) *bytes += sent;
    if (mesh.triangleCount() > kCoarseTriangles) {
      gpu->coarse = upload(coarseMesh(mesh, kCoarseTriangles / 2), bytes);
      gpu->coarse->centre = gpu->centre;  // the same depth order as the full mesh
    }
    return gpu;
  }

  void releaseBuffers(GpuMesh& gpu) {
    if (gpu.vao) gl.DeleteVertexArrays(1, &gpu.vao);
    if (gpu.vbo) gl.DeleteBuffers(1, &gpu.vbo);
    if (gpu.ebo) gl.DeleteBuffers(1, &gpu.ebo);
    gpu.vao = gpu.vbo = gpu.ebo = 0;
    gpu.index_count = 0;
  }

  void release(GpuMesh& gpu) {
    if (gpu.coarse) release(*gpu.coarse);
    releaseBuffers(gpu);
  }

  void setScene(const Scene& next) {
    std::size_t bytes = 0;
    std::vector<std::unique_ptr<GpuMesh>> kept;
    kept.reserve(next.meshes.size());
    for (const Mesh& mesh : next.meshes) {
      std::unique_ptr<GpuMesh> gpu;
      for (auto& old : meshes) {
        if (old && sameMesh(old->source, mesh)) {
          gpu = std::move(old);
          break;
        }
      }
      kept.push_back(gpu ? std::move(gpu) : upload(mesh, &bytes));
    }
    for (auto& old : meshes) {
      if (old) release(*old);
    }
    meshes = std::move(kept);

    // Lines: one buffer for every set, drawn as ranges.
    lines.clear();
    std::vector<float> xyz;
    for (const auto& set : next.lines) {
      if (set.points.size() < 2) continue;
      const LineRange range{static_cast<GLint>(xyz.size() / 3),
                            static_cast<GLsizei>(set.points.size() / 2 * 2), set.color,
                            set.width_px};
      for (GLsizei k = 0; k < range.count; ++k) {
        const auto& p = set.points[static_cast<std::size_t>(k)];
        xyz.insert(xyz.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())});
      }
      lines.push_back(range);
    }
    gl.BindVertexArray(line_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, line_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)),
                  xyz.empty() ? nullptr : xyz.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl.BindVertexArray(0);
    bytes += xyz.size() * sizeof(float);

    bounds = sceneBounds(next);
    scene.meshes.clear();
    scene.instances = next.instances;
    scene.lines.clear();  // on the GPU
    scene.arrows = next.arrows;
    scene.points = next.points;
    scene.legend = next.legend;
    scene.legend_bars = next.legend_bars;
    scene.background = next.background;
    scene.camera = next.camera;
    has_scene = true;
    last_upload_bytes = bytes;
    checkError("upload");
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

  void drawLines(const Eigen::Matrix4f& VP) {
    if (lines.empty()) return;
    gl.UseProgram(line_program);
    gl.UniformMatrix4fv(u_line_mvp, 1, GL_FALSE, VP.data());
    gl.BindVertexArray(line_vao);
    for (const LineRange& range : lines) {
      const float color[4] = {range.color.r, range.color.g, range.color.b, range.color.a};
      gl.Uniform4fv(u_line_color, 1, color);
      gl.LineWidth(std::clamp(range.width, line_width_range[0], line_width_range[1]));
      if (range.color.a < 1.0f) {
        gl.Enable(GL_BLEND);
      } else {
        gl.Disable(GL_BLEND);
      }
      gl.DrawArrays(GL_LINES, range.first, range.count);
    }
    gl.LineWidth(1.0f);
    gl.Disable(GL_BLEND);
  }

  // The meshes, arrows and markers of the kept scene as draw items, with their depth along
  // the view.
  std::vector<DrawItem> drawItems(const Eigen::Vector3f& eye, const Eigen::Vector3f& forward,
                                  bool coarse) const {
    std::vector<DrawItem> items;
    items.reserve(scene.instances.size() + 2 * scene.arrows.size() + scene.points.size());
    const auto add = [&](const GpuMesh* mesh, const Eigen::Matrix4f& X, const Color& color,
                         bool lit) {
      if (mesh == nullptr || mesh->index_count == 0) return;
      DrawItem item{mesh, X, color, lit, 0.0f};
      item.depth = forward.dot((X * mesh->centre.homogeneous()).head<3>() - eye);
      items.push_back(item);
    };
    for (const auto& instance : scene.instances) {
      if (instance.mesh < 0 || instance.mesh >= static_cast<int>(meshes.size())) continue;
      const GpuMesh* mesh = meshes[static_cast<std::size_t>(instance.mesh)].get();
      if (coarse && mesh->coarse) mesh = mesh->coarse.get();
      add(mesh, instance.X_WM.matrix().cast<float>(), instance.color, instance.lit);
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
      const Eigen::Affine3d shaft =
          X * Eigen::Scaling(arrow.shaft_radius, arrow.shaft_radius, length - head);
      const Eigen::Affine3d tip = X * Eigen::Translation3d(0, 0, length - head) *
                                  Eigen::Scaling(head_radius, head_radius, head);
      add(unit_cylinder.get(), shaft.matrix().cast<float>(), arrow.color, true);
      add(unit_cone.get(), tip.matrix().cast<float>(), arrow.color, true);
    }
    for (const auto& point : scene.points) {
      const Eigen::Affine3d X = Eigen::Translation3d(point.position) * Eigen::Scaling(point.radius);
      add(unit_sphere.get(), X.matrix().cast<float>(), point.color, true);
    }
    return items;
  }

  void draw(const Camera& pose, int width, int height, GLuint framebuffer, bool coarse) {
    if (!has_scene) throw std::logic_error("GlSceneRenderer::draw before setScene");
    if (width < 1 || height < 1) return;
    CameraSpec spec = scene.camera;
    spec.pose = pose;
    const double aspect = static_cast<double>(width) / height;
    const Camera camera = resolveCamera(spec, {}, bounds, aspect);
    const Eigen::Matrix4f V = viewMatrix(camera).cast<float>();
    const Eigen::Matrix4f P = projectionMatrix(camera, aspect).cast<float>();
    const Eigen::Vector3f eye = camera.eye.cast<float>();
    const Eigen::Vector3f forward = (camera.target - camera.eye).normalized().cast<float>();

    if (upload_each_frame && !coarse) {
      for (auto& mesh : meshes) {
        if (!mesh->fresh) uploadBuffers(*mesh);
      }
    }
    for (auto& mesh : meshes) mesh->fresh = false;

    const std::vector<DrawItem> items = drawItems(eye, forward, coarse);
    std::vector<const DrawItem*> opaque, translucent;
    for (const auto& item : items) {
      (item.color.a >= 1.0f ? opaque : translucent).push_back(&item);
    }
    // Far to near; ties keep scene order so the output is deterministic.
    std::stable_sort(translucent.begin(), translucent.end(),
                     [](const DrawItem* a, const DrawItem* b) { return a->depth > b->depth; });

    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl.Viewport(0, 0, width, height);
    const Color& background = scene.background;
    gl.ClearColor(background.r, background.g, background.b, background.a);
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

    drawLines(P * V);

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
    checkError("drawing");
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

  // The drawn size and antialiasing of a width x height picture: MSAA when the context has
  // it, else supersampling by up to `supersample` within the renderbuffer limit.
  void pictureTarget(int width, int height, int samples, int supersample, int& use_samples,
                     int& factor) const {
    use_samples = std::min(samples, static_cast<int>(max_samples));
    factor = 1;
    if (use_samples < 2) {
      use_samples = 0;
      factor = std::max(1, supersample);
      while (factor > 1 && std::max(width, height) * factor > max_renderbuffer) --factor;
    }
    if (width * factor > max_renderbuffer || height * factor > max_renderbuffer) {
      throw std::runtime_error("image " + std::to_string(width) + "x" + std::to_string(height) +
                               " exceeds GL_MAX_RENDERBUFFER_SIZE " +
                               std::to_string(max_renderbuffer));
    }
  }

  // Draws with `camera` at w x h (already multiplied by the supersampling factor) and reads the
  // picture back, rows top-down, leaving the framebuffer bindings as they were.
  Image drawAndRead(const Camera& camera, int w, int h, int use_samples, int factor) {
    GLint previous_draw = 0, previous_read = 0;
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_draw);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous_read);
    ensureFramebuffers(w, h, use_samples);
    antialiasing = use_samples > 0 ? std::to_string(use_samples) + "x MSAA"
                   : factor > 1    ? std::to_string(factor) + "x supersampling"
                                   : "no antialiasing";
    draw(camera, w, h, draw_fbo, false);
    GLuint read_fbo = draw_fbo;
    if (use_samples > 0) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
      gl.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      read_fbo = resolve_fbo;
    }
    Image image(w, h);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<std::uint8_t> bottom_up(image.rgba.size());
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous_draw));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous_read));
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

void GlSceneRenderer::setScene(const Scene& scene) { impl_->setScene(scene); }

bool GlSceneRenderer::hasScene() const { return impl_->has_scene; }

void GlSceneRenderer::draw(const Camera& camera, int width, int height, unsigned framebuffer) {
  impl_->draw(camera, width, height, framebuffer, impl_->interactive);
}

void GlSceneRenderer::draw(const Scene& scene, int width, int height, unsigned framebuffer) {
  impl_->setScene(scene);
  impl_->draw(sceneCamera(scene, width, height), width, height, framebuffer, impl_->interactive);
}

Image GlSceneRenderer::renderToImage(const Camera& camera, int width, int height, int samples,
                                     int supersample) {
  if (!impl_->has_scene) throw std::logic_error("GlSceneRenderer::renderToImage before setScene");
  int use_samples = 0, factor = 1;
  impl_->pictureTarget(width, height, samples, supersample, use_samples, factor);
  return impl_->drawAndRead(camera, width * factor, height * factor, use_samples, factor);
}

Image GlSceneRenderer::renderToImage(const Scene& scene, int width, int height, int samples,
                                     int supersample) {
  int use_samples = 0, factor = 1;
  impl_->pictureTarget(width, height, samples, supersample, use_samples, factor);
  impl_->setScene(scene);
  const int w = width * factor, h = height * factor;
  return impl_->drawAndRead(sceneCamera(scene, w, h), w, h, use_samples, factor);
}

void GlSceneRenderer::setInteractive(bool interactive) { impl_->interactive = interactive; }

bool GlSceneRenderer::interactive() const { return impl_->interactive; }

void GlSceneRenderer::setUploadEachFrame(bool upload_each_frame) {
  impl_->upload_each_frame = upload_each_frame;
}

bool GlSceneRenderer::uploadsEachFrame() const { return impl_->upload_each_frame; }

std::size_t GlSceneRenderer::lastUploadBytes() const { return impl_->last_upload_bytes; }

std::string GlSceneRenderer::description() const {
  std::string text = impl_->gl_renderer + ", " + impl_->gl_version;
  if (!impl_->antialiasing.empty()) text += ", " + impl_->antialiasing;
  return text;
}

}  // namespace prehensile::render
