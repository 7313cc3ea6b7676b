#pragma once
// The poster's Figure 1: two heads side by side, morphed from the scans by the weights solved
// with all face markers (left) and with the chosen set (right), playing a take in real time,
// with the per-frame weight error under them.
#include <QTimer>
#include <QWidget>
#include <memory>

#include "core/study/analysis.h"
#include "core/animation/head_model.h"
#include "core/study/study.h"

class QChartView;
class QComboBox;
class QLabel;
class QLineSeries;
class QPushButton;
class QSlider;
class QValueAxis;

namespace markerlab::gui {

class HeadScene;
class VtkView;

class AnimationView : public QWidget {
  Q_OBJECT
 public:
  explicit AnimationView(QWidget* parent = nullptr);
  ~AnimationView() override;

  // The actor, its analysis and the set to compare (face-marker indices). Weights of the set
  // are solved on a worker thread and arrive by a queued call.
  void setActor(const Actor* actor, const HeadModel* head,
                std::shared_ptr<const ActorAnalysis> analysis);
  void setComparedSet(const std::vector<int>& faceMarkers, int k);
  // The solver the analysis ran with, so that the set's weights are comparable to the
  // complete set's (which the analysis solved in that mode).
  void setSolverMode(SolverMode mode) { solverMode_ = mode; }
  SolverMode solverMode() const { return solverMode_; }
  void setFrame(int frame);
  int frame() const { return frame_; }
  int worstFrame() const;
  double errorAt(int frame) const;  // mean over shapes of (w_set - w_all)^2
  bool ready() const { return setWeights_.size() > 0; }
  VtkView* completeView() const { return views_[0]; }
  VtkView* selectedView() const { return views_[1]; }

 signals:
  void setWeightsReady();

 public slots:
  void play();
  void pause();
  void goToWorstFrame();

 private:
  void showFrame();
  void advance();
  VtkView* views_[2];
  std::unique_ptr<HeadScene> scenes_[2];
  QPushButton *play_, *worst_;
  QSlider* slider_;
  QComboBox* speed_;
  QLabel* status_;
  QChartView* errorChart_;
  QLineSeries *errorSeries_, *cursor_;
  QValueAxis *errorX_, *errorY_;
  QTimer timer_;
  const Actor* actor_ = nullptr;
  std::shared_ptr<const ActorAnalysis> analysis_;
  HeadMorph morph_;
  Eigen::MatrixXd setWeights_;  // frames of take 0 x shapes
  std::vector<double> error_;
  int frame_ = 0;
  SolverMode solverMode_ = SolverMode::Bounded;
  int generation_ = 0;  // drops results of a set that was replaced meanwhile
  double elapsed_ = 0.0;
  qint64 lastTick_ = 0;
};

}  // namespace markerlab::gui
