// What the window shows of the current actor and k: the study tree, the head with the
// selection, the k slider, the picked marker.
#include <QFileInfo>
#include <QLabel>
#include <QSlider>
#include <QTreeWidget>

#include "gui/animation_view.h"
#include "gui/curve_chart.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/vtk_view.h"

namespace markerlab::gui {

std::shared_ptr<const ActorAnalysis> MainWindow::result(const QString& actor) const {
  auto it = results_.find(actor);
  return it == results_.end() ? nullptr : it->second;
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
  auto r = result(currentActor_);
  if (!r) return nullptr;
  for (const auto& p : r->sweep)
    if (p.k == currentK_) return &p;
  return nullptr;
}

void MainWindow::refreshTree() {
  tree_->clear();
  if (!loaded_) return;
  for (const Actor& a : loaded_->study.actors) {
    const QString name = QString::fromStdString(a.name);
    auto* item =
        new QTreeWidgetItem(tree_, {name, a.isPlainCapture() ? "plain capture" : "scans + basis"});
    item->setData(0, Qt::UserRole, name);
    new QTreeWidgetItem(item, {"layout", QString("%1 face + %2 head markers")
                                             .arg(a.layout.faceMarkers().size())
                                             .arg(a.layout.headMarkers().size())});
    if (a.scans)
      new QTreeWidgetItem(item, {"scans", QString("%1 vertices, %2 shapes")
                                              .arg(a.scans->vertexCount())
                                              .arg(a.scans->shapes.size())});
    if (a.basisTake)
      new QTreeWidgetItem(
          item,
          {"basis take", QString("%1 (%2 frames)")
                             .arg(QFileInfo(QString::fromStdString(a.basisTake->source)).fileName())
                             .arg(a.basisTake->frameCount())});
    for (const Take& t : a.takes)
      new QTreeWidgetItem(item,
                          {"take", QString("%1 (%2 frames, %3 Hz)")
                                       .arg(QFileInfo(QString::fromStdString(t.source)).fileName())
                                       .arg(t.frameCount())
                                       .arg(t.rateHz)});
    if (auto r = result(name); r && r->best >= 0)
      new QTreeWidgetItem(
          item, {"best set", QString("k = %1, %2 markers, %3 %4")
                                 .arg(r->sweep[r->best].k)
                                 .arg(r->sweep[r->best].faceMarkers.size())
                                 .arg(r->sweep[r->best].error, 0, 'g', 4)
                                 .arg(r->metric == ErrorMetric::WeightMse ? "MSE" : "mm")});
    item->setExpanded(true);
  }
}

void MainWindow::selectActor(const QString& actor) {
  const int index = actorIndex(actor);
  if (index < 0) return;
  const bool changed = actor != currentActor_ || !headScene_->hasModel();
  currentActor_ = actor;
  if (changed) {
    headScene_->setModel(loaded_->heads[index], loaded_->study.actors[index].layout);
    headScene_->setScalarBarVisible(true);
  }
  auto r = result(actor);
  kSlider_->blockSignals(true);
  if (r && !r->sweep.empty()) {
    kSlider_->setEnabled(true);
    kSlider_->setRange(0, static_cast<int>(r->sweep.size()) - 1);
    kSlider_->blockSignals(false);
    animation_->setActor(&loaded_->study.actors[index], &loaded_->heads[index], r);
    selectK(r->best >= 0 ? r->sweep[r->best].k : r->sweep.front().k);
  } else {
    kSlider_->setEnabled(false);
    kSlider_->blockSignals(false);
    currentK_ = -1;
    currentSet_ = {};
    refreshShapeBars();
    kLabel_->setText("k: -");
    headScene_->clearSelection();
    animation_->setActor(&loaded_->study.actors[index], &loaded_->heads[index], nullptr);
  }
  headView_->requestRender();
}

void MainWindow::selectK(int k) {
  auto r = result(currentActor_);
  if (!r) return;
  int index = -1;
  for (std::size_t i = 0; i < r->sweep.size(); ++i)
    if (r->sweep[i].k == k) index = static_cast<int>(i);
  if (index < 0) return;
  currentK_ = k;
  kSlider_->blockSignals(true);
  kSlider_->setValue(index);
  kSlider_->blockSignals(false);
  const SweepPoint& p = r->sweep[index];
  kLabel_->setText(QString("k = %1: %2 markers%3")
                       .arg(k)
                       .arg(p.faceMarkers.size())
                       .arg(index == r->best ? " (best)" : ""));
  currentSet_ = {currentActor_, kPfa, static_cast<int>(p.faceMarkers.size()), k};
  refreshHead();
  chart_->setSelected(currentActor_, k);
  animation_->setComparedSet(p.faceMarkers, k);
  refreshShapeBars();
}

void MainWindow::refreshHead() {
  auto r = result(currentActor_);
  const SweepPoint* p = currentPoint();
  if (!r || !p || !actorNamed(currentActor_)) return;
  headScene_->setSelection(*r, *p);
  headView_->requestRender();
}

QString MainWindow::pickAt(QPoint position) {
  if (!headScene_->hasModel()) return {};
  const double ratio = headView_->devicePixelRatioF();
  // Display coordinates have their origin bottom left.
  const int marker = headScene_->pick(position.x() * ratio,
                                      (headView_->height() - position.y()) * ratio, 14.0 * ratio);
  if (marker < 0) {
    picked_.clear();
    return {};
  }
  const LayoutMarker& m = headScene_->layout().markers[marker];
  picked_ = QString::fromStdString(m.name);
  QString text =
      QString("%1 (%2)").arg(picked_, m.role == MarkerRole::Head ? "head marker" : "face marker");
  if (!m.mirror.empty()) text += ", mirror " + QString::fromStdString(m.mirror);
  auto r = result(currentActor_);
  if (const SweepPoint* p = currentPoint(); r && p && m.role == MarkerRole::Face)
    for (std::size_t i = 0; i < r->faceMarkerLayoutIndex.size(); ++i)
      if (r->faceMarkerLayoutIndex[i] == marker)
        text += QString(", selected in %1 % of the restarts at k = %2")
                    .arg(100 * p->frequency[i], 0, 'f', 1)
                    .arg(currentK_);
  markerInfo_->setText(text);
  return picked_;
}

QString MainWindow::markerInfo() const {
  return markerInfo_->text();
}

}  // namespace markerlab::gui
