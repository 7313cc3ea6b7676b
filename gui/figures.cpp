#include "figures.h"

#include <vtkCamera.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <QApplication>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "chart_export.h"
#include "figure_files.h"
#include "curve_chart.h"
#include "curve_model.h"
#include "head_scene.h"

namespace markerlab::gui {

namespace fs = std::filesystem;

namespace {

void writeChart(CurveChart& chart, const fs::path& stem, const QString& title,
                std::vector<fs::path>& written) {
  const QString base = QString::fromStdString(stem.string());
  exportChartSvg(chart.chart(), base + ".svg", kFigureWidthMm, kFigureHeightMm, title);
  exportChartPdf(chart.chart(), base + ".pdf", kFigureWidthMm, kFigureHeightMm, title);
  exportChartPng(chart.chart(), base + ".png", kFigureWidthMm, kFigureHeightMm, kFigureDpi, title);
  for (const char* ext : {".svg", ".pdf", ".png"}) written.push_back(stem.string() + ext);
}

}  // namespace

void renderHeadPng(const HeadModel& model, const Layout& layout, const ActorAnalysis* analysis,
                   const SweepPoint* point, const fs::path& path, int width, int height,
                   bool scalarBar, vtkCamera* camera) {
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
  if (analysis && point) scene.setSelection(*analysis, *point);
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
    writeChart(one, folder / (figureStem(a.name) + ".curve"), QString::fromStdString(a.name),
               written);
    const HeadModel head = makeHeadModel(*actor);
    const SweepPoint* best = a.best >= 0 ? &a.sweep[a.best] : nullptr;
    const fs::path headPath = folder / (figureStem(a.name) + ".head.png");
    renderHeadPng(head, actor->layout, &a, best, headPath, 1600, 1200, true);
    written.push_back(headPath);
  }
  writeChart(all, folder / "curves", QString(), written);
  return written;
}

}  // namespace markerlab::gui
