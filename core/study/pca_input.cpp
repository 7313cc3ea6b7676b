#include "core/study/detail/pca_input.h"

#include "core/capture/marker_data.h"

namespace markerlab::detail {

PcaInput pcaInputOf(std::vector<FrameMatrix> faces,
                    const std::vector<std::vector<char>>& frameValid, int maxGapFrames) {
  PcaInput input;
  const Eigen::Index columns = faces.empty() ? 0 : faces.front().cols();
  input.samples.resize(0, columns);
  for (std::size_t t = 0; t < faces.size(); ++t) {
    FrameMatrix face = std::move(faces[t]);  // freed at the end of this take
    input.samplesFilled += fillShortGaps(face, maxGapFrames);
    Eigen::Index kept = 0;
    for (Eigen::Index r = 0; r < face.rows(); ++r) {
      if (!frameValid[t][static_cast<std::size_t>(r)]) continue;
      if (!face.row(r).allFinite()) {
        ++input.framesIncomplete;
        continue;
      }
      if (kept != r) face.row(kept) = face.row(r);  // kept < r: rows that do not overlap
      ++kept;
      input.origin.emplace_back(static_cast<int>(t), static_cast<int>(r));
    }
    // Frames as rows: fewer rows is a shorter buffer, which realloc shortens in place.
    face.conservativeResize(kept, columns);
    if (input.samples.rows() == 0) {
      input.samples = std::move(face);
    } else {
      const Eigen::Index at = input.samples.rows();
      input.samples.conservativeResize(at + kept, columns);
      input.samples.bottomRows(kept) = face;
    }
  }
  return input;
}

}  // namespace markerlab::detail
