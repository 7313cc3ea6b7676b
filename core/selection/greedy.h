#pragma once
// Marker selection driven by the evaluation's own error: backward elimination of selection
// units (left/right pairs and midline markers) from the complete set, forward steps at small
// counts, then an exchange pass at every count. Works on any set error, so that it can be
// checked against exhaustive search on small problems.
#include <functional>
#include <vector>

#include "core/util/progress.h"

namespace markerlab {

struct GreedyOptions {
  int threads = 0;            // 0: all cores; the result does not depend on it
  bool exchange = true;       // swap one unit in for one out while the error drops
  int exchangeCandidates = 4;  // the K least useful units in the set x the K most useful out
  int exchangeRounds = 4;      // at most this many accepted swaps per count
  // Exchanges only at the counts whose sets have this many markers (0: no limit), for a
  // caller that wants a few counts out of hundreds of units (a layout designed on a scan).
  int exchangeMinMarkers = 0, exchangeMaxMarkers = 0;
  int forwardUnits = 6;        // forward selection up to this many units (0: none)
  // With a cheaper screening error: at each step the candidates are ranked by it and only the
  // best `verifyTop` are judged by the error itself, which alone decides.
  int verifyTop = 4;
};

// The error of a set of units (ascending unit indices, never empty). `near` is the set whose
// neighbours are being judged (a unit or a swap away; empty for none), which the error may
// start its work from; the value must not depend on it beyond rounding. Called from several
// threads at once, and at most once for each (units, near): a question asked again is
// answered with the first call's value.
using UnitSetError =
    std::function<double(const std::vector<int>& units, const std::vector<int>& near)>;

struct GreedyPath {
  // Index c (1 .. units): the set of c units. `eliminated`: the plain backward elimination;
  // `chosen`: the best set found with the same number of markers (forward steps and
  // exchanges), never worse than `eliminated` in the error the search saw.
  std::vector<std::vector<int>> eliminated, chosen;
  std::vector<double> eliminatedError, chosenError;
  long evaluations = 0;        // calls of the error (distinct questions)
  long screenEvaluations = 0;  // calls of the screening error
};

// `unitSizes[u]`: the markers in unit u (a swap only trades units of the same size, so that a
// count's marker number stays that of the elimination). Cancel is honoured between steps.
// `screen` (optional) is a cheaper error that ranks candidates before `error` judges the best
// of them; GreedyPath's errors are always `error`'s.
GreedyPath greedySelection(const std::vector<int>& unitSizes, const UnitSetError& error,
                           const GreedyOptions& options, const Progress* progress = nullptr,
                           double progressStart = 0.0, double progressSpan = 1.0,
                           const UnitSetError* screen = nullptr);

}  // namespace markerlab
