#pragma once
// VTK rendered inside a Qt 6 widget. Debian's VTK Qt module is built for Qt 5, so this small
// adapter renders VTK offscreen (its own context) and paints the frame it reads back. Sharing
// a QOpenGLWidget's context (vtkGenericOpenGLRenderWindow blitting into the widget's
// framebuffer) gave sheared frames under Xvfb + Mesa llvmpipe here; the readback costs a few
// milliseconds a frame and is correct everywhere. What a minimal QOpenGLWidget adapter showed
// (VTK 9.1, Qt 6.4, Mesa; OwnContext off, NoBlit, make-current/is-current observers,
// OpenGLInitContext in initializeGL, state Reset/Push/Pop around Render, pixel-store and
// bindings reset afterwards): the widget's FBO is complete before VTK's Render, Render raises
// GL_INVALID_FRAMEBUFFER_OPERATION, and afterwards the widget's FBO reports
// GL_FRAMEBUFFER_UNSUPPORTED and VTK's display framebuffer INCOMPLETE_MISSING_ATTACHMENT, as
// if VTK attached its buffers to the FBO Qt had bound. Also, after OpenGLInitContext VTK's
// texture unit manager reports 0 units (Qt's context has 192) until OpenGLInit is called;
// that fixes the units but not the framebuffers, with F3D's external-window Start() as well.
// A plain QOpenGLWidget clearing itself is fine on the same machine.
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <QImage>
#include <QPoint>
#include <QTimer>
#include <QWidget>

class vtkRenderWindow;
class vtkRenderer;

namespace markerlab::gui {

class VtkView : public QWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  vtkRenderer* renderer() const;
  vtkRenderWindow* renderWindow() const;
  // The last frame rendered (rendering now if a change is pending), in device pixels.
  QImage frame();

  // Asks for a new frame. Requests are merged by a single-shot timer, so a burst of changes
  // renders once, at most about 60 times a second (3D Slicer's render throttling).
  void requestRender();

  // Kept for callers that set up OpenGL before QApplication; harmless with offscreen VTK.
  static void setDefaultSurfaceFormat();

 signals:
  // Mouse release without a drag, in widget coordinates (y down), for picking.
  void clicked(QPoint position);
  void hovered(QPoint position);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void renderNow();
  vtkSmartPointer<vtkRenderWindow> window_;
  QImage image_;
  bool dirty_ = true;
  vtkSmartPointer<vtkRenderer> renderer_;
  QTimer renderTimer_;
  QPoint pressPosition_, lastPosition_;
  Qt::MouseButton dragButton_ = Qt::NoButton;
  bool dragged_ = false;
};

}  // namespace markerlab::gui
