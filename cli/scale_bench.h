#pragma once
// markerlab-cli bench --scale: how the poster's analysis grows with face markers, frames and
// restarts, each cell in a child process of its own so that its peak memory is its own.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/study/analysis.h"

namespace markerlab::cli {

// The take played forward, backward, forward... until it has `frames` frames: a longer
// performance with the same motion and no jump at the seams (for how cost grows with frames).
void extendTake(Take& take, int frames);

// The actor with `faceMarkers` face markers (one fewer where that would split a pair): fewer
// by dropping its last face groups, more by adding pairs, each marker of a new pair a fixed
// blend of three existing pairs' markers on its side in every take (a denser layout with the
// same motion, as a design's candidate sites would be). Returns the count reached.
int setFaceMarkerCount(Actor& actor, int faceMarkers, std::uint64_t seed);

struct ScaleCell {
  int faceMarkers = 0;  // 0: the actor's own
  int frames = 0;       // every performance take's, 0: its own
  int restarts = 0;
};

// "M:F:R,M:F:R,...": face markers, frames, restarts of each cell.
std::vector<ScaleCell> parseScaleCells(const std::string& text);
// Face markers 66 / 150 / 500 at 10k frames and 1000 restarts, frames 10k / 100k / 1M at 66
// markers, restarts 100 / 1000 / 10000 at 66 markers and 10k frames: each axis from one base.
std::vector<ScaleCell> defaultScaleCells();

// Runs each cell on the first actor of load() with `parameters` (PFA and the evaluation of its
// sets only: no greedy, random band or folds) and prints the table with the machine line.
int scaleBench(const std::function<Study()>& load, const std::string& what,
               AnalysisParameters parameters, const std::vector<ScaleCell>& cells);

}  // namespace markerlab::cli
