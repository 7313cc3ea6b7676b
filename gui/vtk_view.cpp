#include "vtk_view.h"

#include <vtkCamera.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <QMouseEvent>
#include <QPainter>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <cmath>
#include <cstring>

namespace markerlab::gui {

void VtkView::setDefaultSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  QSurfaceFormat::setDefaultFormat(format);
}

VtkView::VtkView(QWidget* parent)
    : QWidget(parent),
      window_(vtkSmartPointer<vtkRenderWindow>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()) {
  setMouseTracking(true);
  setMinimumSize(200, 150);
  setAttribute(Qt::WA_OpaquePaintEvent);
  renderer_->SetBackground(1.0, 1.0, 1.0);
  renderer_->SetBackgroundAlpha(1.0);
  window_->SetOffScreenRendering(1);
  window_->SetMultiSamples(0);
  window_->AddRenderer(renderer_);
  renderTimer_.setSingleShot(true);
  renderTimer_.setInterval(16);
  connect(&renderTimer_, &QTimer::timeout, this, [this] { update(); });
}

VtkView::~VtkView() {
  window_->Finalize();
}

vtkRenderer* VtkView::renderer() const {
  return renderer_;
}
vtkRenderWindow* VtkView::renderWindow() const {
  return window_;
}

void VtkView::requestRender() {
  dirty_ = true;
  if (!renderTimer_.isActive()) renderTimer_.start();
}

void VtkView::renderNow() {
  const qreal ratio = devicePixelRatioF();
  const int w = std::max(1, static_cast<int>(width() * ratio));
  const int h = std::max(1, static_cast<int>(height() * ratio));
  window_->SetSize(w, h);
  window_->Render();
  auto pixels = vtkSmartPointer<vtkUnsignedCharArray>::New();
  window_->GetRGBACharPixelData(0, 0, w - 1, h - 1, 0, pixels);
  // VTK's rows run bottom up.
  QImage image(w, h, QImage::Format_RGBA8888);
  const unsigned char* rgba = pixels->GetPointer(0);
  for (int y = 0; y < h; ++y)
    std::memcpy(image.scanLine(h - 1 - y), rgba + static_cast<std::size_t>(y) * w * 4,
                static_cast<std::size_t>(w) * 4);
  image.setDevicePixelRatio(ratio);
  image_ = std::move(image);
  dirty_ = false;
}

QImage VtkView::frame() {
  if (dirty_ || image_.isNull()) renderNow();
  return image_;
}

void VtkView::paintEvent(QPaintEvent*) {
  if (dirty_ || image_.isNull()) renderNow();
  QPainter painter(this);
  painter.drawImage(QPoint(0, 0), image_);
}

void VtkView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  dirty_ = true;
}
void VtkView::mousePressEvent(QMouseEvent* event) {
  pressPosition_ = lastPosition_ = event->position().toPoint();
  dragButton_ = event->button();
  dragged_ = false;
}

void VtkView::mouseMoveEvent(QMouseEvent* event) {
  const QPoint p = event->position().toPoint();
  if (dragButton_ == Qt::NoButton) {
    emit hovered(p);
    return;
  }
  if ((p - pressPosition_).manhattanLength() > 3) dragged_ = true;
  const QPoint d = p - lastPosition_;
  lastPosition_ = p;
  vtkCamera* camera = renderer_->GetActiveCamera();
  if (dragButton_ == Qt::LeftButton) {
    // Orbit about the focal point, as researchers expect from every 3D viewer.
    camera->Azimuth(-0.4 * d.x());
    camera->Elevation(0.4 * d.y());
    camera->OrthogonalizeViewUp();
  } else if (dragButton_ == Qt::RightButton) {
    camera->Dolly(std::pow(1.01, -d.y()));
  } else if (dragButton_ == Qt::MiddleButton) {
    double focal[3], position[3];
    camera->GetFocalPoint(focal);
    camera->GetPosition(position);
    const double scale = camera->GetParallelScale() > 0 ? 1.0 : 1.0;
    const double distance = camera->GetDistance() * scale;
    double up[3], right[3], direction[3];
    camera->GetViewUp(up);
    camera->GetDirectionOfProjection(direction);
    right[0] = direction[1] * up[2] - direction[2] * up[1];
    right[1] = direction[2] * up[0] - direction[0] * up[2];
    right[2] = direction[0] * up[1] - direction[1] * up[0];
    const double k = distance / std::max(1, height());
    for (int a = 0; a < 3; ++a) {
      const double shift = k * (-d.x() * right[a] + d.y() * up[a]);
      focal[a] += shift;
      position[a] += shift;
    }
    camera->SetFocalPoint(focal);
    camera->SetPosition(position);
  }
  renderer_->ResetCameraClippingRange();
  requestRender();
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  if (!dragged_ && event->button() == Qt::LeftButton) emit clicked(event->position().toPoint());
  dragButton_ = Qt::NoButton;
}

void VtkView::wheelEvent(QWheelEvent* event) {
  renderer_->GetActiveCamera()->Dolly(std::pow(1.1, event->angleDelta().y() / 120.0));
  renderer_->ResetCameraClippingRange();
  requestRender();
}

}  // namespace markerlab::gui
