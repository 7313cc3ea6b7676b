#pragma once
// The animation's one solver thread. Solving a take for a set takes a noticeable moment, and
// the k slider can ask for a new set on every step: the worker keeps only the latest request,
// so a fast sweep solves the set in work and then the last one asked for, never a queue, and
// never more than one at a time. The owner joins it on destruction.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "core/animation/weight_solver.h"
#include "core/study/analysis.h"
#include "gui/latest_job_thread.h"

namespace markerlab::gui {

struct SetSolveRequest {
  std::shared_ptr<const ActorAnalysis> analysis;
  std::vector<int> faceMarkers;
  int k = -1;
  SolverMode mode = SolverMode::Bounded;
  int generation = 0;  // the owner's, to drop results of a set replaced meanwhile
};

struct SetSolveResult {
  SetSolveRequest request;
  Eigen::MatrixXd weights;  // frames of take 0 x shapes
};

class SetSolveWorker {
 public:
  // `deliver` runs on the worker thread with each finished solve; it must hand the result to
  // its owner's thread (a queued call), never touch the owner directly.
  explicit SetSolveWorker(std::function<void(SetSolveResult)> deliver);
  ~SetSolveWorker();  // stops and joins; a solve in progress finishes first, undelivered
  SetSolveWorker(const SetSolveWorker&) = delete;
  SetSolveWorker& operator=(const SetSolveWorker&) = delete;

  // Replaces any request that has not started.
  void submit(SetSolveRequest request);

  // For tests: solves begun so far, and the most that ever ran at once.
  int solvesStarted() const { return thread_.started(); }
  int mostAtOnce() const { return thread_.mostAtOnce(); }

 private:
  std::function<void(SetSolveResult)> deliver_;
  LatestJobThread thread_;  // last: joined before what its jobs use goes
};

}  // namespace markerlab::gui
