#pragma once
// Lloyd's k-means as docs/algorithm.md section 5 states it, written from that text alone: it
// shares no code with core/selection (only the result type), so that the fast k-means the
// analysis runs is checked against something it could disagree with.
#include <vector>

#include "core/selection/kmeans.h"

namespace markerlab::reference {

// From the centroids at initialRows: assign every point to its nearest centroid (ties to the
// lower cluster index), stop when no assignment changes, else move every centroid to the mean
// of its points and give each empty cluster, in index order, the point farthest from its
// centroid (lowest index on ties; only from a cluster that keeps another point, and none that
// already sits on its centroid). At most maxIterations assignment steps. The centroids of the
// result are the means of the final assignment, the representative of a cluster its member
// nearest that mean (-1 for a cluster without members). reseeded: whether a cluster was
// re-seeded in the run.
KMeansResult lloyd(const PointMatrix& points, const std::vector<int>& initialRows,
                   int maxIterations = 300, bool* reseeded = nullptr);

}  // namespace markerlab::reference
