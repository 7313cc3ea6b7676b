#include "core/animation/take_weights.h"

#include <limits>
#include <numeric>

namespace markerlab {

void solveUsedFrames(const WeightSolver& solver, const FrameMatrix& displacementsMm,
                     const std::vector<char>& frameUsed, const std::vector<int>& faceMarkers,
                     Eigen::Index blockFrames,
                     const std::function<void(const std::vector<Eigen::Index>& frames,
                                              const RowMajorMatrix& weights)>& use,
                     int* notConverged, const FrameActiveSets* startFrom,
                     FrameActiveSets* endedOn) {
  SetWeightSolver set(solver, faceMarkers);
  const Eigen::Index frames = displacementsMm.rows();
  const int shapes = solver.shapeCount();
  if (endedOn) endedOn->setZero(frames, shapes);
  std::vector<Eigen::Index> block;
  FrameMatrix rows;
  RowMajorMatrix weights;
  FrameActiveSets startRows, endedRows;
  for (Eigen::Index f = 0; f < frames;) {
    block.clear();
    for (; f < frames && static_cast<Eigen::Index>(block.size()) < blockFrames; ++f)
      if (frameUsed[static_cast<std::size_t>(f)]) block.push_back(f);
    if (block.empty()) break;
    const Eigen::Index n = static_cast<Eigen::Index>(block.size());
    rows.resize(n, displacementsMm.cols());
    if (startFrom) startRows.resize(n, shapes);
    for (Eigen::Index i = 0; i < n; ++i) {
      rows.row(i) = displacementsMm.row(block[i]);
      if (startFrom) startRows.row(i) = startFrom->row(block[i]);
    }
    set.solveFrames(rows, std::vector<char>(n, 1), weights, startFrom ? &startRows : nullptr,
                    endedOn ? &endedRows : nullptr);
    if (endedOn)
      for (Eigen::Index i = 0; i < n; ++i) endedOn->row(block[i]) = endedRows.row(i);
    use(block, weights);
  }
  if (notConverged) *notConverged += set.nonConverged();
}

Eigen::MatrixXd solveTakeWeights(const WeightSolver& solver, const FrameMatrix& displacementsMm,
                                 const std::vector<char>& frameValid,
                                 const std::vector<int>& faceMarkers, int* notConverged,
                                 const FrameActiveSets* startFrom, FrameActiveSets* endedOn) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(displacementsMm.rows(), solver.shapeCount(),
                                                  std::numeric_limits<double>::quiet_NaN());
  solveUsedFrames(
      solver, displacementsMm, frameValid, faceMarkers, kSolveBlockFrames,
      [&](const std::vector<Eigen::Index>& frames, const RowMajorMatrix& weights) {
        for (std::size_t i = 0; i < frames.size(); ++i)
          out.row(frames[i]) = weights.row(static_cast<Eigen::Index>(i));
      },
      notConverged, startFrom, endedOn);
  return out;
}

std::vector<Eigen::MatrixXd> completeSetWeights(const WeightSolver& solver,
                                                const std::vector<FrameMatrix>& displacementsMm,
                                                const std::vector<std::vector<char>>& frameUsed) {
  std::vector<Eigen::MatrixXd> out;
  if (displacementsMm.empty()) return out;
  std::vector<int> all(displacementsMm.front().cols() / 3);
  std::iota(all.begin(), all.end(), 0);
  for (std::size_t t = 0; t < displacementsMm.size(); ++t)
    out.push_back(solveTakeWeights(solver, displacementsMm[t], frameUsed[t], all));
  return out;
}

}  // namespace markerlab
