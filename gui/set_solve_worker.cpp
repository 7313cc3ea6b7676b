#include "gui/set_solve_worker.h"

#include <algorithm>
#include <utility>

#include "core/animation/take_weights.h"

namespace markerlab::gui {

SetSolveWorker::SetSolveWorker(std::function<void(SetSolveResult)> deliver)
    : deliver_(std::move(deliver)), thread_([this] { run(); }) {}

SetSolveWorker::~SetSolveWorker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    pending_.reset();
  }
  wake_.notify_one();
  thread_.join();
}

void SetSolveWorker::submit(SetSolveRequest request) {
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(request);
  }
  wake_.notify_one();
}

void SetSolveWorker::run() {
  for (;;) {
    SetSolveRequest request;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || pending_; });
      if (stopping_) return;
      request = std::move(*pending_);
      pending_.reset();
    }
    ++started_;
    const int now = ++running_;
    int most = mostAtOnce_.load();
    while (most < now && !mostAtOnce_.compare_exchange_weak(most, now)) {
    }
    const ActorAnalysis& a = *request.analysis;
    const WeightSolver solver(a.basis->shapesMm, request.mode);
    SetSolveResult result{std::move(request), {}};
    result.weights =
        solveTakeWeights(solver, a.displacementsMm[0], a.frameUsed[0], result.request.faceMarkers);
    --running_;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
    }
    deliver_(std::move(result));
  }
}

}  // namespace markerlab::gui
