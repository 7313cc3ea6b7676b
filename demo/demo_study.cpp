#include "demo/demo_study.h"

#include <cstdint>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "core/util/random.h"
#include "demo/detail/blendshapes.h"
#include "demo/detail/capture.h"
#include "demo/detail/capture_settings.h"
#include "demo/detail/demo_layout.h"
#include "demo/detail/head_mesh.h"
#include "demo/detail/head_motion.h"
#include "demo/detail/performance.h"

namespace markerlab {
namespace {

using demo::ColumnOrder;
using demo::FaceProportions;
using demo::kNeutralBasisFrame;

struct ActorRecipe {
  const char* name;
  FaceProportions face;
  Eigen::Vector3d placementMm;  // where in the capture volume the head is at rest
  int performanceFrames;
  ColumnOrder columnOrder;
};

// The three actors differ in face and performance; Ben's and Cleo's takes list the markers in
// another order than their layout, as real exports do, so that readers must match by name.
const ActorRecipe kActors[] = {
    {"Ada", {1.00, 1.00, 0.22, 22.0, 8.0, 1.00}, {50.0, 1500.0, 200.0}, 1200, ColumnOrder::Layout},
    {"Ben",
     {1.05, 1.04, 0.12, 26.0, 11.0, 1.10},
     {-90.0, 1460.0, 320.0},
     1300,
     ColumnOrder::Alphabetical},
    {"Cleo",
     {0.96, 0.97, 0.28, 19.0, 6.0, 1.05},
     {130.0, 1590.0, 80.0},
     1400,
     ColumnOrder::Shuffled},
};

// Independent random streams, so that changing one part of the demo leaves the others alone.
enum class Stream : std::uint64_t {
  Markers = 1,
  CalibrationMotion,
  CalibrationNoise,
  CalibrationGaps,
  PerformanceWeights,
  PerformanceMotion,
  PerformanceNoise,
  PerformanceGaps,
  ColumnOrder,
};

Random streamFor(const DemoOptions& options, std::size_t actor, Stream stream) {
  return Random(options.seed, actor, static_cast<std::uint64_t>(stream));
}

WeightTable weightTable(const Scans& scans, Eigen::MatrixXd values) {
  WeightTable t;
  t.shapeNames = scans.shapeNames;
  t.frames.resize(values.rows());
  for (int fr = 0; fr < static_cast<int>(values.rows()); ++fr) t.frames[fr] = fr;
  t.values = std::move(values);
  return t;
}

std::pair<Actor, DemoActorTruth> makeActor(const DemoOptions& options, std::size_t index) {
  const ActorRecipe& recipe = kActors[index];
  const std::string folder = std::string("demo/") + recipe.name + "/";
  Actor actor;
  DemoActorTruth truth;
  actor.name = recipe.name;
  Scans scans = demo::makeScans(recipe.name, recipe.face);
  Random markerRng = streamFor(options, index, Stream::Markers);
  actor.layout = demo::makeLayout(scans.neutral, recipe.face, markerRng);
  Random orderRng = streamFor(options, index, Stream::ColumnOrder);
  const std::vector<int> columns = demo::columnOrder(actor.layout, recipe.columnOrder, orderRng);
  const int shapeCount = static_cast<int>(scans.shapeNames.size());

  BasisFrames basis;
  basis.neutralFrame = kNeutralBasisFrame;
  for (int k = 0; k < shapeCount; ++k)
    basis.shapeFrames.emplace_back(scans.shapeNames[k], demo::shapeBasisFrame(k));

  {
    truth.calibration.weights = weightTable(scans, demo::calibrationWeights(shapeCount));
    const int frames = static_cast<int>(truth.calibration.weights.values.rows());
    Random motion = streamFor(options, index, Stream::CalibrationMotion);
    truth.calibration.headPoses =
        demo::headMotion(motion, frames, 150, {2.5, 3.0, 1.5}, {3.0, 2.0, 3.0}, recipe.placementMm);
    Random noise = streamFor(options, index, Stream::CalibrationNoise);
    Take take = demo::capture(folder + "calibration.csv", scans, actor.layout, columns,
                              truth.calibration, noise);
    std::vector<bool> gapFree(frames, false);
    auto keepFree = [&](int frame) {
      for (int fr = frame - kDemoBasisGapFreeFrames; fr <= frame + kDemoBasisGapFreeFrames; ++fr)
        gapFree[fr] = true;
    };
    keepFree(basis.neutralFrame);
    for (const auto& [shape, frame] : basis.shapeFrames) keepFree(frame);
    Random gaps = streamFor(options, index, Stream::CalibrationGaps);
    demo::punchGaps(take, actor.layout, gapFree, gaps);
    actor.basisTake = std::move(take);
  }
  {
    DemoTakeTruth performance;
    Random weights = streamFor(options, index, Stream::PerformanceWeights);
    performance.weights =
        weightTable(scans, demo::performanceWeights(scans, recipe.performanceFrames, weights));
    Random motion = streamFor(options, index, Stream::PerformanceMotion);
    performance.headPoses = demo::headMotion(motion, recipe.performanceFrames, 70, {8.0, 9.0, 5.0},
                                             {12.0, 8.0, 12.0}, recipe.placementMm);
    Random noise = streamFor(options, index, Stream::PerformanceNoise);
    Take take =
        demo::capture(folder + "performance.csv", scans, actor.layout, columns, performance, noise);
    Random gaps = streamFor(options, index, Stream::PerformanceGaps);
    demo::punchGaps(take, actor.layout, std::vector<bool>(recipe.performanceFrames, false), gaps);
    actor.takes.push_back(std::move(take));
    actor.truth.push_back(performance.weights);
    truth.takes.push_back(std::move(performance));
  }
  actor.basis = std::move(basis);
  actor.scans = std::move(scans);
  return {std::move(actor), std::move(truth)};
}

}  // namespace

DemoStudy makeDemoStudyWithTruth(const DemoOptions& options) {
  DemoStudy demo;
  demo.study.source = "demo/demo.study.json";
  for (std::size_t i = 0; i < std::size(kActors); ++i) {
    auto [actor, truth] = makeActor(options, i);
    demo.study.actors.push_back(std::move(actor));
    demo.truth.push_back(std::move(truth));
  }
  return demo;
}

Study makeDemoStudy(const DemoOptions& options) {
  return makeDemoStudyWithTruth(options).study;
}

}  // namespace markerlab
