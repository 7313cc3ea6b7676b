#pragma once
// The actor's scans: the procedural neutral head and its blendshapes, modelled on the
// ARKit/ICT ones the real data uses; pairs are made for the left side and mirrored.
#include <string>

#include "core/animation/scans.h"
#include "demo/detail/head_mesh.h"

namespace markerlab::demo {

// The neutral, its triangles and every shape, named as in the real data ("jawOpen",
// "mouthSmile_L", "mouthSmile_R", ...). The sources read "demo/<actorName>/...".
Scans makeScans(const std::string& actorName, const FaceProportions& face);

}  // namespace markerlab::demo
