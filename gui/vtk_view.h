#pragma once
// VTK inside a Qt 6 widget. Debian's VTK Qt module is built for Qt 5, so this is our own small
// adapter: a QOpenGLWidget whose context VTK renders in (vtkGenericOpenGLRenderWindow), VTK's
// frame blitted into the widget's framebuffer. Renders only when asked, requests merged to
// at most about 60 frames a second.
#include <vtkSmartPointer.h>
#include <QImage>
#include <QOpenGLWidget>
#include <QPoint>
#include <QTimer>

class vtkGenericOpenGLRenderWindow;
class vtkRenderWindow;
class vtkRenderer;

namespace markerlab::gui {

class VtkView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  vtkRenderer* renderer() const;
  vtkRenderWindow* renderWindow() const;
  // The frame as the widget shows it, rendered now, in device pixels (rows top down).
  QImage frame();

  // Asks for a new frame. Requests are merged by a single-shot timer, so a burst of changes
  // renders once, at most about 60 times a second (3D Slicer's render throttling).
  void requestRender();

  // The OpenGL 3.2 core profile VTK needs; must be the default before QApplication exists.
  static void setDefaultSurfaceFormat();

 signals:
  // Mouse release without a drag, in widget coordinates (y down), for picking.
  void clicked(QPoint position);
  void hovered(QPoint position);
  // The user moved the camera (drag or wheel): a view sharing it draws again.
  void cameraMoved();
  // The widget's new size (logical pixels), for overlays that need room in pixels.
  void resized(int width, int height);

 protected:
  void initializeGL() override;
  void resizeGL(int width, int height) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void releaseGraphics();
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  QTimer renderTimer_;
  QPoint pressPosition_, lastPosition_;
  Qt::MouseButton dragButton_ = Qt::NoButton;
  bool dragged_ = false;
};

}  // namespace markerlab::gui
