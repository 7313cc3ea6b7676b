// The window's exports: the selection as a layout or a table, the curves, the results and
// the head as a figure. Each file is written to a temporary file renamed into place.
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QByteArray>
#include <QSaveFile>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "gui/curve_model.h"
#include "gui/figures.h"
#include "gui/main_window.h"
#include "gui/set_editor.h"
#include "gui/vtk_view.h"
#include "io/csv_writer.h"
#include "io/layout_io.h"
#include "io/results_io.h"

namespace markerlab::gui {

namespace {

void saveText(const QString& path, const QByteArray& text) {
  QSaveFile file(path);  // a temporary file renamed into place on commit
  if (!file.open(QIODevice::WriteOnly) || file.write(text) != text.size() || !file.commit())
    throw std::runtime_error(path.toStdString() +
                             ": cannot write: " + file.errorString().toStdString());
}

}  // namespace

void MainWindow::exportSelectionLayout(const QString& path) const {
  const Actor* actor = actorNamed(currentActor());
  auto r = result(currentActor());
  // The current set, whichever selector chose it (a PFA point, a greedy one, a layout, the
  // edited set).
  const ChartSet current = currentSet();
  const std::optional<ResolvedSet> set =
      r && current.valid() ? resolveShown(*r, current) : std::nullopt;
  if (!actor || !r || !set)
    throw std::runtime_error("no selection to export: run the analysis first");
  saveText(path, QByteArray::fromStdString(
                     layoutToJson(layoutOfSet(*r, actor->layout, set->faceMarkers))));
}

// One row per face marker of the layout, quoted where a name needs it, so that a spreadsheet
// reads an actor called "Ada, take 2" as one cell.
void MainWindow::exportSelectionCsv(const QString& path) const {
  const Actor* actor = actorNamed(currentActor());
  auto r = result(currentActor());
  const SweepPoint* p = currentPoint();
  if (!actor || !r || !p)
    throw std::runtime_error(
        currentSet().valid() ? "the selection CSV holds PFA's restart frequencies: choose a PFA "
                               "point (the layout JSON exports any set)"
                             : "no selection to export: run the analysis first");
  std::string csv = csvRow({"actor", "k", "marker", "mirror", "frequency", "selected"});
  const std::string actorName = currentActor().toStdString();
  const std::string k = std::to_string(currentK());
  for (std::size_t i = 0; i < r->faceMarkerNames.size(); ++i) {
    const bool selected = std::find(p->faceMarkers.begin(), p->faceMarkers.end(),
                                    static_cast<int>(i)) != p->faceMarkers.end();
    const LayoutMarker& m = actor->layout.markers[r->faceMarkerLayoutIndex[i]];
    csv +=
        csvRow({actorName, k, m.name, m.mirror, csvNumber(p->frequency[i]), selected ? "1" : "0"});
  }
  saveText(path, QByteArray::fromStdString(csv));
}

void MainWindow::exportCurveCsv(const QString& path) const {
  StudyAnalysis analysis;
  if (loaded_)
    for (const Actor& a : loaded_->study.actors)
      if (auto r = result(QString::fromStdString(a.name))) analysis.actors.push_back(*r);
  if (analysis.actors.empty())
    throw std::runtime_error("no curves to export: run the analysis first");
  // A table for a spreadsheet: 6 significant digits, not the 17 that curve.csv keeps.
  saveText(path, QByteArray::fromStdString(curveToCsvToRead(analysis)));
}

void MainWindow::saveResults(const QString& folder) {
  // A run does not touch the committed results it would replace, so they can be saved
  // during it (the unsaved question offers that); a load replaces the study they name.
  if (runner_->state() == JobState::Loading)
    throw std::runtime_error("wait for the file being opened before saving");
  if (committed_.empty()) throw std::runtime_error("no results to save: run the analysis first");
  // The results of the last completed run (or opened file) with the parameters they were
  // computed with: never a half run's, never a cancelled run's parameters.
  StudyAnalysis analysis;
  analysis.parameters = parameters_;
  for (const Actor& a : loaded_->study.actors)
    if (auto it = committed_.find(QString::fromStdString(a.name)); it != committed_.end())
      analysis.actors.push_back(*it->second);
  // The study is named in the file, so that File › Open results can show it again.
  const std::string study =
      loaded_->source.startsWith("built-in") ? kBuiltinDemoStudy : loaded_->source.toStdString();
  writeResults(folder.toStdString(), analysis, "markerlab " MARKERLAB_GUI_VERSION, true, study);
  setUnsaved(false);
}

void MainWindow::exportHeadPng(const QString& path, int width, int height, bool scalarBar) {
  const int index = actorIndex(currentActor());
  if (index < 0) throw std::runtime_error("no head to export: open a study first");
  // Offscreen at the asked size with the view's camera: what the researcher sees, larger.
  auto r = result(currentActor());
  renderHeadPng(loaded_->heads[index], loaded_->study.actors[index].layout, r.get(), currentPoint(),
                path.toStdString(), width, height, scalarBar,
                headView_->renderer()->GetActiveCamera());
}

}  // namespace markerlab::gui
