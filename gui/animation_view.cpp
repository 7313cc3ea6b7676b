#include "animation_view.h"

#include <vtkRenderer.h>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>
#include <QValueAxis>
#include <cmath>

#include "glyph_legend.h"
#include "head_scene.h"
#include "set_solve_worker.h"
#include "vtk_view.h"

namespace markerlab::gui {

namespace {

// The error plot: a click seeks to the frame under the mouse.
class SeekChartView : public QChartView {
 public:
  SeekChartView(QChart* chart, std::function<void(double)> seek)
      : QChartView(chart), seek_(std::move(seek)) {}

 protected:
  void mousePressEvent(QMouseEvent* event) override {
    if (event->button() != Qt::LeftButton || chart()->series().isEmpty())
      return QChartView::mousePressEvent(event);
    const QPointF scene = mapToScene(event->position().toPoint());
    if (!chart()->plotArea().contains(chart()->mapFromScene(scene))) return;
    seek_(chart()->mapToValue(chart()->mapFromScene(scene), chart()->series().front()).x());
  }

 private:
  std::function<void(double)> seek_;
};

}  // namespace

AnimationView::AnimationView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* heads = new QHBoxLayout;
  for (int i = 0; i < 2; ++i) {
    auto* column = new QVBoxLayout;
    // The title is the legend of the head's glyphs: a row of its own would cost the heads.
    auto* title =
        new QLabel(glyphLegendHtml(i == 0 ? GlyphLegend::CompleteHead : GlyphLegend::SelectedHead));
    title->setAlignment(Qt::AlignCenter);
    title->setWordWrap(true);
    views_[i] = new VtkView;
    // Large enough to see a mouth corner move; the dock's first size gives them more.
    views_[i]->setMinimumSize(160, 150);
    scenes_[i] = std::make_unique<HeadScene>(views_[i]->renderer());
    column->addWidget(title);
    column->addWidget(views_[i], 1);
    heads->addLayout(column, 1);
  }
  // One camera for both heads, so that they are compared from the same side; a drag in either
  // redraws the other.
  views_[1]->renderer()->SetActiveCamera(views_[0]->renderer()->GetActiveCamera());
  connect(views_[0], &VtkView::cameraMoved, views_[1], &VtkView::requestRender);
  connect(views_[1], &VtkView::cameraMoved, views_[0], &VtkView::requestRender);
  layout->addLayout(heads, 1);
  auto* controls = new QHBoxLayout;
  play_ = new QPushButton("Play");
  worst_ = new QPushButton("Go to worst frame");
  slider_ = new QSlider(Qt::Horizontal);
  speed_ = new QComboBox;
  speed_->addItems({"0.25x", "0.5x", "1x", "2x"});
  speed_->setCurrentIndex(2);
  colourByError_ = new QCheckBox("Colour by error (mm)");
  colourByError_->setToolTip(
      "Colour the selected set's head by each vertex's distance to the complete set's head");
  frameLabel_ = new QLabel;
  frameLabel_->setMinimumWidth(frameLabel_->fontMetrics().horizontalAdvance(
      "frame 00000 / 00000, 000.00 s, error 0.000e-00"));
  status_ = new QLabel;
  // Two rows, so that the comparison also fits a narrow column (MainWindow::arrangeFor puts
  // it beside the head on a short screen).
  controls->addWidget(play_);
  controls->addWidget(slider_, 1);
  controls->addWidget(frameLabel_);
  layout->addLayout(controls);
  auto* options = new QHBoxLayout;
  options->addWidget(speed_);
  options->addWidget(worst_);
  options->addWidget(colourByError_);
  options->addWidget(status_, 1);
  layout->addLayout(options);
  auto* chart = new QChart;
  errorSeries_ = new QLineSeries;
  errorSeries_->setName("weight error per frame");
  cursor_ = new QLineSeries;
  cursor_->setName("current frame");
  cursor_->setPen(QPen(Qt::black, 1.5));
  chart->addSeries(errorSeries_);
  chart->addSeries(cursor_);
  errorX_ = new QValueAxis;
  errorX_->setTitleText("Frame (click to go there)");
  errorY_ = new QValueAxis;
  errorY_->setTitleText("Weight MSE");
  chart->addAxis(errorX_, Qt::AlignBottom);
  chart->addAxis(errorY_, Qt::AlignLeft);
  for (QLineSeries* s : {errorSeries_, cursor_}) {
    s->attachAxis(errorX_);
    s->attachAxis(errorY_);
  }
  // A strip under the heads: small text and few ticks, or Qt elides every label to "...".
  QFont small = chart->font();
  small.setPointSizeF(7.5);
  for (QValueAxis* axis : {errorX_, errorY_}) {
    axis->setLabelsFont(small);
    axis->setTitleFont(small);
  }
  errorX_->setLabelFormat("%d");
  errorX_->setTickCount(6);
  errorY_->setLabelFormat("%.2g");
  errorY_->setTickCount(3);
  chart->legend()->hide();
  chart->setMargins(QMargins(2, 2, 2, 2));
  errorChart_ = new SeekChartView(chart, [this](double frame) {
    pause();
    setFrame(static_cast<int>(std::lround(frame)));
  });
  // Low: the heads are what is compared; the plot finds the frame to look at.
  errorChart_->setMinimumHeight(90);
  errorChart_->setMaximumHeight(150);
  layout->addWidget(errorChart_);
  timer_.setInterval(16);  // ~60 fps; frames advance by elapsed time, not by ticks
  connect(&timer_, &QTimer::timeout, this, &AnimationView::advance);
  connect(play_, &QPushButton::clicked, this, [this] { timer_.isActive() ? pause() : play(); });
  connect(worst_, &QPushButton::clicked, this, &AnimationView::goToWorstFrame);
  connect(colourByError_, &QCheckBox::toggled, this, &AnimationView::setErrorColouring);
  connect(slider_, &QSlider::valueChanged, this, [this](int f) {
    if (f != frame_) setFrame(f);
  });
  // The worker reports on its own thread; the queued call runs here, and Qt drops it if this
  // view is gone by then (the destructor joins the worker first, so nothing runs after).
  solver_ = std::make_unique<SetSolveWorker>([this](SetSolveResult result) {
    QMetaObject::invokeMethod(
        this, [this, result = std::move(result)]() mutable { showResult(std::move(result)); },
        Qt::QueuedConnection);
  });
  setEnabled(false);
}

AnimationView::~AnimationView() {
  solver_.reset();
}

void AnimationView::setActor(const Actor* actor, const HeadModel* head,
                             std::shared_ptr<const ActorAnalysis> analysis, SolverMode mode) {
  pause();
  actor_ = actor;
  analysis_ = std::move(analysis);
  solverMode_ = mode;
  setWeights_.resize(0, 0);
  error_.clear();
  errorSeries_->clear();
  cursor_->clear();
  requested_.clear();
  requestedK_ = shownK_ = -1;
  ++generation_;
  frame_ = 0;
  const bool usable = actor_ && head && actor_->scans && analysis_ && analysis_->basis &&
                      !analysis_->referenceWeights.empty();
  usable_ = usable;
  setEnabled(usable);
  if (!usable) {
    // Nothing of an earlier actor or study stays beside the reason.
    for (auto& scene : scenes_) scene->clearModel();
    for (VtkView* v : views_) v->requestRender();
    if (actor_ && !actor_->scans)
      status_->setText("no scans: nothing to animate");
    else if (actor_ && !analysis_)
      status_->setText("run the analysis to compare a set");
    else
      status_->clear();
    frameLabel_->clear();
    return;
  }
  morph_ = HeadMorph(*actor_->scans);
  for (auto& scene : scenes_) scene->setModel(*head, actor_->layout);
  status_->clear();
  slider_->blockSignals(true);
  slider_->setRange(0, frameCount() - 1);
  slider_->setValue(0);
  slider_->blockSignals(false);
  showFrame();
}

void AnimationView::setComparedSet(const std::vector<int>& faceMarkers, int k) {
  if (!usable_ || analysis_->displacementsMm.empty()) return;
  if (faceMarkers == requested_ && k == requestedK_) return;  // asked for already
  requested_ = faceMarkers;
  requestedK_ = k;
  // A set of another selector or the edited one has no k: its size names it.
  status_->setText(k > 0 ? QString("solving k = %1 ...").arg(k)
                         : QString("solving %1 markers ...").arg(faceMarkers.size()));
  solver_->submit({analysis_, faceMarkers, k, solverMode_, ++generation_});
}

void AnimationView::showResult(SetSolveResult result) {
  if (result.request.generation != generation_) return;  // a later set or actor was asked for
  setWeights_ = std::move(result.weights);
  shownK_ = result.request.k;
  const std::vector<int>& faceMarkers = result.request.faceMarkers;
  const Eigen::MatrixXd& all = analysis_->referenceWeights[0];
  error_.assign(all.rows(), std::nan(""));
  QList<QPointF> points;
  double largest = 0;
  for (int f = 0; f < all.rows(); ++f) {
    const Eigen::ArrayXd d = (setWeights_.row(f) - all.row(f)).array();
    if (!d.isFinite().all()) continue;
    error_[f] = d.square().mean();
    largest = std::max(largest, error_[f]);
    points.append(QPointF(f, error_[f]));
  }
  errorSeries_->replace(points);
  errorX_->setRange(0, std::max<qsizetype>(1, all.rows() - 1));
  errorY_->setRange(0, largest > 0 ? largest * 1.05 : 1.0);
  // Left every face marker is used; right only the set's, caged (the legend says so).
  std::vector<char> selected(actor_->layout.markers.size(), 0);
  for (int m : faceMarkers) selected[analysis_->faceMarkerLayoutIndex[m]] = 1;
  std::vector<double> used(actor_->layout.markers.size(), 0.0);
  for (int m : analysis_->faceMarkerLayoutIndex) used[m] = 1.0;
  scenes_[0]->setSelection(used, std::vector<char>(selected.size(), 0));
  std::vector<double> inSet(actor_->layout.markers.size(), 0.0);
  for (std::size_t m = 0; m < selected.size(); ++m) inSet[m] = selected[m] ? 1.0 : 0.0;
  scenes_[1]->setSelection(inSet, selected);
  for (auto& scene : scenes_) scene->setScalarBarVisible(false);  // not frequencies here
  status_->setText(shownK_ > 0 ? QString("k = %1, %2 markers").arg(shownK_).arg(faceMarkers.size())
                               : QString("%1 markers").arg(faceMarkers.size()));
  showFrame();
  emit setWeightsReady();
}

int AnimationView::frameCount() const {
  return analysis_ && !analysis_->referenceWeights.empty()
             ? static_cast<int>(analysis_->referenceWeights[0].rows())
             : 0;
}

void AnimationView::setFrame(int frame) {
  if (!usable_) return;
  frame_ = std::clamp(frame, 0, frameCount() - 1);
  if (slider_->value() != frame_) slider_->setValue(frame_);
  showFrame();
  emit frameChanged(frame_);
}

void AnimationView::setErrorColouring(bool on) {
  errorColouring_ = on;
  if (colourByError_->isChecked() != on) colourByError_->setChecked(on);
  if (!on) scenes_[1]->clearMeshScalars();
  showFrame();
}

void AnimationView::showFrame() {
  if (!usable_) return;
  const Eigen::MatrixXd& all = analysis_->referenceWeights[0];
  VertexMatrix complete, selected;
  morph_.apply(all.row(frame_).transpose(), complete);
  scenes_[0]->setMeshPoints(complete);
  QString text = QString("frame %1 / %2").arg(frame_).arg(frameCount() - 1);
  if (!actor_->takes.empty() && actor_->takes[0].rateHz > 0)
    text += QString(", %1 s").arg(frame_ / actor_->takes[0].rateHz, 0, 'f', 2);
  if (setWeights_.rows() == all.rows()) {
    morph_.apply(setWeights_.row(frame_).transpose(), selected);
    scenes_[1]->setMeshPoints(selected);
    cursor_->replace({QPointF(frame_, errorY_->min()), QPointF(frame_, errorY_->max())});
    if (std::isfinite(error_[frame_])) text += QString(", error %1").arg(error_[frame_], 0, 'g', 3);
    largestVertexErrorMm_ = 0.0;
    if (errorColouring_ && selected.rows() == complete.rows()) {
      // How far each vertex of the selected set's head is from the complete set's: where the
      // set loses the expression, in the scan's millimetres.
      const Eigen::VectorXd distance = (selected - complete).rowwise().norm();
      largestVertexErrorMm_ = distance.allFinite() ? distance.maxCoeff() : 0.0;
      scenes_[1]->setMeshScalars(std::vector<double>(distance.data(), distance.data() + distance.size()),
                                 "Distance to the complete set (mm)");
    }
  }
  frameLabel_->setText(text);
  for (VtkView* v : views_) v->requestRender();
}

int AnimationView::worstFrame() const {
  int worst = 0;
  for (std::size_t f = 0; f < error_.size(); ++f)
    if (std::isfinite(error_[f]) && (!std::isfinite(error_[worst]) || error_[f] > error_[worst]))
      worst = static_cast<int>(f);
  return worst;
}

double AnimationView::errorAt(int frame) const {
  return frame >= 0 && frame < static_cast<int>(error_.size()) ? error_[frame] : std::nan("");
}

bool AnimationView::showsHeads() const {
  return scenes_[0]->hasModel() || scenes_[1]->hasModel();
}

QString AnimationView::statusText() const {
  return status_->text();
}

QString AnimationView::frameText() const {
  return frameLabel_->text();
}

int AnimationView::plottedFrames() const {
  return static_cast<int>(errorSeries_->count());
}

void AnimationView::setLineColour(const QColor& colour) {
  errorSeries_->setPen(QPen(colour, 1.5));
}

QColor AnimationView::lineColour() const {
  return errorSeries_->pen().color();
}

int AnimationView::solvesStarted() const {
  return solver_->solvesStarted();
}

int AnimationView::mostSolvesAtOnce() const {
  return solver_->mostAtOnce();
}

QPoint AnimationView::errorPlotPosition(int frame) const {
  const QPointF inChart = errorChart_->chart()->mapToPosition(
      QPointF(frame, 0.5 * (errorY_->min() + errorY_->max())), errorSeries_);
  return errorChart_->mapFromScene(errorChart_->chart()->mapToScene(inChart));
}

void AnimationView::play() {
  if (!usable_) return;
  lastTick_ = QDateTime::currentMSecsSinceEpoch();
  elapsed_ = 0.0;
  timer_.start();
  play_->setText("Pause");
}

void AnimationView::pause() {
  timer_.stop();
  play_->setText("Play");
}

void AnimationView::goToWorstFrame() {
  pause();
  setFrame(worstFrame());
}

void AnimationView::advance() {
  if (!actor_ || actor_->takes.empty()) return;
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  const double speeds[4] = {0.25, 0.5, 1.0, 2.0};
  // Real time: the frame follows the clock, whatever the render rate.
  elapsed_ += (now - lastTick_) / 1000.0 * speeds[speed_->currentIndex()] * actor_->takes[0].rateHz;
  lastTick_ = now;
  const int step = static_cast<int>(elapsed_);
  if (step < 1) return;
  elapsed_ -= step;
  setFrame((frame_ + step) % std::max(1, frameCount()));
}

}  // namespace markerlab::gui
