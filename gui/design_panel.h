#pragma once
// The desktop tool's design mode (Tools > Design layout…): a layout designed on the current
// actor's scans before any capture (core/design, docs/layout-design.md). The head shows the
// candidate sites as small grey points and the chosen sites coloured; the slider picks the
// number of face markers along greedy's sequence, which one design run gives for every count,
// so that moving it is instant and the expected weight error (in sample and held out) follows
// it. The run itself is on a thread of the panel's own, with progress and Cancel; a cancelled
// or failed run leaves what was shown.
#include <QDialog>
#include <QString>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "core/design/layout_design.h"
#include "core/util/progress.h"

class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSlider;
class QSpinBox;

namespace markerlab::gui {

struct LoadedStudy;
class DesignScene;
class VtkView;

class DesignPanel : public QDialog {
  Q_OBJECT
 public:
  // `actor`: an actor of `study` with scans (the study is kept alive by the panel).
  DesignPanel(std::shared_ptr<const LoadedStudy> study, int actor, QWidget* parent = nullptr);
  ~DesignPanel() override;  // cancels a run and joins its thread

  // What a run designs with; the marker count is the spin box's. The default is the CLI's
  // with greedy's every count and the built-in mix of shapes.
  void setOptions(const DesignOptions& options);
  DesignOptions options() const;

  // The performance the choice is made on, and the weights it is judged on held out, as the
  // CLI's --weights and --held-out-weights (a `*.weights.csv` with a column per scan shape).
  // An empty path goes back to the built-in mix. Throws FileError naming the file and the
  // fault; what was set before stays.
  void setPerformanceWeights(const QString& path);
  void setHeldOutWeights(const QString& path);
  // The layout the design extends (as design --keep): its face markers stay and the design
  // adds to them. An empty path: none. Throws FileError naming the file; refused during a run.
  void setKeptLayout(const QString& path);
  QString weightsSummary() const;  // the line that says what the design runs on

  void startDesign();   // no-op while a run is going
  void cancelDesign();  // the run stops at its next check; what was shown stays
  bool running() const { return thread_.joinable(); }

  // The last completed design, and the slider's step of greedy's sequence.
  const LayoutDesign* design() const { return design_ ? &*design_ : nullptr; }
  const DesignedSet* currentSet() const;
  int faceMarkerCount() const;  // of the current step; 0 without a design
  QString errorText() const;    // the line under the slider
  QSlider* slider() const { return slider_; }
  QSpinBox* markerBox() const { return markers_; }
  DesignScene& scene() const { return *scene_; }
  VtkView* view() const { return view_; }
  // The current step as a layout (formats.md, "Designed layouts").
  Layout currentLayout() const;
  // Writes the current step's layout through a temporary file renamed into place; throws
  // std::runtime_error naming the file.
  void saveLayout(const QString& path) const;
  QString suggestedFileName() const;  // ACTOR.designNN.layout.json

 signals:
  // A run ended: `completed` false when it was cancelled or failed (then `message` says why).
  void designFinished(bool completed, const QString& message);

 private:
  void finish(std::optional<LayoutDesign> result, const QString& message);
  void showStep(int step, bool resetCamera);
  void askAndSave();
  void askForWeights(bool heldOut);
  void setWeights(const QString& path, std::optional<Eigen::MatrixXd>& weights, QString& file);
  void applyState();

  std::shared_ptr<const LoadedStudy> study_;
  int actor_;
  DesignOptions options_;
  std::optional<LayoutDesign> design_;
  std::optional<Eigen::MatrixXd> weights_, heldOutWeights_;  // nullopt: the built-in mix
  QString weightsFile_, heldOutFile_;
  std::optional<Layout> kept_;  // read by a running design: changed only between runs
  QString keptFile_;
  std::thread thread_;
  std::unique_ptr<Progress> progress_;  // of the running design; cancel() from the GUI thread

  QSpinBox* markers_;
  QPushButton *run_, *cancel_, *save_, *weightsButton_, *heldOutButton_,
      *builtinButton_, *keepButton_;
  QDoubleSpinBox *spacing_, *noise_;
  QProgressBar* progressBar_;
  QLabel *inputs_, *status_, *error_, *selectors_;
  QSlider* slider_;
  VtkView* view_;
  std::unique_ptr<DesignScene> scene_;
};

}  // namespace markerlab::gui
