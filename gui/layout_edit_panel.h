#pragma once
// Choosing a layout by hand (issue 12, item 1): the face markers of one actor in a list to
// tick, the same markers clicked on the head (the window forwards them), a mirror pair moving
// together unless unlocked, undo and redo, and the edited set's weight MSE over every frame and
// held out, its per-expression RMSE and its place among random layouts of its size, scored on
// the panel's own worker thread after every change.
#include <QWidget>
#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "core/study/analysis.h"
#include "core/study/layout_score.h"
#include "gui/set_editor.h"

class QCheckBox;
class QLabel;
class QListWidget;
class QListWidgetItem;
class QPushButton;

namespace markerlab::gui {

class SetScoreWorker;
struct SetScoreResult;

class LayoutEditPanel : public QWidget {
  Q_OBJECT
 public:
  // The actor whose set is edited and the analysis (with its parameters) it is scored by.
  struct Source {
    std::shared_ptr<const Study> study;
    int actor = -1;  // index into study->actors
    std::shared_ptr<const ActorAnalysis> analysis;
    AnalysisParameters parameters;
  };

  explicit LayoutEditPanel(QWidget* parent = nullptr);
  ~LayoutEditPanel() override;  // joins the scoring thread first

  // Starts editing from `start` (ascending face-marker indices); `from` says what it was
  // ("greedy, 24 markers", a layout file) in the panel. The history starts empty.
  void begin(Source source, std::vector<int> start, const QString& from);
  void end();  // no edited set (its study or results have gone)
  bool active() const { return editor_ != nullptr; }
  const Source& source() const { return source_; }
  QString actor() const;
  const std::vector<int>& set() const;  // empty when not active

  // Takes a face marker in or out (its partner too while the pairs are locked).
  void toggle(int faceMarker);
  bool undo();
  bool redo();
  void setPairsLocked(bool locked);
  bool pairsLocked() const;
  // Whether a click on a head marker edits the set (else it only names the marker).
  bool editsOnHead() const;

  // The score of the set shown, once it has arrived; nullopt while the first is solved.
  const std::optional<LayoutScore>& score() const { return score_; }
  bool scoreIsCurrent() const;  // the score is of set(), not of a set before the last change
  QString title() const;        // "edited: 31 markers"
  QString scoreText() const;    // what the panel says of the score
  // Milliseconds from the last change to its score shown (a measurement, logged).
  double lastLatencyMs() const { return lastLatencyMs_; }
  int scoresStarted() const;
  int mostScoresAtOnce() const;
  bool listChecked(int faceMarker) const;  // the list's tick of a face marker
  QListWidget* list() const { return list_; }

 signals:
  void setChanged();                   // set() or the actor changed, or editing began or ended
  void scored();                       // score() is new
  void measured(const QString& line);  // the latency of a score, for the log
  void startFromCurrentAsked();
  void startFromLayoutAsked();
  void saveAsked();

 private:
  void changed();  // after every change of the set: list, labels, a score asked for
  void onScored(SetScoreResult result);
  void refreshList();
  void refreshLabels();

  Source source_;
  std::unique_ptr<SetEditor> editor_;
  QString from_;
  std::optional<LayoutScore> score_;
  std::vector<int> scoredSet_;
  int generation_ = 0;
  std::chrono::steady_clock::time_point changedAt_;
  double lastLatencyMs_ = -1.0;
  bool fillingList_ = false;

  QLabel *title_, *fromLabel_, *scoreLabel_;
  QPushButton *fromCurrent_, *fromLayout_, *undo_, *redo_, *save_;
  QCheckBox *pairsLocked_, *onHead_;
  QListWidget* list_;
  std::unique_ptr<SetScoreWorker> worker_;  // last: joined before what it reports to goes
};

}  // namespace markerlab::gui
