#pragma once
// Every selector on the demo study in seconds: PFA with few restarts up to a small k, greedy
// on few screening frames, a small random band, two folds. For tests of what the GUI draws,
// not of the science (tests/analysis does that with the tool's settings).
#include "core/study/analysis.h"

namespace markerlab::test {

inline AnalysisParameters smallSelectorParameters(int kMax, int randomDraws = 10) {
  AnalysisParameters p;
  p.pfa.restarts = 5;
  p.pfa.kMax = kMax;
  p.greedy = true;
  p.randomDraws = randomDraws;
  p.folds = 2;
  p.screenFrames = 60;
  p.randomFrames = 30;
  return p;
}

}  // namespace markerlab::test
