// prehensile-view-bench: frame time of the workbench's 3D view on a big mesh object. Builds the
// scene the window shows (the mesh object with its contact regions and the hand in its three
// configurations) and draws N frames of a camera orbiting it with the view's renderer
// (render::GlSceneRenderer, geometry kept in GPU buffers) into a multisampled framebuffer like
// the widget's, waiting for each frame to finish.
//
//   prehensile-view-bench [--triangles N] [--frames N] [--size WxH] [--mesh FILE]
//
// Needs an X display for its OpenGL context; without one it runs itself under xvfb-run.
#include <unistd.h>

#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLVersionFunctionsFactory>
#include <QTemporaryDir>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "mesh_object.hpp"
#include "picking.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#include "prehensile/render/gl_scene_renderer.hpp"
#include "prehensile/render/scene_builder.hpp"
#include "problem_panel.hpp"

using namespace prehensile;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// A UV sphere of radius r (mm) with about `triangles` faces, as a binary STL.
void writeSphereStl(const std::string& path, int triangles, double r) {
  const int n = std::max(8, static_cast<int>(std::lround(std::sqrt(triangles / 2.0))));
  const auto point = [&](int i, int j) {
    const double theta = std::numbers::pi * i / n, phi = 2.0 * std::numbers::pi * j / n;
    return Eigen::Vector3f(float(r * std::sin(theta) * std::cos(phi)),
                           float(r * std::sin(theta) * std::sin(phi)), float(r * std::cos(theta)));
  };
  std::vector<std::array<Eigen::Vector3f, 3>> faces;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const auto a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      if (i > 0) faces.push_back({a, b, d});      // no sliver at the north pole
      if (i < n - 1) faces.push_back({b, c, d});  // nor at the south pole
    }
  }
  std::ofstream out(path, std::ios::binary);
  char header[80] = "prehensile-view-bench sphere";
  out.write(header, 80);
  const auto count = static_cast<std::uint32_t>(faces.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : faces) {
    const Eigen::Vector3f normal = (f[1] - f[0]).cross(f[2] - f[0]).normalized();
    out.write(reinterpret_cast<const char*>(normal.data()), 12);
    for (const auto& v : f) out.write(reinterpret_cast<const char*>(v.data()), 12);
    const std::uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
}

struct Stats {
  double median = 0, p90 = 0, mean = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.9 * v.size())) - 1)];
  for (double x : v) s.mean += x / v.size();
  return s;
}

render::Camera orbit(const Eigen::Vector3d& target, double distance, int frame, int frames) {
  const double yaw = 2.0 * std::numbers::pi * frame / frames, pitch = 0.45;
  render::Camera c;
  c.target = target;
  c.eye = target + distance * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                              std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  c.up = Eigen::Vector3d::UnitZ();
  c.fov_y_deg = 30.0;
  return c;
}

int usage(const char* message) {
  std::fprintf(stderr,
               "prehensile-view-bench: %s\nusage: prehensile-view-bench [--triangles N] "
               "[--frames N] [--size WxH] [--mesh FILE]\n",
               message);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int triangles = 100000, frames = 120, width = 1280, height = 960;
  std::string mesh_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--triangles" && has) {
      triangles = std::atoi(argv[++i]);
    } else if (a == "--frames" && has) {
      frames = std::atoi(argv[++i]);
    } else if (a == "--size" && has) {
      if (std::sscanf(argv[++i], "%dx%d", &width, &height) != 2) return usage("bad --size");
    } else if (a == "--mesh" && has) {
      mesh_file = argv[++i];
    } else if (a == "--help" || a == "-h") {
      return usage("times the workbench's 3D view");
    } else {
      return usage(("unknown option " + a).c_str());
    }
  }
  if (triangles < 100 || frames < 1 || width < 16 || height < 16) return usage("bad numbers");

  // The GL context comes from the X server, as in the workbench.
  if (!std::getenv("DISPLAY") && !std::getenv("PREHENSILE_VIEW_BENCH_NO_XVFB")) {
    setenv("PREHENSILE_VIEW_BENCH_NO_XVFB", "1", 1);
    std::vector<char*> args = {const_cast<char*>("xvfb-run"), const_cast<char*>("-a"),
                               const_cast<char*>("-s"),
                               const_cast<char*>("-screen 0 1280x1024x24")};
    for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
    args.push_back(nullptr);
    execvp("xvfb-run", args.data());
    std::fprintf(stderr, "prehensile-view-bench: no DISPLAY and no xvfb-run (%s)\n",
                 std::strerror(errno));
    return 77;
  }
  qputenv("QT_QPA_PLATFORM", "xcb");
  QGuiApplication app(argc, argv);

  // The scene: the SAH with a mesh object, as the workbench draws it.
  const plugin::HandEntry* entry = plugin::defaultHandRegistry().find("schunk_sah");
  if (!entry) {
    std::fprintf(stderr, "prehensile-view-bench: hand schunk_sah not found\n");
    return 1;
  }
  QTemporaryDir tmp;
  if (mesh_file.empty()) {
    mesh_file = tmp.filePath("sphere.stl").toStdString();
    writeSphereStl(mesh_file, triangles, 40.0);
  }
  gui::MeshLoadRequest request;
  request.file = mesh_file;
  request.unit = "mm";
  request.hand_unit = entry->hand->length_unit;
  for (const Finger& f : entry->hand->fingers) request.finger_names.push_back(f.name);
  const auto t_load = Clock::now();
  const gui::MeshLoadResult loaded = gui::loadMeshObject(request);
  const double load_ms = ms(Clock::now() - t_load);
  if (!loaded.object) {
    std::fprintf(stderr, "prehensile-view-bench: %s\n", loaded.error.c_str());
    return 1;
  }
  GraspProblem problem = gui::withObject(
      defaultProblem(entry->hand, plugin::defaultHandRegistry(), entry->initial_guess),
      loaded.object);
  const HandModel& hand = *entry->hand;
  GraspSolution pose;  // the hand beside the object, at mid-range joints
  pose.q_touching = 0.5 * (hand.dof_lower + hand.dof_upper);
  pose.q_grasping = pose.q_reference = pose.q_touching;
  pose.torques = Eigen::VectorXd::Zero(hand.dofCount());
  pose.X_WP.translation() = Eigen::Vector3d(0, -1.6 * loaded.object->boundingRadius(), 0);
  const auto t_scene = Clock::now();
  render::Scene scene = render::buildGraspScene(problem, pose, {});
  gui::addMeshPatchRegions(scene, problem);
  const double scene_ms = ms(Clock::now() - t_scene);
  std::size_t scene_triangles = 0;
  for (const auto& m : scene.meshes) scene_triangles += m.triangleCount();

  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QOpenGLContext context;
  context.setFormat(format);
  QOffscreenSurface surface;
  surface.setFormat(format);
  surface.create();
  if (!context.create() || !context.makeCurrent(&surface)) {
    std::fprintf(stderr, "prehensile-view-bench: cannot make an OpenGL 3.3 core context\n");
    return 1;
  }
  auto* gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(&context);
  if (!gl || !gl->initializeOpenGLFunctions()) {
    std::fprintf(stderr, "prehensile-view-bench: no OpenGL 3.3 core functions\n");
    return 1;
  }
  // Like QOpenGLWidget with the view's format: 4x multisampling, 24-bit depth.
  QOpenGLFramebufferObjectFormat fbo_format;
  fbo_format.setSamples(4);
  fbo_format.setAttachment(QOpenGLFramebufferObject::Depth);
  QOpenGLFramebufferObject fbo(width, height, fbo_format);

  const render::Bounds bounds = render::sceneBounds(scene);
  const double distance = 3.2 * bounds.radius();
  const Eigen::Vector3d target = bounds.center();

  std::printf(
      "prehensile-view-bench: %zu triangles in the object (%zu in the scene), %dx%d, "
      "%d frames, 4x MSAA framebuffer\n",
      loaded.object->field()->mesh().triangles.size(), scene_triangles, width, height, frames);
  std::printf("  mesh load and repair %.0f ms, scene build %.0f ms\n", load_ms, scene_ms);

  std::vector<double> view_ms, view_cpu_ms, coarse_ms;
  double upload_ms = 0.0;
  bool uploads_each_frame = false;
  std::string description;
  {
    render::GlSceneRenderer view([&context](const char* name) {
      return reinterpret_cast<void*>(context.getProcAddress(name));
    });
    if (std::getenv("PREHENSILE_VIEW_UPLOAD_EACH_FRAME")) view.setUploadEachFrame(true);
    if (std::getenv("PREHENSILE_VIEW_KEEP_BUFFERS")) view.setUploadEachFrame(false);
    description = view.description();
    uploads_each_frame = view.uploadsEachFrame();
    const auto t0 = Clock::now();
    view.setScene(scene);
    gl->glFinish();
    upload_ms = ms(Clock::now() - t0);
    for (int f = -2; f < frames; ++f) {  // two warm-up frames
      const render::Camera camera = orbit(target, distance, f, frames);
      const auto start = Clock::now();
      view.draw(camera, width, height, fbo.handle());
      const auto issued = Clock::now();
      gl->glFinish();
      if (f >= 0) {
        view_ms.push_back(ms(Clock::now() - start));
        view_cpu_ms.push_back(ms(issued - start));
      }
      // The frames the view draws while the camera moves.
      view.setInteractive(true);
      const auto coarse_start = Clock::now();
      view.draw(camera, width, height, fbo.handle());
      gl->glFinish();
      if (f >= 0) coarse_ms.push_back(ms(Clock::now() - coarse_start));
      view.setInteractive(false);
    }
  }
  std::printf("  GL: %s\n", description.c_str());
  const Stats v = stats(view_ms), vc = stats(view_cpu_ms), co = stats(coarse_ms);
  std::printf("  view (GlSceneRenderer, %s): scene upload %.1f ms\n",
              uploads_each_frame ? "meshes uploaded again each frame on this software GL"
                                 : "buffers kept between frames",
              upload_ms);
  std::printf(
      "    at rest (full detail):   median %.1f ms, p90 %.1f ms, %.1f fps (issuing the draw "
      "calls: median %.1f ms)\n",
      v.median, v.p90, 1000.0 / v.median, vc.median);
  std::printf("    orbiting (coarse copy):  median %.1f ms, p90 %.1f ms, %.1f fps\n", co.median,
              co.p90, 1000.0 / co.median);
  context.doneCurrent();
  return 0;
}
