#include "gui/set_score_worker.h"

#include <chrono>
#include <exception>
#include <utility>

namespace markerlab::gui {

SetScoreWorker::SetScoreWorker(std::function<void(SetScoreResult)> deliver)
    : deliver_(std::move(deliver)) {}

SetScoreWorker::~SetScoreWorker() {
  // A warm-up stops at its next set; then the thread joins (its member's destructor).
  closing_ = true;
  warming_.cancel();
}

void SetScoreWorker::submit(SetScoreRequest request) {
  thread_.submit([this, request = std::move(request)](const std::atomic<bool>& stopping) {
    const auto start = std::chrono::steady_clock::now();
    SetScoreResult result{request, {}, {}, 0.0};
    try {
      if (!scorer_ || scoredAnalysis_ != request.analysis || scoredStudy_ != request.study) {
        scorer_.reset();
        scoredAnalysis_ = request.analysis;
        scoredStudy_ = request.study;
        scorer_ = std::make_unique<LayoutScorer>(request.study->actors.at(request.actor),
                                                 *request.analysis, request.parameters);
      }
      result.score = scorer_->score(request.faceMarkers);
    } catch (const std::exception& e) {
      result.error = e.what();
    }
    result.solveSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stopping) return;
    const int count = static_cast<int>(request.faceMarkers.size());
    const int faceMarkers = static_cast<int>(request.analysis->faceMarkerNames.size());
    const bool scored = result.error.empty();
    deliver_(std::move(result));
    if (scored) warmAround(count, faceMarkers, stopping);
  });
  warming_.cancel();  // after the request is in: a warm-up that missed it stops
}

void SetScoreWorker::warmAround(int count, int faceMarkers, const std::atomic<bool>& stopping) {
  constexpr int kReach = 8;  // a few clicks either way
  for (int step = 1; step <= 2 * kReach; ++step) {
    // +2, -2, +1, -1, +4, -4, +3, -3, ...: a pair first, then a midline marker.
    const int distance = (step + 1) / 2;
    const int pairFirst = distance % 2 == 1 ? distance + 1 : distance - 1;
    const int size = count + (step % 2 == 1 ? pairFirst : -pairFirst);
    if (size < 1 || size > faceMarkers || scorer_->judgedRandomLayouts(size)) continue;
    warming_.resetCancel();
    if (stopping || closing_ || thread_.hasPending()) return;
    try {
      scorer_->judgeRandomLayouts(size, &warming_);
    } catch (const Cancelled&) {
      return;
    }
  }
}

}  // namespace markerlab::gui
