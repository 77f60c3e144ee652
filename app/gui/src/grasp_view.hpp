#pragma once
// The 3D view: the shared GlSceneRenderer drawing into a QOpenGLWidget (GL functions resolved
// through QOpenGLContext::getProcAddress), an orbit camera about a target (left drag orbits,
// right or middle drag pans, wheel zooms), fit-to-scene and the four view presets.

#include <QImage>
#include <QOpenGLWidget>
#include <QPoint>
#include <memory>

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
  /// camera stays, so a grasp updating during a solve does not jump).
  void setScene(render::Scene scene, bool refit);
  const render::Scene& scene() const { return scene_; }

  /// Frames the scene along the current view direction.
  void fitToScene();
  void setViewPreset(render::ViewPreset preset);
  /// The camera that draws the next frame.
  render::Camera camera() const;
  /// The view as a picture, legend included (for PNG export).
  QImage grabImage();
  /// GL_RENDERER and version, or the error when the renderer could not start.
  QString rendererDescription() const { return description_; }

 signals:
  void rendererFailed(const QString& message);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  void updateLegend();
  Eigen::Vector3d forward() const;
  Eigen::Vector3d up() const;

  render::Scene scene_;
  std::unique_ptr<render::GlSceneRenderer> renderer_;
  QString description_;
  // Orbit camera: the eye sits at target - distance * forward(yaw, pitch).
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double distance_ = 1.0;
  double yaw_deg_ = -45.0, pitch_deg_ = 35.26;
  double fov_y_deg_ = 30.0;
  QPoint last_mouse_;
  QWidget* legend_ = nullptr;  // a child widget: QPainter on the renderer's GL state is unsafe
};

}  // namespace prehensile::gui
