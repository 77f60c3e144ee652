#include "grasp_view.hpp"

#include <QElapsedTimer>
#include <QFont>
#include <QFontMetrics>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QSurfaceFormat>
#include <QTimer>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "prehensile/render/gl_scene_renderer.hpp"

namespace prehensile::gui {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

namespace {

constexpr int kBarTrack = 60;  // pixels: the range of a legend bar

// Paints the legend box (entries, then bars) at the top-left of `painter`'s device; returns
// its size.
QSize paintLegend(QPainter* painter, const std::vector<render::LegendEntry>& legend,
                  const std::vector<render::LegendBar>& bars) {
  if (legend.empty() && bars.empty()) return {};
  const QFontMetrics metrics(QFont{});
  const int line = metrics.height() + 4;
  int inner = 0;  // widest row right of the left margin
  for (const auto& entry : legend) {
    inner = std::max(inner, 22 + metrics.horizontalAdvance(QString::fromStdString(entry.label)));
  }
  for (const auto& bar : bars) {
    inner = std::max(inner,
                     kBarTrack + 8 + metrics.horizontalAdvance(QString::fromStdString(bar.label)));
  }
  const QSize size(inner + 18, line * int(legend.size() + bars.size()) + 10);
  if (!painter) return size;
  painter->setRenderHint(QPainter::Antialiasing);
  painter->setFont(QFont{});
  painter->setPen(QColor(190, 190, 190));
  painter->setBrush(QColor(255, 255, 255, 225));
  painter->drawRoundedRect(QRectF(0.5, 0.5, size.width() - 1, size.height() - 1), 4, 4);
  int y = 5;
  for (const auto& entry : legend) {
    const auto& c = entry.color;
    painter->setPen(QColor(120, 120, 120));
    painter->setBrush(QColor::fromRgbF(c.r, c.g, c.b));
    painter->drawRect(8, y + (line - 12) / 2, 14, 12);
    painter->setPen(QColor(30, 30, 30));
    painter->drawText(QRect(30, y, inner, line), Qt::AlignVCenter,
                      QString::fromStdString(entry.label));
    y += line;
  }
  for (const auto& bar : bars) {
    // As render's legend: the track is the range, filled from zero to the value.
    const QRectF track(8, y + (line - 12) / 2, kBarTrack, 12);
    const double span = bar.upper - bar.lower;
    const auto at = [&](double v) {
      const double f = span > 0.0 ? std::clamp((v - bar.lower) / span, 0.0, 1.0) : 0.5;
      return track.left() + f * track.width();
    };
    const double zero = at(0.0), value = std::isfinite(bar.value) ? at(bar.value) : zero;
    painter->setPen(QColor(120, 120, 120));
    painter->setBrush(Qt::white);
    painter->drawRect(track);
    painter->setPen(Qt::NoPen);
    painter->setBrush(QColor::fromRgbF(bar.color.r, bar.color.g, bar.color.b));
    painter->drawRect(QRectF(std::min(zero, value), track.top() + 1,
                             std::max(1.0, std::abs(value - zero)), track.height() - 2));
    painter->setPen(QColor(30, 30, 30));
    painter->drawText(QRect(16 + kBarTrack, y, inner, line), Qt::AlignVCenter,
                      QString::fromStdString(bar.label));
    y += line;
  }
  return size;
}

class LegendOverlay : public QWidget {
 public:
  explicit LegendOverlay(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
  }
  void setLegend(std::vector<render::LegendEntry> legend, std::vector<render::LegendBar> bars) {
    legend_ = std::move(legend);
    bars_ = std::move(bars);
    resize(paintLegend(nullptr, legend_, bars_));
    setVisible(!legend_.empty() || !bars_.empty());
    update();
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter painter(this);
    paintLegend(&painter, legend_, bars_);
  }

 private:
  std::vector<render::LegendEntry> legend_;
  std::vector<render::LegendBar> bars_;
};

}  // namespace

GraspView::GraspView(QWidget* parent) : QOpenGLWidget(parent) {
  // The renderer needs GL 3.3 core; multisampling comes from the widget's framebuffer.
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setSamples(4);
  setFormat(format);
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
  rest_timer_ = new QTimer(this);
  rest_timer_->setSingleShot(true);
  rest_timer_->setInterval(250);
  connect(rest_timer_, &QTimer::timeout, this, [this] {
    if (renderer_ && renderer_->interactive()) {
      renderer_->setInteractive(false);
      update();  // the full-detail frame
    }
  });
  legend_ = new LegendOverlay(this);
  legend_->move(8, 8);
  legend_->hide();
}

GraspView::~GraspView() {
  // GL objects must be deleted with their context current.
  makeCurrent();
  renderer_.reset();
  doneCurrent();
}

Eigen::Vector3d GraspView::forward() const {
  const double y = yaw_deg_ * kDeg, p = pitch_deg_ * kDeg;
  return -Eigen::Vector3d(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p));
}

Eigen::Vector3d GraspView::up() const {
  // The derivative of the eye direction by pitch: perpendicular to forward and continuous
  // through the poles, so the top view has a defined up.
  const double y = yaw_deg_ * kDeg, p = pitch_deg_ * kDeg;
  return Eigen::Vector3d(-std::sin(p) * std::cos(y), -std::sin(p) * std::sin(y), std::cos(p));
}

render::Camera GraspView::camera() const {
  render::Camera c;
  c.target = target_;
  c.eye = target_ - distance_ * forward();
  c.up = up();
  c.fov_y_deg = fov_y_deg_;
  return c;  // clip distances 0: the renderer fits them to the scene
}

void GraspView::setScene(render::Scene scene, bool refit) {
  scene_ = std::move(scene);
  scene_uploaded_ = false;  // uploaded on the next paint, with the context current
  updateLegend();
  const auto& grasp_forward = scene_.camera.grasp_forward;
  if (follow_grasp_ && grasp_forward && (forward() - grasp_forward->normalized()).norm() > 1e-3) {
    lookAlong(*grasp_forward, render::viewUp(*grasp_forward));
    fitToScene();
  } else if (refit) {
    fitToScene();
  } else {
    scene_.camera.pose = camera();
    update();
  }
}

void GraspView::fitToScene() {
  const auto points = render::framingPoints(scene_);
  if (!points.empty()) {
    const double aspect = height() > 0 ? double(width()) / height() : 4.0 / 3.0;
    render::Camera c = render::framePoints(points, forward(), up(), fov_y_deg_, aspect, 1.08);
    if ((!scene_.legend.empty() || !scene_.legend_bars.empty()) && width() > 0 && height() > 0) {
      // The legend covers the top-left corner: frame the scene beside it or below it,
      // whichever shows it larger (as prehensile-cli render does).
      const QSize legend = paintLegend(nullptr, scene_.legend, scene_.legend_bars) + QSize(16, 16);
      render::PictureRegion beside, below;
      beside.x0 = std::min(0.5, -1.0 + 2.0 * legend.width() / width());
      below.y1 = std::max(-0.5, 1.0 - 2.0 * legend.height() / height());
      const render::Camera a =
          render::framePoints(points, forward(), up(), fov_y_deg_, aspect, 1.08, beside);
      const render::Camera b =
          render::framePoints(points, forward(), up(), fov_y_deg_, aspect, 1.08, below);
      c = (a.eye - a.target).norm() <= (b.eye - b.target).norm() ? a : b;
    }
    distance_ = (c.eye - c.target).norm();
    // The orbit camera has no lens shift: the same picture, near enough, by moving the camera
    // sideways so that the target appears at the region's centre.
    const double t = std::tan(0.5 * fov_y_deg_ * kDeg);
    const Eigen::Vector3d right = forward().cross(up()).normalized();
    target_ = c.target - right * (c.lens_shift.x() * t * aspect * distance_) -
              up() * (c.lens_shift.y() * t * distance_);
  }
  scene_.camera.pose = camera();
  update();
}

void GraspView::setViewPreset(render::ViewPreset preset) {
  Eigen::Vector3d f, u;
  render::presetDirection(preset, f, u);
  follow_grasp_ = preset == render::ViewPreset::kGrasp;
  if (follow_grasp_ && scene_.camera.grasp_forward) {
    f = scene_.camera.grasp_forward->normalized();
    u = render::viewUp(f);
  }
  lookAlong(f, u);
  fitToScene();
}

void GraspView::lookAlong(const Eigen::Vector3d& f, const Eigen::Vector3d& u) {
  pitch_deg_ = std::asin(std::clamp(-f.z(), -1.0, 1.0)) / kDeg;
  if (std::abs(f.z()) > 0.999) {
    // Straight down: the yaw is fixed by the picture's up (+y for "top").
    yaw_deg_ = std::atan2(-u.y(), -u.x()) / kDeg;
  } else {
    yaw_deg_ = std::atan2(-f.y(), -f.x()) / kDeg;
  }
}

void GraspView::userMoved() {
  follow_grasp_ = false;
  interacting();
  update();
}

void GraspView::initializeGL() {
  try {
    QOpenGLContext* gl_context = context();
    if (!gl_context) throw std::runtime_error("no OpenGL context");
    renderer_ = std::make_unique<render::GlSceneRenderer>([gl_context](const char* name) {
      return reinterpret_cast<void*>(gl_context->getProcAddress(name));
    });
    // The renderer uploads meshes before each frame on software rasterisers (faster there,
    // docs/workbench.md); these override its choice.
    if (std::getenv("PREHENSILE_VIEW_UPLOAD_EACH_FRAME")) renderer_->setUploadEachFrame(true);
    if (std::getenv("PREHENSILE_VIEW_KEEP_BUFFERS")) renderer_->setUploadEachFrame(false);
    description_ = QString::fromStdString(renderer_->description());
    scene_uploaded_ = false;
  } catch (const std::exception& e) {
    renderer_.reset();
    description_ = QString::fromStdString(e.what());
    emit rendererFailed(tr("The 3D view cannot draw: %1").arg(description_));
  }
}

void GraspView::paintGL() {
  const qreal ratio = devicePixelRatioF();
  const int w = std::max(1, int(std::lround(width() * ratio)));
  const int h = std::max(1, int(std::lround(height() * ratio)));
  if (!renderer_ || scene_.meshes.empty()) {
    QPainter painter(this);
    painter.fillRect(rect(), Qt::white);
    painter.drawText(rect(), Qt::AlignCenter,
                     renderer_ ? tr("Open or set up a problem") : description_);
    return;
  }
  scene_.camera.pose = camera();
  try {
    QElapsedTimer timer;
    timer.start();
    if (!scene_uploaded_) {
      renderer_->setScene(scene_);
      scene_uploaded_ = true;
    }
    renderer_->draw(camera(), w, h, defaultFramebufferObject());
    last_frame_ms_ = timer.nsecsElapsed() / 1e6;
  } catch (const std::exception& e) {
    renderer_.reset();
    description_ = QString::fromStdString(e.what());
    emit rendererFailed(tr("The 3D view failed: %1").arg(description_));
    return;
  }
}

void GraspView::updateLegend() {
  static_cast<LegendOverlay*>(legend_)->setLegend(scene_.legend, scene_.legend_bars);
}

QImage GraspView::grabImage(QSize size) {
  QImage image;
  double legend_scale = 1.0;
  if (size.isEmpty()) {
    image = grabFramebuffer();
  } else {
    if (size.width() > kMaxExportSide || size.height() > kMaxExportSide || !renderer_) return {};
    image = renderOffscreen(size);
    // The legend grows with the picture, so it reads the same on a large export.
    legend_scale = std::max(1.0, std::min(double(size.width()) / std::max(1, width()),
                                          double(size.height()) / std::max(1, height())));
  }
  if (image.isNull()) return image;
  QPainter painter(&image);
  painter.translate(8 * legend_scale, 8 * legend_scale);
  painter.scale(legend_scale, legend_scale);
  paintLegend(&painter, scene_.legend, scene_.legend_bars);
  return image;
}

QImage GraspView::renderOffscreen(QSize size) {
  makeCurrent();
  QImage image;
  try {
    if (!scene_uploaded_) {
      renderer_->setScene(scene_);
      scene_uploaded_ = true;
    }
    render::Camera c = camera();
    // Keep what the view shows across: a narrower picture sees more vertically instead.
    const double view_aspect = double(std::max(1, width())) / std::max(1, height());
    const double aspect = double(size.width()) / size.height();
    if (aspect < view_aspect) {
      c.fov_y_deg =
          2.0 * std::atan(std::tan(0.5 * c.fov_y_deg * kDeg) * view_aspect / aspect) / kDeg;
    }
    // The renderer's own 4x multisampled framebuffer, resolved and read back.
    const render::Image picture = renderer_->renderToImage(c, size.width(), size.height());
    image = QImage(picture.width, picture.height, QImage::Format_RGBA8888);
    for (int y = 0; y < picture.height; ++y) {
      std::memcpy(image.scanLine(y), picture.pixel(0, y), 4 * std::size_t(picture.width));
    }
  } catch (const std::exception& e) {
    emit rendererFailed(tr("Cannot draw the picture: %1").arg(QString::fromStdString(e.what())));
    image = {};
  }
  doneCurrent();
  return image.convertToFormat(QImage::Format_RGB32);
}

void GraspView::mousePressEvent(QMouseEvent* event) {
  last_mouse_ = press_pos_ = event->position().toPoint();
  press_dragged_ = false;
}

void GraspView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && !press_dragged_ &&
      !(event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier | Qt::AltModifier))) {
    emit clicked(event->position());
  }
}

void GraspView::mouseMoveEvent(QMouseEvent* event) {
  const QPoint p = event->position().toPoint();
  // A few pixels of jitter still count as a click (picking), more is a drag (orbit, pan).
  if ((p - press_pos_).manhattanLength() > 3) press_dragged_ = true;
  const QPoint d = p - last_mouse_;
  last_mouse_ = p;
  if (event->buttons() & Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier)) {
    yaw_deg_ -= 0.4 * d.x();
    pitch_deg_ = std::clamp(pitch_deg_ + 0.4 * d.y(), -89.9, 89.9);
  } else if (event->buttons() & (Qt::RightButton | Qt::MiddleButton | Qt::LeftButton)) {
    // Pan in the view plane, scaled so the point under the cursor follows it.
    const double per_pixel =
        2.0 * distance_ * std::tan(0.5 * fov_y_deg_ * kDeg) / std::max(1, height());
    const Eigen::Vector3d right = forward().cross(up()).normalized();
    target_ += per_pixel * (-d.x() * right + d.y() * up());
  } else {
    return;
  }
  userMoved();
}

void GraspView::interacting() {
  if (renderer_) renderer_->setInteractive(true);
  rest_timer_->start();
}

void GraspView::wheelEvent(QWheelEvent* event) {
  // angleDelta for mouse wheels, pixelDelta for touchpads.
  const double steps = event->angleDelta().y() != 0 ? event->angleDelta().y() / 120.0
                                                    : event->pixelDelta().y() / 40.0;
  distance_ *= std::pow(0.85, steps);
  distance_ = std::max(distance_, 1e-6);
  userMoved();
}

void GraspView::mouseDoubleClickEvent(QMouseEvent*) { fitToScene(); }

}  // namespace prehensile::gui
