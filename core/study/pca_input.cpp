#include "core/study/detail/pca_input.h"

#include <algorithm>
#include <cmath>

namespace markerlab::detail {

namespace {

// Whether frame `r` of `face` is complete once the fills [begin, end) (all of frame r, markers
// ascending) are laid over it: the test a filled block's row.allFinite() makes.
bool completeWithFills(const FrameMatrix& face, Eigen::Index r, const GapFill* begin,
                       const GapFill* end) {
  const Eigen::Index markers = face.cols() / 3;
  const double* row = face.row(r).data();
  const GapFill* fill = begin;
  for (Eigen::Index m = 0; m < markers; ++m) {
    const double* value = row + 3 * m;
    if (fill != end && fill->marker == m) value = (fill++)->positionMm;
    if (!std::isfinite(value[0]) || !std::isfinite(value[1]) || !std::isfinite(value[2]))
      return false;
  }
  return true;
}

}  // namespace

PcaInput pcaInputOf(const std::vector<const FrameMatrix*>& faces,
                    const std::vector<std::vector<char>>& frameValid, int maxGapFrames) {
  PcaInput input;
  input.faces = faces;
  input.features = faces.empty() ? 0 : faces.front()->cols();
  for (std::size_t t = 0; t < faces.size(); ++t) {
    const FrameMatrix& face = *faces[t];
    std::vector<GapFill> fills = shortGapFills(face, maxGapFrames);
    input.samplesFilled += static_cast<int>(fills.size());
    // Marker by marker, frames in order: stably by frame, markers ascending within a frame.
    std::stable_sort(fills.begin(), fills.end(),
                     [](const GapFill& a, const GapFill& b) { return a.frame < b.frame; });
    const GapFill* fill = fills.data();
    const GapFill* const fillsEnd = fills.data() + fills.size();
    for (Eigen::Index r = 0; r < face.rows(); ++r) {
      const GapFill* frameEnd = fill;
      while (frameEnd != fillsEnd && frameEnd->frame == r) ++frameEnd;
      if (frameValid[t][static_cast<std::size_t>(r)]) {
        if (completeWithFills(face, r, fill, frameEnd)) {
          input.origin.emplace_back(static_cast<int>(t), static_cast<int>(r));
          input.firstFill.push_back(input.fills.size());
          input.fills.insert(input.fills.end(), fill, frameEnd);
        } else {
          ++input.framesIncomplete;
        }
      }
      fill = frameEnd;
    }
  }
  input.firstFill.push_back(input.fills.size());
  return input;
}

void PcaInput::copy(Eigen::Index first, Eigen::Index count, const std::vector<Eigen::Index>* rows,
                    Eigen::MatrixXd& block) const {
  block.resize(count, features);
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto s =
        static_cast<std::size_t>(rows ? (*rows)[static_cast<std::size_t>(first + i)] : first + i);
    block.row(i) = faces[static_cast<std::size_t>(origin[s].first)]->row(origin[s].second);
    for (std::size_t k = firstFill[s]; k < firstFill[s + 1]; ++k)
      for (int a = 0; a < 3; ++a) block(i, 3 * fills[k].marker + a) = fills[k].positionMm[a];
  }
}

FrameMatrix samplesMatrix(const PcaInput& input, std::vector<FrameMatrix> faces) {
  FrameMatrix samples(0, input.features);
  std::size_t s = 0;
  for (std::size_t t = 0; t < faces.size(); ++t) {
    FrameMatrix face = std::move(faces[t]);  // freed at the end of this take
    Eigen::Index kept = 0;
    for (; s < input.origin.size() && input.origin[s].first == static_cast<int>(t); ++s) {
      const Eigen::Index r = input.origin[s].second;
      if (kept != r) face.row(kept) = face.row(r);  // kept < r: rows that do not overlap
      for (std::size_t k = input.firstFill[s]; k < input.firstFill[s + 1]; ++k)
        for (int a = 0; a < 3; ++a)
          face(kept, 3 * input.fills[k].marker + a) = input.fills[k].positionMm[a];
      ++kept;
    }
    // Frames as rows: fewer rows is a shorter buffer, which realloc shortens in place.
    face.conservativeResize(kept, input.features);
    if (samples.rows() == 0) {
      samples = std::move(face);
    } else {
      const Eigen::Index at = samples.rows();
      samples.conservativeResize(at + kept, input.features);
      samples.bottomRows(kept) = face;
    }
  }
  return samples;
}

PcaResult principalComponentsOf(const PcaInput& input, double variance,
                                const std::vector<Eigen::Index>* rows, Eigen::Index blockFrames) {
  const Eigen::Index frames = rows ? static_cast<Eigen::Index>(rows->size()) : input.sampleCount();
  return principalComponentsOfFrames(
      frames, input.features, variance,
      [&](Eigen::Index first, Eigen::Index count, Eigen::MatrixXd& block) {
        input.copy(first, count, rows, block);
      },
      blockFrames);
}

}  // namespace markerlab::detail
