// A set chosen on the chart, whichever selector chose it, made the current selection's set
// (showSelection() draws it on the head, the animation, the chart's ring, the title and the
// tree); its per-expression bars; and of a shape chosen on the bars: the markers that see it
// most, and the frame where it is strongest.
#include <QLabel>
#include <algorithm>

#include "core/animation/shape_focus.h"
#include "gui/animation_view.h"
#include "gui/current_selection.h"
#include "gui/curve_model.h"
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
  // PFA's sets are the sweep's: the k slider, the frequencies and the exports follow them.
  if (set.selector == kPfa) return select(set.actor, set.k);
  auto r = result(set.actor);
  if (!r || !resolveShown(*r, set)) return;
  // The current selection draws every view (showSelection); unchanged, it is drawn again.
  if (!selection_->setSet(studyName(), set.actor, set.selector, set.count)) showSelection(false);
}

ChartSet MainWindow::currentSet() const {
  if (!selection_->selector().isEmpty())
    return {currentActor(), selection_->selector(), selection_->count(), 0};
  const SweepPoint* p = currentPoint();
  if (!p) return {};
  return {currentActor(), kPfa, static_cast<int>(p->faceMarkers.size()), p->k};
}

void MainWindow::refreshShapeBars() {
  auto r = result(currentActor());
  const ChartSet set = currentSet();
  const std::optional<ShapeBars> bars = r && set.valid() ? barsShown(*r, set) : std::nullopt;
  headScene_->setHighlighted({});
  if (!bars) return shapes_->clear();
  shapes_->setHighlightedShape(-1);
  shapes_->setBars(shapeNamesOf(*r), *bars, pfaBarsBeside(*r, set.selector, set.count));
}

void MainWindow::showShape(int shape) {
  auto r = result(currentActor());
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
