#include "animation_view.h"

#include <vtkRenderer.h>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QPushButton>
#include <QSlider>
#include <QThread>
#include <QVBoxLayout>
#include <QValueAxis>
#include <cmath>

#include "head_scene.h"
#include "vtk_view.h"

namespace markerlab::gui {

AnimationView::AnimationView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* heads = new QHBoxLayout;
  for (int i = 0; i < 2; ++i) {
    auto* column = new QVBoxLayout;
    auto* title = new QLabel(i == 0 ? "Complete set" : "Selected set");
    title->setAlignment(Qt::AlignCenter);
    views_[i] = new VtkView;
    scenes_[i] = std::make_unique<HeadScene>(views_[i]->renderer());
    column->addWidget(title);
    column->addWidget(views_[i], 1);
    heads->addLayout(column, 1);
  }
  layout->addLayout(heads, 1);
  auto* controls = new QHBoxLayout;
  play_ = new QPushButton("Play");
  worst_ = new QPushButton("Go to worst frame");
  slider_ = new QSlider(Qt::Horizontal);
  speed_ = new QComboBox;
  speed_->addItems({"0.25x", "0.5x", "1x", "2x"});
  speed_->setCurrentIndex(2);
  status_ = new QLabel;
  controls->addWidget(play_);
  controls->addWidget(slider_, 1);
  controls->addWidget(speed_);
  controls->addWidget(worst_);
  controls->addWidget(status_);
  layout->addLayout(controls);
  auto* chart = new QChart;
  errorSeries_ = new QLineSeries;
  errorSeries_->setName("weight error per frame");
  cursor_ = new QLineSeries;
  cursor_->setName("current frame");
  cursor_->setPen(QPen(Qt::black, 1.5));
  chart->addSeries(errorSeries_);
  chart->addSeries(cursor_);
  errorX_ = new QValueAxis;
  errorX_->setTitleText("Frame");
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
  errorChart_ = new QChartView(chart);
  errorChart_->setMinimumHeight(150);
  errorChart_->setMaximumHeight(220);
  layout->addWidget(errorChart_);
  timer_.setInterval(16);  // ~60 fps; frames advance by elapsed time, not by ticks
  connect(&timer_, &QTimer::timeout, this, &AnimationView::advance);
  connect(play_, &QPushButton::clicked, this, [this] { timer_.isActive() ? pause() : play(); });
  connect(worst_, &QPushButton::clicked, this, &AnimationView::goToWorstFrame);
  connect(slider_, &QSlider::valueChanged, this, [this](int f) {
    if (f != frame_) setFrame(f);
  });
  setEnabled(false);
}

AnimationView::~AnimationView() = default;

void AnimationView::setActor(const Actor* actor, const HeadModel* head,
                             std::shared_ptr<const ActorAnalysis> analysis) {
  pause();
  actor_ = actor;
  analysis_ = std::move(analysis);
  setWeights_.resize(0, 0);
  error_.clear();
  errorSeries_->clear();
  cursor_->clear();
  ++generation_;
  const bool usable = actor_ && head && actor_->scans && analysis_ && analysis_->basis &&
                      !analysis_->referenceWeights.empty();
  setEnabled(usable);
  if (!usable) {
    status_->setText(actor_ && !actor_->scans ? "no scans: nothing to animate" : "");
    return;
  }
  morph_ = HeadMorph(*actor_->scans);
  for (auto& scene : scenes_) scene->setModel(*head, actor_->layout);
  slider_->setRange(0, static_cast<int>(analysis_->referenceWeights[0].rows()) - 1);
  frame_ = 0;
  slider_->setValue(0);
}

void AnimationView::setComparedSet(const std::vector<int>& faceMarkers, int k) {
  if (!analysis_ || !analysis_->basis || analysis_->displacementsMm.empty()) return;
  const int generation = ++generation_;
  status_->setText(QString("solving k = %1 ...").arg(k));
  auto analysis = analysis_;
  const SolverMode mode = solverMode_;
  // Solving a take is computation: a worker thread, the result handed back by a queued call.
  QThread* thread = QThread::create([this, analysis, faceMarkers, generation, mode, k] {
    const WeightSolver solver(analysis->basis->shapesMm, mode);
    Eigen::MatrixXd w =
        solveTakeWeights(solver, analysis->displacementsMm[0], analysis->frameUsed[0], faceMarkers);
    QMetaObject::invokeMethod(
        this,
        [this, w = std::move(w), generation, faceMarkers, k]() mutable {
          if (generation != generation_) return;
          setWeights_ = std::move(w);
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
          std::vector<char> selected(actor_->layout.markers.size(), 0);
          for (int m : faceMarkers) selected[analysis_->faceMarkerLayoutIndex[m]] = 1;
          std::vector<double> none(actor_->layout.markers.size(), 1.0);
          scenes_[0]->setSelection(none, std::vector<char>(selected.size(), 0));
          scenes_[1]->setSelection(none, selected);
          status_->setText(QString("k = %1, %2 markers").arg(k).arg(faceMarkers.size()));
          showFrame();
          emit setWeightsReady();
        },
        Qt::QueuedConnection);
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  thread->start();
}

void AnimationView::setFrame(int frame) {
  if (!analysis_ || analysis_->referenceWeights.empty()) return;
  frame_ = std::clamp(frame, 0, static_cast<int>(analysis_->referenceWeights[0].rows()) - 1);
  if (slider_->value() != frame_) slider_->setValue(frame_);
  showFrame();
}

void AnimationView::showFrame() {
  if (!analysis_ || !actor_ || !actor_->scans) return;
  const Eigen::MatrixXd& all = analysis_->referenceWeights[0];
  VertexMatrix vertices;
  morph_.apply(all.row(frame_).transpose(), vertices);
  scenes_[0]->setMeshPoints(vertices);
  if (setWeights_.rows() == all.rows()) {
    morph_.apply(setWeights_.row(frame_).transpose(), vertices);
    scenes_[1]->setMeshPoints(vertices);
    cursor_->replace({QPointF(frame_, errorY_->min()), QPointF(frame_, errorY_->max())});
  }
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

void AnimationView::play() {
  if (!isEnabled()) return;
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
  const int frames = static_cast<int>(analysis_->referenceWeights[0].rows());
  setFrame((frame_ + step) % std::max(1, frames));
}

}  // namespace markerlab::gui
