#include "view_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "prehensile/render/primitives.hpp"
#include "prehensile/render/shaders.hpp"

namespace prehensile::gui {

namespace {

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // box centre, for depth sorting
  render::Mesh source;                               // to recognise the same mesh again
  std::unique_ptr<GpuMesh> coarse;                   // big meshes: drawn while interacting
};

struct DrawItem {
  const GpuMesh* mesh = nullptr;
  Eigen::Matrix4f X_WM = Eigen::Matrix4f::Identity();
  render::Color color;
  bool lit = true;
  float depth = 0.0f;
};

struct LineRange {
  GLint first = 0;
  GLsizei count = 0;
  render::Color color;
  float width = 1.0f;
};

bool sameMesh(const render::Mesh& a, const render::Mesh& b) {
  const auto bytes = [](const auto& v) { return v.size() * sizeof(v[0]); };
  return a.positions.size() == b.positions.size() && a.normals.size() == b.normals.size() &&
         a.indices.size() == b.indices.size() &&
         std::memcmp(a.positions.data(), b.positions.data(), bytes(a.positions)) == 0 &&
         std::memcmp(a.normals.data(), b.normals.data(), bytes(a.normals)) == 0 &&
         std::memcmp(a.indices.data(), b.indices.data(), bytes(a.indices)) == 0;
}

Eigen::Matrix3d rotationFromZ(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
}

}  // namespace

render::Mesh coarseMesh(const render::Mesh& mesh, std::size_t target_triangles) {
  if (mesh.positions.empty() || mesh.normals.size() != mesh.positions.size()) return mesh;
  Eigen::Vector3f lo = mesh.positions.front(), hi = lo;
  for (const auto& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // A closed surface has about twice as many faces as vertices, and crosses about 4 g^2 of
  // the g^3 cells.
  const int g = std::max(4, static_cast<int>(std::sqrt(target_triangles / 8.0)));
  const Eigen::Vector3f cell = ((hi - lo) / static_cast<float>(g)).cwiseMax(1e-20f);
  std::vector<std::int64_t> keys(mesh.positions.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Eigen::Vector3f q = (mesh.positions[i] - lo).cwiseQuotient(cell);
    const auto c = [&](float v) { return std::clamp<std::int64_t>(std::int64_t(v), 0, g - 1); };
    keys[i] = (c(q.x()) * g + c(q.y())) * g + c(q.z());
  }
  std::vector<std::int64_t> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  render::Mesh out;
  out.positions.assign(sorted.size(), Eigen::Vector3f::Zero());
  out.normals.assign(sorted.size(), Eigen::Vector3f::Zero());
  std::vector<int> count(sorted.size(), 0);
  std::vector<std::uint32_t> cluster(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto k = static_cast<std::uint32_t>(
        std::lower_bound(sorted.begin(), sorted.end(), keys[i]) - sorted.begin());
    cluster[i] = k;
    out.positions[k] += mesh.positions[i];
    out.normals[k] += mesh.normals[i];
    ++count[k];
  }
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    out.positions[k] /= static_cast<float>(count[k]);
    const float n = out.normals[k].norm();
    out.normals[k] = n > 0.0f ? Eigen::Vector3f(out.normals[k] / n) : Eigen::Vector3f::UnitZ();
  }
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = cluster[mesh.indices[t]], b = cluster[mesh.indices[t + 1]],
                        c = cluster[mesh.indices[t + 2]];
    if (a != b && b != c && a != c) out.indices.insert(out.indices.end(), {a, b, c});
  }
  return out;
}

struct ViewRenderer::Impl {
  QOpenGLFunctions_3_3_Core* gl;
  GLuint mesh_program = 0, line_program = 0;
  GLint u_model_view = -1, u_projection = -1, u_normal_matrix = -1, u_color = -1, u_lit = -1;
  GLint u_line_mvp = -1, u_line_color = -1;
  float line_width_range[2] = {1.0f, 1.0f};
  std::vector<std::unique_ptr<GpuMesh>> unit;  // cylinder, cone, sphere
  std::vector<std::unique_ptr<GpuMesh>> meshes;
  std::vector<int> instance_mesh;  // scene mesh index -> meshes index
  GLuint line_vao = 0, line_vbo = 0;
  std::vector<LineRange> lines;
  render::Scene scene;  // without its meshes (they live on the GPU)
  render::Bounds bounds;
  // Mesa's software rasterisers (llvmpipe, softpipe) draw from buffers uploaded in the same
  // frame about twice as fast as from buffers kept from earlier frames (measured with
  // prehensile-view-bench), so there the meshes are uploaded again before each frame.
  bool upload_each_frame = false;

  explicit Impl(QOpenGLFunctions_3_3_Core* functions) : gl(functions) {
    gl->glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, line_width_range);
    mesh_program = link("mesh.vert", "mesh.frag");
    u_model_view = gl->glGetUniformLocation(mesh_program, "u_model_view");
    u_projection = gl->glGetUniformLocation(mesh_program, "u_projection");
    u_normal_matrix = gl->glGetUniformLocation(mesh_program, "u_normal_matrix");
    u_color = gl->glGetUniformLocation(mesh_program, "u_color");
    u_lit = gl->glGetUniformLocation(mesh_program, "u_lit");
    line_program = link("line.vert", "line.frag");
    u_line_mvp = gl->glGetUniformLocation(line_program, "u_model_view_projection");
    u_line_color = gl->glGetUniformLocation(line_program, "u_color");
    render::Mesh cylinder = render::makeCylinder(1.0, 1.0, 24);
    for (auto& p : cylinder.positions) p.z() += 0.5f;
    unit.push_back(upload(cylinder, nullptr));
    unit.push_back(upload(render::makeCone(1.0, 1.0, 24), nullptr));
    unit.push_back(upload(render::makeSphere(1.0, 24), nullptr));
    gl->glGenVertexArrays(1, &line_vao);
    gl->glGenBuffers(1, &line_vbo);
    const auto* renderer = reinterpret_cast<const char*>(gl->glGetString(GL_RENDERER));
    const std::string name = renderer ? renderer : "";
    upload_each_frame = name.find("llvmpipe") != std::string::npos ||
                        name.find("softpipe") != std::string::npos ||
                        std::getenv("PREHENSILE_VIEW_UPLOAD_EACH_FRAME") != nullptr;
    if (std::getenv("PREHENSILE_VIEW_KEEP_BUFFERS")) upload_each_frame = false;
    check("initialisation");
  }

  ~Impl() {
    for (auto& m : unit) release(*m);
    for (auto& m : meshes) release(*m);
    gl->glDeleteBuffers(1, &line_vbo);
    gl->glDeleteVertexArrays(1, &line_vao);
    gl->glDeleteProgram(mesh_program);
    gl->glDeleteProgram(line_program);
  }

  void check(const char* where) {
    const GLenum error = gl->glGetError();
    if (error != GL_NO_ERROR) {
      std::ostringstream message;
      message << "OpenGL error 0x" << std::hex << error << " during " << where;
      throw std::runtime_error(message.str());
    }
  }

  GLuint compile(GLenum type, const char* name) {
    const std::string_view source = render::shaderSource(name);
    const GLuint shader = gl->glCreateShader(type);
    const GLchar* text = source.data();
    const auto length = static_cast<GLint>(source.size());
    gl->glShaderSource(shader, 1, &text, &length);
    gl->glCompileShader(shader);
    GLint ok = GL_FALSE;
    gl->glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {};
      gl->glGetShaderInfoLog(shader, sizeof log, nullptr, log);
      gl->glDeleteShader(shader);
      throw std::runtime_error(std::string("cannot compile shader ") + name + ": " + log);
    }
    return shader;
  }

  GLuint link(const char* vertex, const char* fragment) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
    const GLuint program = gl->glCreateProgram();
    gl->glAttachShader(program, vs);
    gl->glAttachShader(program, fs);
    gl->glLinkProgram(program);
    gl->glDeleteShader(vs);
    gl->glDeleteShader(fs);
    GLint ok = GL_FALSE;
    gl->glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {};
      gl->glGetProgramInfoLog(program, sizeof log, nullptr, log);
      gl->glDeleteProgram(program);
      throw std::runtime_error(std::string("cannot link ") + vertex + " + " + fragment + ": " +
                               log);
    }
    return program;
  }

  std::unique_ptr<GpuMesh> upload(const render::Mesh& mesh, std::size_t* bytes) {
    auto gpu = std::make_unique<GpuMesh>();
    gpu->source = mesh;
    const render::InterleavedVertices vertices = render::interleavedVertices(mesh);
    if (vertices.data.empty()) return gpu;
    gpu->centre = vertices.centre;
    gl->glGenVertexArrays(1, &gpu->vao);
    gl->glBindVertexArray(gpu->vao);
    gl->glGenBuffers(1, &gpu->vbo);
    gl->glBindBuffer(GL_ARRAY_BUFFER, gpu->vbo);
    const auto vbytes = static_cast<GLsizeiptr>(vertices.data.size() * sizeof(float));
    gl->glBufferData(GL_ARRAY_BUFFER, vbytes, vertices.data.data(), GL_STATIC_DRAW);
    gl->glGenBuffers(1, &gpu->ebo);
    gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu->ebo);
    const auto ibytes = static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t));
    gl->glBufferData(GL_ELEMENT_ARRAY_BUFFER, ibytes, mesh.indices.data(), GL_STATIC_DRAW);
    gl->glEnableVertexAttribArray(0);
    gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl->glEnableVertexAttribArray(1);
    gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                              reinterpret_cast<const void*>(3 * sizeof(float)));
    gl->glBindVertexArray(0);
    gpu->index_count = static_cast<GLsizei>(mesh.indices.size());
    if (bytes) *bytes += static_cast<std::size_t>(vbytes + ibytes);
    if (mesh.triangleCount() > kCoarseTriangles) {
      gpu->coarse = upload(coarseMesh(mesh, kCoarseTriangles / 2), bytes);
      gpu->coarse->centre = gpu->centre;  // the same depth order as the full mesh
    }
    return gpu;
  }

  void release(GpuMesh& gpu) {
    if (gpu.coarse) release(*gpu.coarse);
    if (gpu.vao) gl->glDeleteVertexArrays(1, &gpu.vao);
    if (gpu.vbo) gl->glDeleteBuffers(1, &gpu.vbo);
    if (gpu.ebo) gl->glDeleteBuffers(1, &gpu.ebo);
    gpu.vao = gpu.vbo = gpu.ebo = 0;
    gpu.index_count = 0;
  }

  std::size_t setScene(const render::Scene& next) {
    std::size_t bytes = 0;
    std::vector<std::unique_ptr<GpuMesh>> kept;
    instance_mesh.assign(next.meshes.size(), -1);
    for (std::size_t i = 0; i < next.meshes.size(); ++i) {
      const render::Mesh& mesh = next.meshes[i];
      std::unique_ptr<GpuMesh> gpu;
      for (auto& old : meshes) {
        if (old && sameMesh(old->source, mesh)) {
          gpu = std::move(old);
          break;
        }
      }
      if (!gpu) gpu = upload(mesh, &bytes);
      instance_mesh[i] = static_cast<int>(kept.size());
      kept.push_back(std::move(gpu));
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
      LineRange range{static_cast<GLint>(xyz.size() / 3),
                      static_cast<GLsizei>(set.points.size() / 2 * 2), set.color, set.width_px};
      for (std::size_t k = 0; k < static_cast<std::size_t>(range.count); ++k) {
        const auto& p = set.points[k];
        xyz.insert(xyz.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())});
      }
      lines.push_back(range);
    }
    gl->glBindVertexArray(line_vao);
    gl->glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    gl->glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)),
                     xyz.empty() ? nullptr : xyz.data(), GL_STATIC_DRAW);
    gl->glEnableVertexAttribArray(0);
    gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl->glBindVertexArray(0);
    bytes += xyz.size() * sizeof(float);

    bounds = render::sceneBounds(next);
    scene = next;
    scene.meshes.clear();
    check("upload");
    return bytes;
  }

  void drawItem(const DrawItem& item, const Eigen::Matrix4f& V) {
    const Eigen::Matrix4f model_view = V * item.X_WM;
    const Eigen::Matrix3f normal_matrix = model_view.topLeftCorner<3, 3>().inverse().transpose();
    gl->glUniformMatrix4fv(u_model_view, 1, GL_FALSE, model_view.data());
    gl->glUniformMatrix3fv(u_normal_matrix, 1, GL_FALSE, normal_matrix.data());
    const float color[4] = {item.color.r, item.color.g, item.color.b, item.color.a};
    gl->glUniform4fv(u_color, 1, color);
    gl->glUniform1i(u_lit, item.lit ? 1 : 0);
    gl->glBindVertexArray(item.mesh->vao);
    gl->glDrawElements(GL_TRIANGLES, item.mesh->index_count, GL_UNSIGNED_INT, nullptr);
  }

  void draw(const render::Camera& pose, int width, int height, GLuint framebuffer,
            bool interactive) {
    render::CameraSpec spec = scene.camera;
    spec.pose = pose;
    const double aspect = static_cast<double>(width) / std::max(1, height);
    const render::Camera camera = render::resolveCamera(spec, {}, bounds, aspect);
    const Eigen::Matrix4f V = render::viewMatrix(camera).cast<float>();
    const Eigen::Matrix4f P = render::projectionMatrix(camera, aspect).cast<float>();
    const Eigen::Vector3f eye = camera.eye.cast<float>();
    const Eigen::Vector3f forward = (camera.target - camera.eye).normalized().cast<float>();

    if (upload_each_frame && !interactive) {
      for (auto& mesh : meshes) {
        auto fresh = upload(mesh->source, nullptr);
        release(*mesh);
        mesh = std::move(fresh);
      }
    }

    std::vector<DrawItem> items;
    items.reserve(scene.instances.size() + 2 * scene.arrows.size() + scene.points.size());
    const auto add = [&](const GpuMesh* mesh, const Eigen::Matrix4f& X, const render::Color& c,
                         bool lit) {
      if (mesh == nullptr || mesh->index_count == 0) return;
      DrawItem item{mesh, X, c, lit, 0.0f};
      item.depth = forward.dot((X * mesh->centre.homogeneous()).head<3>() - eye);
      items.push_back(item);
    };
    for (const auto& instance : scene.instances) {
      if (instance.mesh < 0 || instance.mesh >= static_cast<int>(instance_mesh.size())) continue;
      const GpuMesh* mesh = meshes[static_cast<std::size_t>(instance_mesh[instance.mesh])].get();
      if (interactive && mesh->coarse) mesh = mesh->coarse.get();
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
      add(unit[0].get(), shaft.matrix().cast<float>(), arrow.color, true);
      add(unit[1].get(), tip.matrix().cast<float>(), arrow.color, true);
    }
    for (const auto& point : scene.points) {
      const Eigen::Affine3d X = Eigen::Translation3d(point.position) * Eigen::Scaling(point.radius);
      add(unit[2].get(), X.matrix().cast<float>(), point.color, true);
    }
    std::vector<const DrawItem*> opaque, translucent;
    for (const auto& item : items) (item.color.a >= 1.0f ? opaque : translucent).push_back(&item);
    std::stable_sort(translucent.begin(), translucent.end(),
                     [](const DrawItem* a, const DrawItem* b) { return a->depth > b->depth; });

    gl->glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl->glViewport(0, 0, width, height);
    const render::Color& bg = scene.background;
    gl->glClearColor(bg.r, bg.g, bg.b, bg.a);
    gl->glClearDepth(1.0);
    gl->glDepthMask(GL_TRUE);
    gl->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl->glEnable(GL_DEPTH_TEST);
    gl->glDepthFunc(GL_LEQUAL);
    gl->glDisable(GL_CULL_FACE);
    gl->glDisable(GL_BLEND);
    gl->glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

    gl->glUseProgram(mesh_program);
    gl->glUniformMatrix4fv(u_projection, 1, GL_FALSE, P.data());
    for (const DrawItem* item : opaque) drawItem(*item, V);

    if (!lines.empty()) {
      const Eigen::Matrix4f VP = P * V;
      gl->glUseProgram(line_program);
      gl->glUniformMatrix4fv(u_line_mvp, 1, GL_FALSE, VP.data());
      gl->glBindVertexArray(line_vao);
      for (const LineRange& range : lines) {
        const float color[4] = {range.color.r, range.color.g, range.color.b, range.color.a};
        gl->glUniform4fv(u_line_color, 1, color);
        gl->glLineWidth(std::clamp(range.width, line_width_range[0], line_width_range[1]));
        if (range.color.a < 1.0f) {
          gl->glEnable(GL_BLEND);
        } else {
          gl->glDisable(GL_BLEND);
        }
        gl->glDrawArrays(GL_LINES, range.first, range.count);
      }
      gl->glLineWidth(1.0f);
      gl->glDisable(GL_BLEND);
    }

    if (!translucent.empty()) {
      gl->glUseProgram(mesh_program);
      gl->glEnable(GL_BLEND);
      gl->glDepthMask(GL_FALSE);
      gl->glEnable(GL_CULL_FACE);
      // As GlSceneRenderer: translucent surfaces pulled forward win depth ties, back faces
      // before front faces.
      gl->glEnable(GL_POLYGON_OFFSET_FILL);
      gl->glPolygonOffset(0.0f, -8.0f);
      for (const DrawItem* item : translucent) {
        gl->glCullFace(GL_FRONT);
        drawItem(*item, V);
        gl->glCullFace(GL_BACK);
        drawItem(*item, V);
      }
      gl->glDisable(GL_POLYGON_OFFSET_FILL);
      gl->glDisable(GL_CULL_FACE);
      gl->glDepthMask(GL_TRUE);
      gl->glDisable(GL_BLEND);
    }
    gl->glBindVertexArray(0);
    gl->glUseProgram(0);
    check("drawing");
  }
};

ViewRenderer::ViewRenderer(QOpenGLFunctions_3_3_Core* gl) : impl_(std::make_unique<Impl>(gl)) {}

ViewRenderer::~ViewRenderer() = default;

void ViewRenderer::setScene(const render::Scene& scene) {
  last_upload_bytes_ = impl_->setScene(scene);
}

void ViewRenderer::draw(const render::Camera& camera, int width, int height, unsigned framebuffer) {
  if (width < 1 || height < 1) return;
  impl_->draw(camera, width, height, framebuffer, interactive_);
}

bool ViewRenderer::uploadsEachFrame() const { return impl_->upload_each_frame; }

std::string ViewRenderer::description() const {
  const auto text = [&](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(impl_->gl->glGetString(name));
    return std::string(s ? s : "?");
  };
  return text(GL_RENDERER) + ", " + text(GL_VERSION);
}

}  // namespace prehensile::gui
