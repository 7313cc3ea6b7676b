#pragma once
// The built-in demo study: three synthetic actors made the way the virtual actors of the
// shared test data are made (scan morph at the marker vertices, rigid head motion, 0.2 mm
// noise, occlusion gaps), but from a procedural head, so that the tool can be tried and
// tested without any file. Everything is drawn from markerlab::Random: the same seed gives
// the same study, bit for bit (a fingerprint test holds GCC and Clang to one value; another
// platform's libm could still round sin, cos or pow differently). How it is made, part by part,
// lives in demo/detail/.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/study/study.h"

namespace markerlab {

struct DemoOptions {
  std::uint64_t seed = 2026;
};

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

}  // namespace markerlab
