// The edited set on the window (issue 12, item 1): the panel that edits it in a dock under the
// study tree, the head's clicks forwarded to it, and the edited set as the current set of
// every view ("edited: 31 markers" in the title, the head's kept markers, a point on the chart,
// the animation, the per-expression bars), scored as `evaluate` scores a layout.
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QSettings>
#include <algorithm>
#include <exception>

#include "core/study/layout_score.h"
#include "gui/animation_view.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/head_scene.h"
#include "gui/layout_edit_panel.h"
#include "gui/main_window.h"
#include "gui/set_editor.h"
#include "gui/shape_chart.h"
#include "gui/shape_model.h"
#include "gui/vtk_view.h"
#include "io/layout_io.h"

namespace markerlab::gui {

void MainWindow::buildEditDock(QDockWidget* study) {
  editor_ = new LayoutEditPanel;
  auto* dock = new QDockWidget("Edit layout", this);
  dock->setObjectName("Edit layout");  // for saveState
  dock->setWidget(editor_);
  // Behind the study tree's tab: the list of markers needs the column's height, and the tree
  // is not needed while a set is edited. Raised when an edit begins.
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  tabifyDockWidget(study, dock);
  // The left column down to the status bar, beside the comparison: the list of markers
  // gets the window's height, the comparison keeps two heads' width.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  study->raise();
  connect(editor_, &LayoutEditPanel::setChanged, this, &MainWindow::onEditedSetChanged);
  connect(editor_, &LayoutEditPanel::scored, this, &MainWindow::onEditedSetScored);
  connect(editor_, &LayoutEditPanel::setChanged, dock, [this, dock, editing = false]() mutable {
    if (editor_->active() && !editing) dock->raise();
    editing = editor_->active();
  });
  connect(editor_, &LayoutEditPanel::measured, this, [this](const QString& line) { log(line); });
  connect(editor_, &LayoutEditPanel::startFromCurrentAsked, this, &MainWindow::editCurrentSet);
  connect(editor_, &LayoutEditPanel::startFromLayoutAsked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Edit a layout",
                                                      QSettings().value("export/folder").toString(),
                                                      "Layout (*.layout.json *.json)");
    if (!path.isEmpty()) editLayoutFile(path);
  });
  connect(editor_, &LayoutEditPanel::saveAsked, this, [this] {
    const QString path = askSavePath(
        "Save edited layout", QString("{actor}.edited%1.layout.json").arg(editor_->set().size()),
        "Layout (*.layout.json)");
    if (path.isEmpty()) return;
    try {
      saveEditedLayout(path);
      log("wrote " + path);
    } catch (const std::exception& e) {
      showError("Save edited layout", e.what());
    }
  });
  connect(headView_, &VtkView::clicked, this, [this](QPoint p) {
    if (editor_->editsOnHead()) toggleMarkerAt(p);
  });
}

namespace {

// The parameters a result was computed with: the running job's for its results.
const AnalysisParameters& parametersOf(
    const QString& actor, const std::map<QString, std::shared_ptr<const ActorAnalysis>>& pending,
    const AnalysisParameters& running, const AnalysisParameters& committed) {
  return pending.count(actor) ? running : committed;
}

}  // namespace

void MainWindow::editCurrentSet() {
  const QString actor = currentActor();
  auto r = result(actor);
  const ChartSet set = currentSet();
  const std::optional<ResolvedSet> start = r && set.valid() ? resolveShown(*r, set) : std::nullopt;
  if (!start)
    return showError("Edit layout",
                     "Choose a set to start from first: run the analysis, then a k or a point "
                     "on the chart; or start from a layout file.");
  if (!r->basis)
    return showError("Edit layout", "Actor " + actor +
                                        " has no scans and basis: a layout is scored by its "
                                        "blendshape weights.");
  editor_->begin({std::shared_ptr<const Study>(loaded_, &loaded_->study), actorIndex(actor), r,
                  parametersOf(actor, pending_, runParameters_, parameters_)},
                 start->faceMarkers,
                 setLabel(set.selector, static_cast<int>(start->faceMarkers.size()), set.k));
}

void MainWindow::editLayoutFile(const QString& path) {
  const QString actor = currentActor();
  auto r = result(actor);
  if (!r || !r->basis)
    return showError("Edit layout",
                     "Run the analysis of an actor with scans first: the edited "
                     "layout is scored against its results.");
  try {
    const Layout layout = readLayout(path.toStdString());
    LayoutToCompare named{path.toStdString(), {}};
    for (int m : layout.faceMarkers()) named.faceMarkers.push_back(layout.markers[m].name);
    editor_->begin({std::shared_ptr<const Study>(loaded_, &loaded_->study), actorIndex(actor), r,
                    parametersOf(actor, pending_, runParameters_, parameters_)},
                   layoutFaceMarkers(*r, named), "layout " + QFileInfo(path).fileName());
  } catch (const std::exception& e) {
    showError("Edit layout", e.what());
  }
}

void MainWindow::saveEditedLayout(const QString& path) const {
  if (!editor_->active() || editor_->set().empty())
    throw std::runtime_error("no edited set to save: start from a set or a layout first");
  const LayoutEditPanel::Source& s = editor_->source();
  writeLayout(path.toStdString(),
              layoutOfSet(*s.analysis, s.study->actors.at(s.actor).layout, editor_->set()));
}

bool MainWindow::toggleMarkerAt(QPoint position) {
  if (!editor_->active() || !headScene_->hasModel()) return false;
  if (editor_->actor() != currentActor()) {
    markerInfo_->setText("The edited set is " + editor_->actor() +
                         "'s: choose that actor to edit it on the head.");
    return false;
  }
  if (selection_->selector() != kEdited) {
    // The head shows another set: a click must not change one that is not on view.
    markerInfo_->setText("The head shows another set: press From current set (Ctrl+E) to edit "
                         "it, or click the edited set's pentagon on the chart.");
    return false;
  }
  const int marker = markerAt(position);
  const ActorAnalysis& a = *editor_->source().analysis;
  const auto it = std::find(a.faceMarkerLayoutIndex.begin(), a.faceMarkerLayoutIndex.end(), marker);
  if (marker < 0 || it == a.faceMarkerLayoutIndex.end()) return false;  // none, or a head marker
  const int faceMarker = static_cast<int>(it - a.faceMarkerLayoutIndex.begin());
  editor_->toggle(faceMarker);
  // Drawn again by now (the current selection changed): say what the click did.
  const LayoutMarker& m = headScene_->layout().markers[marker];
  const bool partnerToo = editor_->pairsLocked() && !m.mirror.empty();
  markerInfo_->setText(
      QString("%1%2 %3: %4")
          .arg(QString::fromStdString(m.name),
               partnerToo ? " and " + QString::fromStdString(m.mirror) : "",
               std::binary_search(editor_->set().begin(), editor_->set().end(), faceMarker)
                   ? "taken in"
                   : "left out",
               editor_->title()));
  return true;
}

std::optional<ResolvedSet> MainWindow::resolveShown(const ActorAnalysis& analysis,
                                                    const ChartSet& set) const {
  if (set.selector != kEdited) return resolveSet(analysis, set.selector, set.count, set.k);
  // Only the edited set of this very analysis: one of a replaced result is gone.
  if (!editor_->active() || editor_->source().analysis.get() != &analysis ||
      editor_->actor() != set.actor)
    return std::nullopt;
  ResolvedSet out{editor_->set(), {}, 0};
  if (editor_->scoreIsCurrent()) out.shapeRmse = editor_->score()->set.shapeRmse;
  return out;
}

std::optional<ShapeBars> MainWindow::barsShown(const ActorAnalysis& analysis,
                                               const ChartSet& set) const {
  if (set.selector != kEdited) return barsOf(analysis, set.selector, set.count, set.k);
  if (!resolveShown(analysis, set) || !editor_->score()) return std::nullopt;
  // While the latest change is scored, the bars of the set before it, named by its size.
  const SelectedSet& scored = editor_->score()->set;
  return ShapeBars{setLabel(kEdited, static_cast<int>(scored.faceMarkers.size()), 0),
                   scored.shapeRmse};
}

ActorCurve MainWindow::chartCurveOf(const ActorAnalysis& analysis) const {
  ActorCurve curve = curveFromAnalysis(analysis);
  if (editor_ && editor_->active() && editor_->source().analysis.get() == &analysis &&
      editor_->score()) {
    const SelectedSet& s = editor_->score()->set;
    ChartPoint p;
    p.count = static_cast<int>(s.faceMarkers.size());
    p.error = s.error;
    if (s.errorHeldout) p.errorHeldout = *s.errorHeldout;
    curve.selectors.push_back({kEdited, {p}});
  }
  return curve;
}

void MainWindow::onEditedSetChanged() {
  if (!editor_->active()) {
    rebuildChart();  // without the edited point
    if (selection_->selector() == kEdited) return selectActor(currentActor());
    return showSelection(false);
  }
  // The edited set is the current set of every view; drawn again if it was already.
  if (!selection_->setSet(studyName(), editor_->actor(), kEdited,
                          static_cast<int>(editor_->set().size())))
    showSelection(false);
}

void MainWindow::onEditedSetScored() {
  if (auto r = result(editor_->actor())) chart_->setCurve(chartCurveOf(*r));
  if (selection_->selector() != kEdited) return;
  chart_->setSelected(currentSet());
  refreshShapeBars();
  if (editor_->scoreIsCurrent()) animation_->setComparedSet(editor_->set(), 0);
}

void MainWindow::endEditingIfGone() {
  if (!editor_ || !editor_->active()) return;
  const LayoutEditPanel::Source& s = editor_->source();
  if (loaded_ && s.study.get() == &loaded_->study && result(editor_->actor()) == s.analysis) return;
  editor_->end();
}

}  // namespace markerlab::gui
