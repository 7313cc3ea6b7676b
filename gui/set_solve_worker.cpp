#include "gui/set_solve_worker.h"

#include <utility>

#include "core/animation/take_weights.h"

namespace markerlab::gui {

SetSolveWorker::SetSolveWorker(std::function<void(SetSolveResult)> deliver)
    : deliver_(std::move(deliver)) {}

SetSolveWorker::~SetSolveWorker() = default;

void SetSolveWorker::submit(SetSolveRequest request) {
  thread_.submit([this, request = std::move(request)](const std::atomic<bool>& stopping) {
    const ActorAnalysis& a = *request.analysis;
    const WeightSolver solver(a.basis->shapesMm, request.mode);
    SetSolveResult result{request, {}};
    result.weights =
        solveTakeWeights(solver, a.displacementsMm[0], a.frameUsed[0], request.faceMarkers);
    if (!stopping) deliver_(std::move(result));
  });
}

}  // namespace markerlab::gui
