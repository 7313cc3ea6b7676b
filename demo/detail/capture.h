#pragma once
// The capture of a demo take: the markers on the morphed, moving head, with noise, occlusion
// gaps and the column order of the exporting system.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/animation/scans.h"
#include "core/capture/layout.h"
#include "core/capture/take.h"
#include "core/util/random.h"
#include "demo/demo_study.h"

namespace markerlab {

// One row per layout marker, in layout order, mm.
using MarkerPositionsMm = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// The noise-free capture of one frame: at each marker's vertex v the morph
// neutral[v] + sum_i weights[i] * (shapes[i][v] - neutral[v]) (weights in the order of
// scans.shapeNames), then the rigid head pose. Throws InputError for a marker without a vertex
// or with a vertex outside the scan, and for a weight count other than the shape count.
MarkerPositionsMm demoMarkerPositionsMm(const Scans& scans, const Layout& layout,
                                        const Eigen::VectorXd& weights, const HeadPose& pose);

namespace demo {

// The take's columns list the layout's markers in layout order, or in another order, as
// real exports do, so that readers must match by name.
enum class ColumnOrder { Layout, Alphabetical, Shuffled };
std::vector<int> columnOrder(const Layout& layout, ColumnOrder order, Random& rng);

// The take of `truth` at kDemoRateHz with kDemoNoiseSigmaMm of noise per coordinate; take
// column c holds layout marker columns[c].
Take capture(std::string source, const Scans& scans, const Layout& layout,
             const std::vector<int>& columns, const DemoTakeTruth& truth, Random& noise);

// Occlusions: runs of kDemoGapMinFrames..kDemoGapMaxFrames invalid samples on face markers
// (head markers stay visible, as on the real data) until kDemoGapFraction of the face samples
// are gone. Runs never touch, so every gap in the take is one run, and never cover a frame
// whose gapFree is true.
void punchGaps(Take& take, const Layout& layout, const std::vector<bool>& gapFree, Random& rng);

}  // namespace demo
}  // namespace markerlab
