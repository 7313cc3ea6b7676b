#pragma once
// A study: the actors a researcher compares, each with layout, scans, basis and takes.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/capture/layout.h"
#include "core/animation/scans.h"
#include "core/capture/take.h"
#include "core/animation/weights.h"

namespace markerlab {

// Where the actor holds the neutral face and each basis expression, as 0-based frame
// indices into the basis take.
struct BasisFrames {
  int neutralFrame = 0;
  std::vector<std::pair<std::string, int>> shapeFrames;  // in the study file's order
};

struct Actor {
  std::string name;
  Layout layout;
  std::optional<Scans> scans;  // absent for a plain capture
  std::optional<BasisFrames> basis;
  std::optional<Take> basisTake;
  std::vector<Take> takes;                        // the performances that are analysed
  std::vector<std::optional<WeightTable>> truth;  // parallel to takes; test data only

  bool isPlainCapture() const { return !scans || !basis || !basisTake; }
};

struct Study {
  std::string source;
  std::vector<Actor> actors;
};

// Checks what can be checked without files: the layout, basis frames inside the basis take,
// every basis shape with a scan and the other way round, every scan with the neutral's
// vertex count, every layout vertex inside the scan, every layout marker in every take.
// Throws InputError naming the actor and the culprit.
void validateActor(const Actor& actor);

}  // namespace markerlab
