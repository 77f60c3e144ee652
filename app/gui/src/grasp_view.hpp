#pragma once
// The 3D view: render::GlSceneRenderer (the drawing of `prehensile-cli render`, with the
// scene kept in GPU buffers) drawing into a QOpenGLWidget's framebuffer; Qt supplies only the
// context and its get-proc-address function. On top of it: an orbit camera about a target (left
// drag orbits, right or middle drag pans, wheel zooms), fit-to-scene, the view presets, and clicks
// on the picture reported for picking.

#include <QImage>
#include <QOpenGLWidget>
#include <QPoint>
#include <memory>

class QTimer;

#include "prehensile/render/camera.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {
class GlSceneRenderer;
}

namespace prehensile::gui {

class GraspView : public QOpenGLWidget {
  Q_OBJECT

 public:
  explicit GraspView(QWidget* parent = nullptr);
  ~GraspView() override;

  /// Shows a new scene. `refit`: frame it with the current view direction (otherwise the
  /// camera stays, so a grasp updating during a solve does not jump). While the view follows
  /// the grasp (the grasp preset, until the user turns, pans or zooms the view), a scene whose
  /// grasp is seen from another direction is faced and framed.
  void setScene(render::Scene scene, bool refit);
  const render::Scene& scene() const { return scene_; }

  /// Frames the scene along the current view direction.
  void fitToScene();
  /// Looks along a preset; the grasp preset also makes the view follow the grasp shown.
  void setViewPreset(render::ViewPreset preset);
  bool followsGrasp() const { return follow_grasp_; }
  /// The camera that draws the next frame.
  render::Camera camera() const;
  /// Largest side of an exported picture, in pixels.
  static constexpr int kMaxExportSide = 8192;
  /// The view as a picture, legend included (for PNG export). `size` empty: the view's own
  /// size; else drawn offscreen at that size, seeing at least what the view shows (a
  /// narrower picture widens the field of view). Null when it cannot be drawn.
  QImage grabImage(QSize size = {});
  /// GL_RENDERER and version, or the error when the renderer could not start.
  QString rendererDescription() const { return description_; }
  /// Milliseconds the last paintGL spent drawing (GPU work not waited for).
  double lastFrameMs() const { return last_frame_ms_; }

 signals:
  void rendererFailed(const QString& message);
  /// A left click without drag or modifier at `pixel` (widget coordinates, from the top-left).
  void clicked(const QPointF& pixel);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  void updateLegend();
  QImage renderOffscreen(QSize size);
  /// The camera is moving: draw big meshes coarse until it rests for a moment.
  void interacting();
  Eigen::Vector3d forward() const;
  Eigen::Vector3d up() const;
  /// Sets yaw and pitch to look along `forward` (with `up` when looking straight down).
  void lookAlong(const Eigen::Vector3d& forward, const Eigen::Vector3d& up);
  /// The user moved the camera: stop following the grasp.
  void userMoved();

  render::Scene scene_;
  std::unique_ptr<render::GlSceneRenderer> renderer_;
  bool scene_uploaded_ = false;  // renderer_ holds scene_'s geometry
  QString description_;
  double last_frame_ms_ = 0.0;
  QTimer* rest_timer_ = nullptr;
  QPoint press_pos_;
  bool press_dragged_ = false;
  // Orbit camera: the eye sits at target - distance * forward(yaw, pitch).
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double distance_ = 1.0;
  double yaw_deg_ = -45.0, pitch_deg_ = 35.26;
  double fov_y_deg_ = 30.0;
  bool follow_grasp_ = true;
  QPoint last_mouse_;
  QWidget* legend_ = nullptr;  // a child widget: QPainter on the renderer's GL state is unsafe
};

}  // namespace prehensile::gui
