#pragma once
// The poster's Figure 1: two heads side by side, morphed from the scans by the weights solved
// with all face markers (left) and with the chosen set (right), playing a take in real time,
// with the per-frame weight error under them. The two heads share one camera; a click on the
// error plot seeks to that frame; the selected head can be coloured by its distance to the
// complete head (mm).
#include <QColor>
#include <QTimer>
#include <QWidget>
#include <memory>

#include "core/study/analysis.h"
#include "core/animation/head_model.h"
#include "core/study/study.h"

class QChartView;
class QCheckBox;
class QComboBox;
class QLabel;
class QLineSeries;
class QPushButton;
class QSlider;
class QValueAxis;

namespace markerlab::gui {

class HeadScene;
class SetSolveWorker;
struct SetSolveResult;
class VtkView;

class AnimationView : public QWidget {
  Q_OBJECT
 public:
  explicit AnimationView(QWidget* parent = nullptr);
  ~AnimationView() override;  // joins the solver thread first

  // The actor, its analysis and the solver the analysis ran with (so that the set's weights
  // are comparable to the complete set's, which the analysis solved in that mode). A null or
  // plain-capture actor shows no heads and no plot, only why.
  void setActor(const Actor* actor, const HeadModel* head,
                std::shared_ptr<const ActorAnalysis> analysis,
                SolverMode mode = SolverMode::Bounded);
  void clear() { setActor(nullptr, nullptr, nullptr); }
  // The set to compare (face-marker indices). Its weights are solved on the view's one worker
  // thread, which keeps only the latest request; they arrive by a queued call.
  void setComparedSet(const std::vector<int>& faceMarkers, int k);
  // The colour of the actor's curve, for the per-frame error line.
  void setLineColour(const QColor& colour);
  SolverMode solverMode() const { return solverMode_; }
  void setFrame(int frame);
  int frame() const { return frame_; }
  int frameCount() const;
  int worstFrame() const;
  double errorAt(int frame) const;  // mean over shapes of (w_set - w_all)^2
  // Colours the selected head by each vertex's distance to the complete head's (mm).
  void setErrorColouring(bool on);
  bool errorColouring() const { return errorColouring_; }
  double largestVertexErrorMm() const { return largestVertexErrorMm_; }  // of this frame

  // What is shown, for tests and the window.
  bool ready() const { return setWeights_.size() > 0; }
  bool showsHeads() const;
  int shownK() const { return shownK_; }  // the set whose weights are shown; -1: none
  const ActorAnalysis* analysis() const { return analysis_.get(); }
  QString statusText() const;
  QString frameText() const;
  int plottedFrames() const;  // points of the error line
  QColor lineColour() const;
  int solvesStarted() const;
  int mostSolvesAtOnce() const;
  VtkView* completeView() const { return views_[0]; }
  VtkView* selectedView() const { return views_[1]; }
  QChartView* errorChart() const { return errorChart_; }
  // Where frame `frame` is on the error plot, in the chart view's coordinates.
  QPoint errorPlotPosition(int frame) const;

 signals:
  void setWeightsReady();
  void frameChanged(int frame);

 public slots:
  void play();
  void pause();
  void goToWorstFrame();

 private:
  void showResult(SetSolveResult result);
  void showFrame();
  void advance();
  VtkView* views_[2];
  std::unique_ptr<HeadScene> scenes_[2];
  QPushButton *play_, *worst_;
  QSlider* slider_;
  QComboBox* speed_;
  QCheckBox* colourByError_;
  QLabel *status_, *frameLabel_;
  QChartView* errorChart_;
  QLineSeries *errorSeries_, *cursor_;
  QValueAxis *errorX_, *errorY_;
  QTimer timer_;
  const Actor* actor_ = nullptr;
  std::shared_ptr<const ActorAnalysis> analysis_;
  HeadMorph morph_;
  Eigen::MatrixXd setWeights_;  // frames of take 0 x shapes
  std::vector<double> error_;
  std::vector<int> requested_;  // the set asked for last, so that asking again is free
  int requestedK_ = -1, shownK_ = -1;
  int frame_ = 0;
  SolverMode solverMode_ = SolverMode::Bounded;
  int generation_ = 0;  // drops results of a set that was replaced meanwhile
  bool usable_ = false;  // an actor with scans and an analysis (not QWidget::isEnabled, which
                         // a disabled parent also clears)
  bool errorColouring_ = false;
  double largestVertexErrorMm_ = 0.0;
  double elapsed_ = 0.0;
  qint64 lastTick_ = 0;
  std::unique_ptr<SetSolveWorker> solver_;  // last: joined before anything it reports to goes
};

}  // namespace markerlab::gui
