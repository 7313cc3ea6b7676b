#include "chart_export.h"

#include <QAbstractSeries>
#include <QChart>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QImage>
#include <QLegend>
#include <QLegendMarker>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace markerlab::gui {
namespace {

// Logical pixels per inch of the chart's layout for a figure: 1.4 x the 96 of a screen, so
// that the 9-10 pt of the chart's text on screen prints at the 6.5-7 pt journals ask for, and
// lines and markers shrink alike.
constexpr double kLayoutDpi = 96.0 * 1.4;
constexpr double kMmPerInch = 25.4;

[[noreturn]] void fail(const QString& path, const QString& why) {
  throw std::runtime_error(
      QStringLiteral("cannot write the figure %1: %2").arg(path, why).toStdString());
}

void checkArguments(QChart* chart, const QString& path, double widthMm, double heightMm) {
  if (!chart) fail(path, QStringLiteral("no chart"));
  // The negated form also rejects NaN.
  if (!(widthMm > 0.0 && heightMm > 0.0 && widthMm < 10000.0 && heightMm < 10000.0))
    fail(path, QStringLiteral("size %1 x %2 mm is not a figure size").arg(widthMm).arg(heightMm));
}

// Lays the chart out at the figure's size for as long as it lives, then puts it back. The
// chart may be shown in a view: nothing here returns to the event loop in between, so the
// user never sees the figure layout.
class FigureLayout {
 public:
  FigureLayout(QChart* chart, QSizeF logical, const QString& title)
      : chart_(chart), oldSize_(chart->size()), oldTitle_(chart->title()) {
    if (!chart_->scene()) {  // scene->render needs one
      scene_ = std::make_unique<QGraphicsScene>();
      scene_->addItem(chart_);
    }
    for (QAbstractSeries* s : chart_->series())
      if (s->isVisible() && s->property(kExportHiddenProperty).toBool()) {
        Hidden h{s, {}};
        for (QLegendMarker* m : chart_->legend()->markers(s))
          h.legendVisible.push_back(m->isVisible());
        s->setVisible(false);
        hidden_.push_back(std::move(h));
      }
    chart_->setTitle(title);
    chart_->resize(logical);
    settle();
  }
  ~FigureLayout() {
    for (const Hidden& h : hidden_) {
      h.series->setVisible(true);
      // Showing a series shows its legend marker again, also one its owner had hidden.
      const QList<QLegendMarker*> markers = chart_->legend()->markers(h.series);
      for (qsizetype i = 0;
           i < markers.size() && i < static_cast<qsizetype>(h.legendVisible.size()); ++i)
        markers[i]->setVisible(h.legendVisible[i]);
    }
    chart_->setTitle(oldTitle_);
    chart_->resize(oldSize_);
    settle();
    if (scene_) scene_->removeItem(chart_);  // the scene must not delete the caller's chart
  }
  FigureLayout(const FigureLayout&) = delete;
  FigureLayout& operator=(const FigureLayout&) = delete;

  void render(QPainter& painter, const QRectF& target) const {
    const QRectF source = chart_->mapRectToScene(chart_->rect());
    chart_->scene()->render(&painter, target, source, Qt::IgnoreAspectRatio);
  }

 private:
  // QChart lays out on a posted LayoutRequest; the figure is drawn before any event loop runs.
  void settle() {
    if (chart_->layout()) chart_->layout()->activate();
  }

  struct Hidden {
    QAbstractSeries* series;
    std::vector<bool> legendVisible;
  };
  QChart* chart_;
  QSizeF oldSize_;
  QString oldTitle_;
  std::unique_ptr<QGraphicsScene> scene_;
  std::vector<Hidden> hidden_;
};

QSizeF logicalSize(double widthMm, double heightMm) {
  return {widthMm / kMmPerInch * kLayoutDpi, heightMm / kMmPerInch * kLayoutDpi};
}

void commit(QSaveFile& file, const QString& path) {
  if (!file.commit()) fail(path, file.errorString());
}

void open(QSaveFile& file, const QString& path) {
  if (!file.open(QIODevice::WriteOnly)) fail(path, file.errorString());
}

}  // namespace

void exportChartSvg(QChart* chart, const QString& path, double widthMm, double heightMm,
                    const QString& title) {
  checkArguments(chart, path, widthMm, heightMm);
  QSaveFile file(path);
  open(file, path);
  const QSizeF logical = logicalSize(widthMm, heightMm);
  {
    FigureLayout figure(chart, logical, title);
    QSvgGenerator svg;
    svg.setOutputDevice(&file);
    // The file's width and height are size / resolution in mm; the size is whole units, so a
    // fine resolution (0.01 mm) keeps 85 mm from coming out as 84.93 mm.
    constexpr int kSvgDpi = 2540;
    svg.setResolution(kSvgDpi);
    svg.setSize(QSize(static_cast<int>(std::lround(widthMm / kMmPerInch * kSvgDpi)),
                      static_cast<int>(std::lround(heightMm / kMmPerInch * kSvgDpi))));
    svg.setViewBox(QRectF(QPointF(0, 0), logical));
    svg.setTitle(title);
    svg.setDescription(QStringLiteral("MarkerLab curve chart"));
    QPainter painter;
    if (!painter.begin(&svg)) fail(path, QStringLiteral("the SVG generator would not start"));
    figure.render(painter, QRectF(QPointF(0, 0), logical));
    painter.end();
  }
  if (file.error() != QFileDevice::NoError) fail(path, file.errorString());
  commit(file, path);
}

void exportChartPdf(QChart* chart, const QString& path, double widthMm, double heightMm,
                    const QString& title) {
  checkArguments(chart, path, widthMm, heightMm);
  QSaveFile file(path);
  open(file, path);
  {
    FigureLayout figure(chart, logicalSize(widthMm, heightMm), title);
    QPdfWriter pdf(&file);
    pdf.setTitle(title);
    pdf.setCreator(QStringLiteral("MarkerLab"));
    pdf.setResolution(1200);  // device units only: the output is vector
    // The page is the figure: no margins, so that LaTeX places it by its own box.
    pdf.setPageLayout(QPageLayout(QPageSize(QSizeF(widthMm, heightMm), QPageSize::Millimeter,
                                            QString(), QPageSize::ExactMatch),
                                  QPageLayout::Portrait, QMarginsF(0, 0, 0, 0)));
    QPainter painter;
    if (!painter.begin(&pdf)) fail(path, QStringLiteral("the PDF writer would not start"));
    figure.render(painter, QRectF(0, 0, pdf.width(), pdf.height()));
    painter.end();
  }
  if (file.error() != QFileDevice::NoError) fail(path, file.errorString());
  commit(file, path);
}

void exportChartPng(QChart* chart, const QString& path, double widthMm, double heightMm, int dpi,
                    const QString& title) {
  checkArguments(chart, path, widthMm, heightMm);
  if (dpi <= 0 || dpi > 4800) fail(path, QStringLiteral("%1 dpi is not a resolution").arg(dpi));
  const QSize pixels(static_cast<int>(std::lround(widthMm / kMmPerInch * dpi)),
                     static_cast<int>(std::lround(heightMm / kMmPerInch * dpi)));
  QImage image(pixels, QImage::Format_ARGB32_Premultiplied);
  if (image.isNull())
    fail(path, QStringLiteral("no memory for %1 x %2 px").arg(pixels.width()).arg(pixels.height()));
  image.fill(Qt::white);  // a transparent PNG looks broken in most viewers and slides
  const int dotsPerMeter = static_cast<int>(std::lround(dpi / 0.0254));
  image.setDotsPerMeterX(dotsPerMeter);
  image.setDotsPerMeterY(dotsPerMeter);
  {
    FigureLayout figure(chart, logicalSize(widthMm, heightMm), title);
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setRenderHint(QPainter::TextAntialiasing);
    figure.render(painter, QRectF(QPointF(0, 0), QSizeF(pixels)));
  }
  QSaveFile file(path);
  open(file, path);
  if (!image.save(&file, "PNG")) {
    file.cancelWriting();
    fail(path, QStringLiteral("PNG encoding failed"));
  }
  commit(file, path);
}

}  // namespace markerlab::gui
