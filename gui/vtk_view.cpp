#include "vtk_view.h"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace markerlab::gui {

void VtkView::setDefaultSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

VtkView::VtkView(QWidget* parent)
    : QOpenGLWidget(parent),
      window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()) {
  setMouseTracking(true);
  setMinimumSize(200, 150);
  renderer_->SetBackground(1.0, 1.0, 1.0);
  // Opaque, or the widget composites as transparent over the window.
  renderer_->SetBackgroundAlpha(1.0);
  window_->SetOwnContext(false);
  window_->SetFrameBlitModeToNoBlit();  // paintGL blits VTK's frame itself
  window_->SetMultiSamples(0);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->AddRenderer(renderer_);
  auto events = vtkSmartPointer<vtkCallbackCommand>::New();
  events->SetClientData(this);
  events->SetCallback([](vtkObject*, unsigned long id, void* self, void* callData) {
    QOpenGLContext* context = static_cast<VtkView*>(self)->context();
    if (id == vtkCommand::WindowMakeCurrentEvent) {
      // The context only, not QOpenGLWidget::makeCurrent: that also binds the widget's
      // framebuffer behind the back of VTK's state cache, and VTK then attaches its own
      // buffers to Qt's framebuffer.
      if (context && QOpenGLContext::currentContext() != context)
        context->makeCurrent(context->surface());
    } else if (id == vtkCommand::WindowIsCurrentEvent) {
      *static_cast<bool*>(callData) = context && QOpenGLContext::currentContext() == context;
    }
  });
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, events);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, events);
  renderTimer_.setSingleShot(true);
  renderTimer_.setInterval(16);
  connect(&renderTimer_, &QTimer::timeout, this, [this] { update(); });
}

VtkView::~VtkView() {
  // Before QOpenGLWidget destroys the context: its aboutToBeDestroyed would reach a VtkView
  // whose members are gone.
  if (context()) disconnect(context(), nullptr, this, nullptr);
  releaseGraphics();
}

vtkRenderer* VtkView::renderer() const {
  return renderer_;
}
vtkRenderWindow* VtkView::renderWindow() const {
  return window_;
}

void VtkView::requestRender() {
  if (!renderTimer_.isActive()) renderTimer_.start();
}

void VtkView::releaseGraphics() {
  // VTK's buffers, shaders and textures live in the widget's context: free them while it is
  // still there (the context is replaced when a dock is floated into a window of its own).
  if (!context()) return;
  makeCurrent();
  window_->Finalize();
  doneCurrent();
}

void VtkView::initializeGL() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &VtkView::releaseGraphics,
          Qt::UniqueConnection);
  resizeGL(width(), height());
  window_->SetReadyForRendering(true);
  // The whole initialisation, not OpenGLInitContext alone: that leaves VTK's texture units
  // uncounted (zero), and VTK's framebuffers then lack their attachments.
  window_->OpenGLInit();
}

void VtkView::resizeGL(int width, int height) {
  const qreal ratio = devicePixelRatioF();
  window_->SetSize(std::max(1, static_cast<int>(width * ratio)),
                   std::max(1, static_cast<int>(height * ratio)));
  emit resized(width, height);
}

void VtkView::paintGL() {
  // Qt changed OpenGL state since VTK last looked: VTK's cache starts again from the truth.
  vtkOpenGLState* state = window_->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);  // Qt's default is GL_LESS
  window_->SetReadyForRendering(true);
  window_->Render();
  // VTK's display framebuffer into the widget's.
  QOpenGLExtraFunctions* gl = context()->extraFunctions();
  const int* size = window_->GetSize();
  state->PushReadFramebufferBinding();
  window_->GetDisplayFramebuffer()->Bind(GL_READ_FRAMEBUFFER);
  window_->GetDisplayFramebuffer()->ActivateReadBuffer(0);
  gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  const GLenum colour = GL_COLOR_ATTACHMENT0;
  gl->glDrawBuffers(1, &colour);
  gl->glDisable(GL_SCISSOR_TEST);
  gl->glBlitFramebuffer(0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
  state->PopReadFramebufferBinding();
  state->Pop();
  window_->SetReadyForRendering(false);
}

QImage VtkView::frame() {
  return grabFramebuffer();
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
  emit cameraMoved();
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  if (!dragged_ && event->button() == Qt::LeftButton) emit clicked(event->position().toPoint());
  dragButton_ = Qt::NoButton;
}

void VtkView::wheelEvent(QWheelEvent* event) {
  renderer_->GetActiveCamera()->Dolly(std::pow(1.1, event->angleDelta().y() / 120.0));
  renderer_->ResetCameraClippingRange();
  requestRender();
  emit cameraMoved();
}

}  // namespace markerlab::gui
