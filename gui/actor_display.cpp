// What the window shows of the current selection (study, actor, and PFA's k or another
// selector's set): the title, the study tree's row, the head with the selection, the k slider,
// the chart's ring, the animation, the per-expression bars and the picked marker.
// showSelection() is the one place that draws them, on every change of the CurrentSelection,
// so they cannot disagree.
#include <QFileInfo>
#include <QLabel>
#include <QSlider>
#include <QTreeWidget>
#include <QXYSeries>

#include "gui/animation_view.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "gui/glyph_legend.h"
#include "gui/head_scene.h"
#include "gui/layout_edit_panel.h"
#include "gui/main_window.h"
#include "gui/shape_model.h"
#include "gui/vtk_view.h"

namespace markerlab::gui {

std::shared_ptr<const ActorAnalysis> MainWindow::result(const QString& actor) const {
  auto it = results_.find(actor);
  return it == results_.end() ? nullptr : it->second;
}

QString MainWindow::currentActor() const {
  return selection_->actor();
}

int MainWindow::currentK() const {
  return selection_->k();
}

QString MainWindow::studyName() const {
  return loaded_ ? CurrentSelection::studyName(loaded_->source) : QString();
}

const Actor* MainWindow::actorNamed(const QString& name) const {
  const int i = actorIndex(name);
  return i < 0 ? nullptr : &loaded_->study.actors[i];
}

int MainWindow::actorIndex(const QString& name) const {
  if (!loaded_) return -1;
  for (std::size_t i = 0; i < loaded_->study.actors.size(); ++i)
    if (QString::fromStdString(loaded_->study.actors[i].name) == name) return static_cast<int>(i);
  return -1;
}

const SweepPoint* MainWindow::currentPoint() const {
  auto r = result(currentActor());
  if (!r) return nullptr;
  for (const auto& p : r->sweep)
    if (p.k == currentK()) return &p;
  return nullptr;
}

int MainWindow::bestK(const QString& actor) const {
  auto r = result(actor);
  if (!r || r->sweep.empty()) return -1;
  return r->best >= 0 ? r->sweep[r->best].k : r->sweep.front().k;
}

SolverMode MainWindow::solverOf(const QString& actor) const {
  return pending_.count(actor) ? runParameters_.solver : parameters_.solver;
}

void MainWindow::refreshTree() {
  tree_->clear();
  if (!loaded_) return;
  auto row = [](QTreeWidgetItem* parent, const QString& what, const QString& details) {
    auto* item = new QTreeWidgetItem(parent, {what, details});
    // The dock is narrow: what it cuts is in the tooltip.
    item->setToolTip(0, what);
    item->setToolTip(1, details);
    return item;
  };
  for (const Actor& a : loaded_->study.actors) {
    const QString name = QString::fromStdString(a.name);
    auto* item = new QTreeWidgetItem(tree_, {name, a.isPlainCapture() ? "plain capture" : "scans + basis"});
    item->setToolTip(0, name);
    item->setToolTip(1, item->text(1));
    item->setData(0, Qt::UserRole, name);
    row(item, "layout", QString("%1 face + %2 head markers")
                            .arg(a.layout.faceMarkers().size())
                            .arg(a.layout.headMarkers().size()));
    if (a.scans)
      row(item, "scans",
          QString("%1 vertices, %2 shapes").arg(a.scans->vertexCount()).arg(a.scans->shapes.size()));
    if (a.basisTake)
      row(item, "basis take",
          QString("%1 (%2 frames)")
              .arg(QFileInfo(QString::fromStdString(a.basisTake->source)).fileName())
              .arg(a.basisTake->frameCount()));
    for (const Take& t : a.takes)
      row(item, "take",
          QString("%1 (%2 frames, %3 Hz)")
              .arg(QFileInfo(QString::fromStdString(t.source)).fileName())
              .arg(t.frameCount())
              .arg(t.rateHz));
    if (auto r = result(name); r && r->best >= 0)
      row(item, "best set",
          QString("k = %1, %2 markers, %3 %4")
              .arg(r->sweep[r->best].k)
              .arg(r->sweep[r->best].faceMarkers.size())
              .arg(r->sweep[r->best].error, 0, 'g', 4)
              .arg(r->metric == ErrorMetric::WeightMse ? "MSE" : "mm"));
    item->setExpanded(true);
  }
  markTreeRow();
}

void MainWindow::markTreeRow() {
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = tree_->topLevelItem(i);
    if (item->data(0, Qt::UserRole).toString() != currentActor()) continue;
    tree_->setCurrentItem(item);
    tree_->scrollToItem(item);
    return;
  }
  tree_->setCurrentItem(nullptr);
}

QString MainWindow::selectedTreeActor() const {
  QTreeWidgetItem* item = tree_->currentItem();
  while (item && item->parent()) item = item->parent();
  return item ? item->data(0, Qt::UserRole).toString() : QString();
}

void MainWindow::rebuildChart() {
  chart_->clear();
  if (!loaded_) return;
  for (const Actor& a : loaded_->study.actors)
    if (auto r = result(QString::fromStdString(a.name))) chart_->setCurve(chartCurveOf(*r));
}

void MainWindow::selectActor(const QString& actor) {
  select(actor, bestK(actor));
}

void MainWindow::selectK(int k) {
  select(currentActor(), k);
}

void MainWindow::select(const QString& actor, int k) {
  if (actorIndex(actor) < 0) return;
  auto r = result(actor);
  bool known = false;
  for (std::size_t i = 0; r && i < r->sweep.size(); ++i) known = known || r->sweep[i].k == k;
  if (!known) k = bestK(actor);
  // Unchanged ids, but the result behind them may be new (a run, an opened file): redraw.
  if (!selection_->set(studyName(), actor, k)) showSelection(false);
}

namespace {

// The colour the chart gives the actor's curve, so that the animation's line matches it.
QColor curveColour(const CurveChart& chart, const QString& actor) {
  for (QAbstractSeries* s : chart.chart()->series())
    if (auto* xy = qobject_cast<QXYSeries*>(s);
        xy && (s->name() == actor || s->name().startsWith(actor + " (")))
      return xy->color();
  return Qt::black;
}

}  // namespace

void MainWindow::showSelection(bool actorChanged) {
  endEditingIfGone();
  // The edited set of results that have gone: the actor's best set instead (drawn by then).
  if (selection_->selector() == kEdited && !editor_->active()) return selectActor(currentActor());
  const QString actor = currentActor();
  const int k = currentK();
  setWindowTitle(selection_->windowTitle());
  markTreeRow();
  // The hover line spoke of the old actor or k.
  picked_.clear();
  markerInfo_->setText(kMarkerInfoHint);
  const int index = actorIndex(actor);
  if (index < 0) {
    headScene_->clearModel();
    animation_->clear();
    kSlider_->setEnabled(false);
    kLabel_->setText("k: -");
    chart_->setSelected({}, -1);
    legend_->setText(glyphLegendHtml(GlyphLegend::BeforeAnalysis));
    refreshShapeBars();
    headView_->requestRender();
    applyState();
    return;
  }
  const Actor& a = loaded_->study.actors[index];
  const HeadModel& head = loaded_->heads[index];
  if (actorChanged || !headScene_->hasModel()) headScene_->setModel(head, a.layout);
  auto r = result(actor);
  const SweepPoint* p = currentPoint();
  const ChartSet set = currentSet();
  // A set of another selector (or a compared layout): its markers, not PFA's sweep point.
  const std::optional<ResolvedSet> other =
      r && !p && set.valid() ? resolveShown(*r, set) : std::nullopt;
  kSlider_->blockSignals(true);
  if (r && (p || other)) {
    // The slider stays on PFA's sweep, so that PFA's sets are one move away from any set.
    kSlider_->setEnabled(true);
    kSlider_->setRange(0, static_cast<int>(r->sweep.size()) - 1);
  }
  if (r && p) {
    int sweepIndex = 0;
    while (r->sweep[sweepIndex].k != k) ++sweepIndex;
    kSlider_->setValue(sweepIndex);
    kLabel_->setText(QString("k = %1: %2 markers%3")
                         .arg(k)
                         .arg(p->faceMarkers.size())
                         .arg(sweepIndex == r->best ? " (best)" : ""));
    headScene_->setSelection(*r, *p);
    legend_->setText(glyphLegendHtml(GlyphLegend::Frequencies));
  } else if (other) {
    // A selector that is not PFA has no restarts: its markers are kept or dropped, not a
    // frequency (a colour of 0 or 1 on the frequency bar would read as a result).
    std::vector<char> kept(headScene_->layout().markers.size(), 0);
    for (int m : other->faceMarkers) kept[r->faceMarkerLayoutIndex[m]] = 1;
    headScene_->setMembership(kept);
    kLabel_->setText(setLabel(set.selector, set.count, set.k));
    legend_->setText(glyphLegendHtml(GlyphLegend::KeptDropped));
  } else {
    kSlider_->setEnabled(false);
    kLabel_->setText("k: -");
    headScene_->clearSelection();
    legend_->setText(glyphLegendHtml(GlyphLegend::BeforeAnalysis));
  }
  kSlider_->blockSignals(false);
  chart_->setSelected(set);
  if (actorChanged || animation_->analysis() != r.get())
    animation_->setActor(&a, &head, r, solverOf(actor));
  animation_->setLineColour(curveColour(*chart_, actor));
  if (p)
    animation_->setComparedSet(p->faceMarkers, k);
  else if (other && (set.selector != kEdited || editor_->scoreIsCurrent()))
    // The edited set's animation waits for its scores (onEditedSetScored): the scores are
    // what a click asks for, and the two solves would share the cores.
    animation_->setComparedSet(other->faceMarkers, 0);
  // The edited set's bars come with its scores (onEditedSetScored); until then they are the
  // set's before the change, named by its size, and drawing them again would only delay it.
  if (set.selector != kEdited || editor_->scoreIsCurrent()) refreshShapeBars();
  headView_->requestRender();
  applyState();  // the selection exports follow what is shown
}

int MainWindow::markerAt(QPoint position) const {
  if (!headScene_->hasModel()) return -1;
  const double ratio = headView_->devicePixelRatioF();
  // Display coordinates have their origin bottom left.
  return headScene_->pick(position.x() * ratio, (headView_->height() - position.y()) * ratio,
                          14.0 * ratio);
}

QString MainWindow::pickAt(QPoint position) {
  if (!headScene_->hasModel()) return {};
  const int marker = markerAt(position);
  if (marker < 0) {
    picked_.clear();
    return {};
  }
  const LayoutMarker& m = headScene_->layout().markers[marker];
  picked_ = QString::fromStdString(m.name);
  QString text =
      QString("%1 (%2)").arg(picked_, m.role == MarkerRole::Head ? "head marker" : "face marker");
  if (!m.mirror.empty()) text += ", mirror " + QString::fromStdString(m.mirror);
  auto r = result(currentActor());
  if (const SweepPoint* p = currentPoint(); r && p && m.role == MarkerRole::Face)
    for (std::size_t i = 0; i < r->faceMarkerLayoutIndex.size(); ++i)
      if (r->faceMarkerLayoutIndex[i] == marker)
        text += QString(", selected in %1 % of the restarts at k = %2")
                    .arg(100 * p->frequency[i], 0, 'f', 1)
                    .arg(currentK());
  markerInfo_->setText(text);
  return picked_;
}

QString MainWindow::markerInfo() const {
  return markerInfo_->text();
}

}  // namespace markerlab::gui
