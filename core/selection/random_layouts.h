#pragma once
// The chance baseline: layouts of selection units (pairs and midline markers) drawn at random
// with a given number of markers. A selector is worth running where it beats them.
#include <cstdint>
#include <vector>

namespace markerlab {

// `draws` random unit sets of exactly `markers` markers (`unitSizes[u]`: the markers in unit
// u), each ascending. Draw d of a marker count comes from its own stream, seeded with
// (seed, markers, d), so the layouts do not depend on which other counts are drawn or on
// threads. A draw that cannot be filled exactly is drawn again (at most 32 times, then left
// out: the result may hold fewer than `draws` sets).
std::vector<std::vector<int>> randomUnitLayouts(const std::vector<int>& unitSizes, int markers,
                                                int draws, std::uint64_t seed);

// The value below which a fraction p of `values` lies, interpolated linearly between order
// statistics (Hyndman & Fan's type 7, numpy's and R's default). NaN for no values.
double quantile(std::vector<double> values, double p);

}  // namespace markerlab
