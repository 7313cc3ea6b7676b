#pragma once
// The hand-edited set's scores off the GUI thread: its weight MSE over every frame and held
// out, its per-expression RMSE and its place in the random band of its size, as `evaluate`
// scores a layout (core/study/layout_score). Clicks come faster than a score: only the latest
// request runs, one at a time, on a thread the worker owns and joins. Between requests the
// thread judges the random layouts of the sizes next to the last one (a click moves a pair:
// two markers), so that the next click's rank costs no random layouts; a request stops that.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/study/analysis.h"
#include "core/study/layout_score.h"
#include "core/util/progress.h"
#include "gui/latest_job_thread.h"

namespace markerlab::gui {

struct SetScoreRequest {
  std::shared_ptr<const Study> study;  // holds the actor
  int actor = -1;                      // index into study->actors
  std::shared_ptr<const ActorAnalysis> analysis;
  AnalysisParameters parameters;  // of the run that made `analysis`
  std::vector<int> faceMarkers;   // ascending indices into its face markers
  int generation = 0;             // the owner's, to drop scores of a set replaced meanwhile
};

struct SetScoreResult {
  SetScoreRequest request;
  LayoutScore score;
  std::string error;          // not empty: it could not be scored, and why
  double solveSeconds = 0.0;  // the worker's time for this score (wall clock)
};

class SetScoreWorker {
 public:
  // `deliver` runs on the worker thread; it must hand the result to its owner's thread.
  explicit SetScoreWorker(std::function<void(SetScoreResult)> deliver);
  ~SetScoreWorker();
  SetScoreWorker(const SetScoreWorker&) = delete;
  SetScoreWorker& operator=(const SetScoreWorker&) = delete;

  void submit(SetScoreRequest request);  // replaces any request that has not started

  int scoresStarted() const { return thread_.started(); }
  int mostAtOnce() const { return thread_.mostAtOnce(); }

 private:
  // The random layouts of the sizes around `count`, nearest first, while no request waits.
  void warmAround(int count, int faceMarkers, const std::atomic<bool>& stopping);

  std::function<void(SetScoreResult)> deliver_;
  // Used on the worker thread only: the scorer of the last request's analysis, kept while
  // the requests name the same one, so that the random layouts of a size are judged once.
  std::shared_ptr<const ActorAnalysis> scoredAnalysis_;
  std::shared_ptr<const Study> scoredStudy_;
  std::unique_ptr<LayoutScorer> scorer_;
  Progress warming_;                  // cancelled by a new request
  std::atomic<bool> closing_{false};  // the owner is going: no more warm-ups
  LatestJobThread thread_;            // last: joined before what its jobs use goes
};

}  // namespace markerlab::gui
