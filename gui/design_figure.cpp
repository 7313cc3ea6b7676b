#include "design_figure.h"

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkDataSet.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkMapper.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPainterPath>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "design_scene.h"
#include "figure_files.h"
#include "head_scene.h"

#include <QColor>

namespace markerlab::gui {

namespace fs = std::filesystem;

namespace {

constexpr double kDpi = 300.0;
// The skin in front of a visible marker is its own neighbourhood: a pixel's footprint, and
// depth-buffer rounding.
constexpr double kSeenWithinMm = 3.0;

// The window's pixels, rows top down.
QImage grab(vtkRenderWindow* window) {
  auto filter = vtkSmartPointer<vtkWindowToImageFilter>::New();
  filter->SetInput(window);
  filter->SetInputBufferTypeToRGB();
  filter->ReadFrontBufferOff();
  filter->Update();
  vtkImageData* data = filter->GetOutput();
  int size[3];
  data->GetDimensions(size);
  const auto* rgb = static_cast<const unsigned char*>(data->GetScalarPointer());
  QImage image(size[0], size[1], QImage::Format_RGB888);
  for (int y = 0; y < size[1]; ++y)  // VTK's rows go bottom up
    std::memcpy(image.scanLine(size[1] - 1 - y), rgb + 3 * static_cast<long>(y) * size[0],
                3 * static_cast<std::size_t>(size[0]));
  return image;
}

// Points without faces: the candidates, drawn as dots.
bool isPointCloud(vtkActor* actor) {
  vtkPolyData* data = vtkPolyData::SafeDownCast(actor->GetMapper()->GetInput());
  return data && data->GetNumberOfPolys() == 0;
}

// The head rendered offscreen, and its scene kept for the numbers' positions.
struct Rendered {
  vtkSmartPointer<vtkRenderWindow> window = vtkSmartPointer<vtkRenderWindow>::New();
  vtkSmartPointer<vtkRenderer> renderer = vtkSmartPointer<vtkRenderer>::New();
  std::unique_ptr<DesignScene> scene;
  QImage image;
  Rendered(const Scans& scans, const Layout& layout, const std::vector<int>& candidates, int width,
           int height, CameraPreset preset = CameraPreset::Front) {
    window->SetOffScreenRendering(1);
    window->SetSize(width, height);
    renderer->SetBackground(1, 1, 1);
    window->AddRenderer(renderer);
    scene = std::make_unique<DesignScene>(renderer);
    scene->show(scans, layout, true);
    scene->setCandidates(candidates);
    scene->head().setCamera(preset);
    renderer->ResetCameraClippingRange();
    // A marker hidden behind the head (a head marker at the back, a site beyond the
    // silhouette) gets no number: with the glyphs hidden, the skin the depth buffer holds at
    // its pixel must be the marker's own.
    window->Render();  // the pipelines' outputs exist from here on
    std::vector<vtkActor*> glyphs;
    vtkActorCollection* actors = renderer->GetActors();
    actors->InitTraversal();
    while (vtkActor* actor = actors->GetNextActor())
      if (actor->GetVisibility() &&
          (vtkGlyph3DMapper::SafeDownCast(actor->GetMapper()) || isPointCloud(actor))) {
        glyphs.push_back(actor);
        actor->VisibilityOff();
      }
    window->Render();
    for (std::size_t m = 0; m < layout.markers.size(); ++m) {
      const Eigen::Vector2d p = scene->project(static_cast<int>(m));
      bool seen = false;
      const auto& v = layout.markers[m].vertex;
      if (std::isfinite(p.x()) && p.x() >= 0 && p.y() >= 0 && p.x() < width && p.y() < height) {
        const double z = renderer->GetZ(static_cast<int>(p.x()), static_cast<int>(p.y()));
        renderer->SetDisplayPoint(p.x(), p.y(), z);
        renderer->DisplayToWorld();
        double w[4];
        renderer->GetWorldPoint(w);
        const Eigen::Vector3d front(w[0] / w[3], w[1] / w[3], w[2] / w[3]);
        // Background at its pixel (a site on the silhouette): nothing in front of it.
        seen = z >= 1.0 || (front - scans.neutral.row(*v).transpose()).norm() < kSeenWithinMm;
      }
      visible.push_back(seen);
    }
    for (vtkActor* actor : glyphs) actor->VisibilityOn();
    window->Render();
    image = grab(window);
  }
  std::vector<char> visible;  // per layout marker
};

[[noreturn]] void fail(const fs::path& path, const QString& why) {
  throw std::runtime_error(path.string() + ": " + why.toStdString());
}

// The actor's right side, the front and the left side, as a technician facing the actor sees
// them: a site beyond the front view's silhouette (the temples, head markers at the back) is
// numbered in a side view.
struct Figure {
  std::vector<std::unique_ptr<Rendered>> views;
  Figure(const Scans& scans, const Layout& layout) {
    for (CameraPreset preset : {CameraPreset::Right, CameraPreset::Front, CameraPreset::Left})
      views.push_back(std::make_unique<Rendered>(
          scans, layout, std::vector<int>{}, kDesignFigureWidth / 3, kDesignFigureHeight, preset));
  }
};

void paintFigure(QPainter& painter, const Figure& figure) {
  double x = 0;
  for (const auto& view : figure.views) {
    const QImage& image = view->image;
    painter.save();
    painter.translate(x, 0);
    painter.drawImage(QRectF(0, 0, image.width(), image.height()), image);
    paintMarkerNumbers(painter, *view->scene, view->visible, image.height(), image.height() / 48.0);
    painter.restore();
    x += image.width();
  }
}

}  // namespace

void paintMarkerNumbers(QPainter& painter, const DesignScene& scene,
                        const std::vector<char>& visible, int height, double fontPixels) {
  QFont font = painter.font();
  font.setPixelSize(std::max(8, static_cast<int>(std::lround(fontPixels))));
  font.setBold(true);
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing);
  const double offset = 0.45 * fontPixels;
  for (std::size_t m = 0; m < scene.layout().markers.size(); ++m) {
    const Eigen::Vector2d p = scene.project(static_cast<int>(m));
    if (!std::isfinite(p.x()) || (m < visible.size() && !visible[m])) continue;
    QPainterPath text;
    // Above and to the right of the site, so the glyph stays visible.
    text.addText(QPointF(p.x() + offset, height - p.y() - offset), font, QString::number(m + 1));
    painter.strokePath(text, QPen(Qt::white, std::max(2.0, fontPixels / 6.0), Qt::SolidLine,
                                  Qt::RoundCap, Qt::RoundJoin));
    painter.fillPath(text, QColor(20, 20, 20));
  }
  painter.restore();
}

QImage renderDesignImage(const Scans& scans, const Layout& layout,
                         const std::vector<int>& candidates, int width, int height, bool numbers) {
  Rendered r(scans, layout, candidates, width, height);
  if (!numbers) return r.image;
  QImage out = r.image.convertToFormat(QImage::Format_RGB32);
  QPainter painter(&out);
  paintMarkerNumbers(painter, *r.scene, r.visible, height, height / 48.0);
  return out;
}

std::vector<fs::path> writeDesignFigures(const Scans& scans, const Layout& layout,
                                         const fs::path& png) {
  const int width = kDesignFigureWidth, height = kDesignFigureHeight;
  const Figure r(scans, layout);
  const double widthMm = width / kDpi * 25.4, heightMm = height / kDpi * 25.4;
  const std::vector<fs::path> files = designFigureFiles(png);
  const fs::path &svgPath = files[1], &pdfPath = files[2];
  {
    QImage image(width, height, QImage::Format_RGB32);
    image.fill(Qt::white);
    {
      QPainter painter(&image);
      paintFigure(painter, r);
    }
    image.setDotsPerMeterX(static_cast<int>(std::lround(kDpi / 0.0254)));
    image.setDotsPerMeterY(static_cast<int>(std::lround(kDpi / 0.0254)));
    QSaveFile file(QString::fromStdString(png.string()));
    if (!file.open(QIODevice::WriteOnly)) fail(png, file.errorString());
    if (!image.save(&file, "PNG")) {
      file.cancelWriting();
      fail(png, "PNG encoding failed");
    }
    if (!file.commit()) fail(png, file.errorString());
  }
  {
    QSaveFile file(QString::fromStdString(svgPath.string()));
    if (!file.open(QIODevice::WriteOnly)) fail(svgPath, file.errorString());
    {
      QSvgGenerator svg;
      svg.setOutputDevice(&file);
      svg.setResolution(static_cast<int>(kDpi));
      svg.setSize(QSize(width, height));
      svg.setViewBox(QRect(0, 0, width, height));
      svg.setTitle("MarkerLab designed layout");
      QPainter painter(&svg);
      paintFigure(painter, r);
    }
    if (!file.commit()) fail(svgPath, file.errorString());
  }
  {
    QSaveFile file(QString::fromStdString(pdfPath.string()));
    if (!file.open(QIODevice::WriteOnly)) fail(pdfPath, file.errorString());
    {
      QPdfWriter pdf(&file);
      pdf.setCreator(QStringLiteral("MarkerLab"));
      pdf.setTitle("MarkerLab designed layout");
      pdf.setResolution(static_cast<int>(kDpi));
      pdf.setPageLayout(QPageLayout(QPageSize(QSizeF(widthMm, heightMm), QPageSize::Millimeter,
                                              QString(), QPageSize::ExactMatch),
                                    QPageLayout::Portrait, QMarginsF(0, 0, 0, 0)));
      QPainter painter(&pdf);
      painter.scale(pdf.width() / static_cast<double>(width),
                    pdf.height() / static_cast<double>(height));
      paintFigure(painter, r);
    }
    if (!file.commit()) fail(pdfPath, file.errorString());
  }
  return files;
}

}  // namespace markerlab::gui
