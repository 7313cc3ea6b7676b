// What the window shows of a set chosen on the chart, whichever selector chose it: its markers
// on the head and in the animation, the chart's ring, its per-expression bars; and of a shape
// chosen on the bars: the markers that see it most, and the frame where it is strongest.
#include <QLabel>
#include <algorithm>

#include "core/animation/shape_focus.h"
#include "gui/animation_view.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/shape_chart.h"
#include "gui/shape_model.h"
#include "gui/vtk_view.h"

namespace markerlab::gui {

namespace {

// How many markers a shape points at, and from what share of the largest displacement: the
// few that move most, not every marker the shape nudges.
constexpr int kShapeMarkers = 6;
constexpr double kShapeMarkerFraction = 0.5;

}  // namespace

void MainWindow::selectSet(const ChartSet& set) {
  if (set.actor != currentActor_) selectActor(set.actor);
  // PFA's sets are the sweep's: the k slider, the frequencies and the exports follow them.
  if (set.selector == kPfa) return selectK(set.k);
  auto r = result(currentActor_);
  if (!r) return;
  const std::optional<ResolvedSet> resolved = resolveSet(*r, set.selector, set.count, set.k);
  if (!resolved) return;
  currentSet_ = set;
  currentK_ = -1;  // no sweep point: the slider's k is not what is shown
  // A selector that is not PFA has no restarts: its set is chosen or not (frequency 1 or 0).
  std::vector<double> frequency(headScene_->layout().markers.size(), 0.0);
  std::vector<char> selected(frequency.size(), 0);
  for (int m : resolved->faceMarkers) {
    frequency[r->faceMarkerLayoutIndex[m]] = 1.0;
    selected[r->faceMarkerLayoutIndex[m]] = 1;
  }
  headScene_->setSelection(frequency, selected);
  headView_->requestRender();
  kLabel_->setText(setLabel(set.selector, set.count, set.k));
  chart_->setSelected(set);
  animation_->setComparedSet(resolved->faceMarkers, 0);
  refreshShapeBars();
}

void MainWindow::refreshShapeBars() {
  auto r = result(currentActor_);
  const std::optional<ShapeBars> bars =
      r && currentSet_.valid()
          ? barsOf(*r, currentSet_.selector, currentSet_.count, currentSet_.k)
          : std::nullopt;
  headScene_->setHighlighted({});
  if (!bars) return shapes_->clear();
  shapes_->setHighlightedShape(-1);
  shapes_->setBars(shapeNamesOf(*r), *bars, pfaBarsBeside(*r, currentSet_.selector,
                                                          currentSet_.count));
}

void MainWindow::showShape(int shape) {
  auto r = result(currentActor_);
  if (!r || !r->basis) return;
  std::vector<int> layoutMarkers;
  for (int m : markersSeeingShape(*r->basis, shape, kShapeMarkers, kShapeMarkerFraction))
    layoutMarkers.push_back(r->faceMarkerLayoutIndex[m]);
  headScene_->setHighlighted(layoutMarkers);
  headView_->requestRender();
  // The animation plays the first take, whose complete-set weights say where the shape peaks.
  if (!r->referenceWeights.empty())
    if (const int frame = strongestFrame(r->referenceWeights.front(), shape); frame >= 0)
      animation_->setFrame(frame);
}

}  // namespace markerlab::gui
