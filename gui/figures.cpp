#include "figures.h"

#include <vtkCamera.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <QApplication>
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "chart_export.h"
#include "figure_files.h"
#include "curve_chart.h"
#include "curve_model.h"
#include "head_scene.h"
#include "shape_chart.h"
#include "shape_model.h"

namespace markerlab::gui {

namespace fs = std::filesystem;

namespace {

void writeChart(QChart* chart, const fs::path& stem, const QString& title,
                std::vector<fs::path>& written, double heightMm = kFigureHeightMm) {
  const QString base = QString::fromStdString(stem.string());
  exportChartSvg(chart, base + ".svg", kFigureWidthMm, heightMm, title);
  exportChartPdf(chart, base + ".pdf", kFigureWidthMm, heightMm, title);
  exportChartPng(chart, base + ".png", kFigureWidthMm, heightMm, kFigureDpi, title);
  for (const char* ext : {".svg", ".pdf", ".png"}) written.push_back(stem.string() + ext);
}

// The best set's per-expression bars, PFA's of the same size beside a set of another
// selector; false when the best set has no per-shape errors (a plain capture).
bool writeShapeBars(const ActorAnalysis& a, const fs::path& stem, std::vector<fs::path>& written) {
  const std::optional<SetKey> best = bestSetOf(a);
  if (!best) return false;
  const std::optional<ShapeBars> bars = barsOf(a, best->selector, best->count, best->k);
  if (!bars) return false;
  ShapeErrorChart chart;
  chart.setBars(shapeNamesOf(a), *bars, pfaBarsBeside(a, best->selector, best->count));
  writeChart(chart.chart(), stem, QString::fromStdString(a.name) + " — best set per expression",
             written, shapeFigureHeightMm(static_cast<int>(bars->rmse.size())));
  return true;
}

}  // namespace

double shapeFigureHeightMm(int shapes) {
  // Two bars and a 7 pt label per shape need about 3.5 mm; never shorter than the curve's.
  return std::clamp(18.0 + 3.5 * shapes, kFigureHeightMm, 240.0);
}

void renderHeadPng(const HeadModel& model, const Layout& layout, const ActorAnalysis* analysis,
                   const SweepPoint* point, const fs::path& path, int width, int height,
                   bool scalarBar, vtkCamera* camera) {
  renderHeadPng(
      model, layout,
      [&](HeadScene& scene) {
        if (analysis && point) scene.setSelection(*analysis, *point);
      },
      path, width, height, scalarBar, camera);
}

void renderHeadPng(const HeadModel& model, const Layout& layout,
                   const std::function<void(HeadScene&)>& configure, const fs::path& path,
                   int width, int height, bool scalarBar, vtkCamera* camera) {
  // A scene of its own: the window on screen is never resized or disturbed.
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(1, 1, 1);
  renderer->SetBackgroundAlpha(1);
  window->AddRenderer(renderer);
  HeadScene scene(renderer);
  scene.setModel(model, layout);
  if (configure) configure(scene);
  scene.setScalarBarVisible(scalarBar);
  scene.setScalarBarFontSize(std::max(12, height / 45));
  if (camera) renderer->GetActiveCamera()->DeepCopy(camera);
  renderer->ResetCameraClippingRange();
  window->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  // Written beside the target and renamed over it: never half a picture under its name.
  const fs::path temp = path.string() + ".tmp.png";
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->SetFileName(temp.string().c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !fs::exists(temp, ec)) {
    fs::remove(temp, ec);
    throw std::runtime_error(path.string() + ": cannot write the PNG");
  }
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw std::runtime_error(path.string() + ": cannot rename into place: " + ec.message());
  }
}

std::vector<fs::path> writeFigures(const Study& study, const StudyAnalysis& analysis,
                                   const fs::path& folder) {
  if (const std::string why = figuresUnavailableReason(); !why.empty())
    throw std::runtime_error("cannot write figures: " + why);
  // The charts need a QApplication; a command-line run has none and shows no window.
  std::unique_ptr<QApplication> app;
  static int argc = 1;
  static char name[] = "markerlab-figures";
  static char* argv[] = {name, nullptr};
  if (!QCoreApplication::instance()) {
    if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 1);
    app = std::make_unique<QApplication>(argc, argv);
  }
  std::vector<fs::path> written;
  CurveChart all;
  for (const ActorAnalysis& a : analysis.actors) {
    const Actor* actor = nullptr;
    for (const Actor& candidate : study.actors)
      if (candidate.name == a.name) actor = &candidate;
    if (!actor) throw std::runtime_error("no actor '" + a.name + "' in the study for its figures");
    const ActorCurve curve = curveFromAnalysis(a);
    CurveChart one;
    one.setCurve(curve);
    all.setCurve(curve);
    writeChart(one.chart(), folder / (figureStem(a.name) + ".curve"), QString::fromStdString(a.name),
               written);
    writeShapeBars(a, folder / (figureStem(a.name) + ".shapes"), written);
    const HeadModel head = makeHeadModel(*actor);
    const SweepPoint* best = a.best >= 0 ? &a.sweep[a.best] : nullptr;
    const fs::path headPath = folder / (figureStem(a.name) + ".head.png");
    renderHeadPng(head, actor->layout, &a, best, headPath, 1600, 1200, true);
    written.push_back(headPath);
  }
  writeChart(all.chart(), folder / "curves", QString(), written);
  return written;
}

}  // namespace markerlab::gui
