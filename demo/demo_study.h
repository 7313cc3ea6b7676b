#pragma once
// The built-in demo study: three synthetic actors made the way the virtual actors of the
// shared test data are made (scan morph at the marker vertices, rigid head motion, 0.2 mm
// noise, occlusion gaps), but from a procedural head, so that the tool can be tried and
// tested without any file. Everything is drawn from markerlab::Random: the same seed gives
// the same study, bit for bit (a fingerprint test holds GCC and Clang to one value; another
// platform's libm could still round sin, cos or pow differently).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/study/study.h"

namespace markerlab {

struct DemoOptions {
  std::uint64_t seed = 2026;
};

// Capture settings of every demo take, for the tests and for the CLI's description.
inline constexpr double kDemoRateHz = 100.0;
inline constexpr double kDemoNoiseSigmaMm = 0.2;  // per coordinate, head and face markers
inline constexpr double kDemoGapFraction = 0.01;  // of the face-marker samples of each take
inline constexpr int kDemoGapMinFrames = 3;
inline constexpr int kDemoGapMaxFrames = 20;
// The basis and neutral frames, each +-kDemoBasisGapFreeFrames, carry no gaps, so that a
// tool may average a window of up to 7 frames around them.
inline constexpr int kDemoBasisGapFreeFrames = 3;

// The rigid head pose of one frame: a point p of the scan (mm, Y up, face toward +Z) is
// captured at rotation * p + translationMm.
struct HeadPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translationMm = Eigen::Vector3d::Zero();
};

// What a demo take was made from, besides its noise and gaps.
struct DemoTakeTruth {
  WeightTable weights;              // the actor's shapeNames; frames 0..n-1
  std::vector<HeadPose> headPoses;  // one per frame
};

struct DemoActorTruth {
  DemoTakeTruth calibration;         // of Actor::basisTake
  std::vector<DemoTakeTruth> takes;  // parallel to Actor::takes
};

struct DemoStudy {
  Study study;
  std::vector<DemoActorTruth> truth;  // parallel to study.actors
};

// Actors "Ada", "Ben" and "Cleo", each with a procedural head scan and its blendshapes, a
// symmetric layout of 6 head and 62 face markers, a calibration take (neutral, then every
// shape in turn) and one performance take with its true weights in Actor::truth.
Study makeDemoStudy(const DemoOptions& options = {});

// The same study together with the head poses and the calibration weights it was made from,
// which a study file has no place for.
DemoStudy makeDemoStudyWithTruth(const DemoOptions& options = {});

// One row per layout marker, in layout order, mm.
using MarkerPositionsMm = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// The noise-free capture of one frame: at each marker's vertex v the morph
// neutral[v] + sum_i weights[i] * (shapes[i][v] - neutral[v]) (weights in the order of
// scans.shapeNames), then the rigid head pose. Throws InputError for a marker without a vertex
// or with a vertex outside the scan, and for a weight count other than the shape count.
MarkerPositionsMm demoMarkerPositionsMm(const Scans& scans, const Layout& layout,
                                        const Eigen::VectorXd& weights, const HeadPose& pose);

}  // namespace markerlab
