#pragma once
// The actor's marker layout: 6 head markers on the skull and 62 face markers, symmetric,
// after the layout of the virtual actors of the shared data.
#include "core/capture/layout.h"
#include "core/util/random.h"
#include "demo/detail/head_mesh.h"

namespace markerlab::demo {

// Each marker on a vertex of `neutral`, nudged at random to a neighbouring vertex (or kept),
// as re-attaching markers in a new session never hits the same spot.
Layout makeLayout(const VertexMatrix& neutral, const FaceProportions& f, Random& rng);

}  // namespace markerlab::demo
