#pragma once
// Capture settings of every demo take, for the demo's parts and for the tests.

namespace markerlab {

inline constexpr double kDemoRateHz = 100.0;
inline constexpr double kDemoNoiseSigmaMm = 0.2;  // per coordinate, head and face markers
inline constexpr double kDemoGapFraction = 0.01;  // of the face-marker samples of each take
inline constexpr int kDemoGapMinFrames = 3;
inline constexpr int kDemoGapMaxFrames = 20;
// The basis and neutral frames, each +-kDemoBasisGapFreeFrames, carry no gaps, so that a
// tool may average a window of up to 7 frames around them.
inline constexpr int kDemoBasisGapFreeFrames = 3;

}  // namespace markerlab
