#include "core/study/study.h"

#include <set>

#include "core/util/error.h"

namespace markerlab {

static void requireMarkersIn(const Actor& actor, const Take& take) {
  for (const auto& m : actor.layout.markers)
    if (take.markerIndex(m.name) < 0)
      throw InputError("actor '" + actor.name + "': layout marker '" + m.name +
                       "' is missing from take " + take.source);
}

void validateActor(const Actor& actor) {
  try {
    actor.layout.validate();
  } catch (const InputError& e) {
    throw InputError("actor '" + actor.name + "': layout: " + e.what());
  }
  if (actor.takes.empty()) throw InputError("actor '" + actor.name + "' has no takes");
  for (const auto& take : actor.takes) requireMarkersIn(actor, take);
  if (actor.layout.headMarkers().size() < 3)
    throw InputError("actor '" + actor.name + "': the layout has " +
                     std::to_string(actor.layout.headMarkers().size()) +
                     " head markers; at least 3 are needed to remove rigid head motion");
  if (actor.basisTake) requireMarkersIn(actor, *actor.basisTake);
  if (actor.basis && actor.basisTake) {
    const int n = actor.basisTake->frameCount();
    auto checkFrame = [&](const std::string& what, int frame) {
      if (frame < 0 || frame >= n)
        throw InputError("actor '" + actor.name + "': basis frame " + std::to_string(frame) +
                         " of " + what + " is outside basis take " + actor.basisTake->source +
                         " (frames 0.." + std::to_string(n - 1) + ")");
    };
    checkFrame("the neutral", actor.basis->neutralFrame);
    for (const auto& [shape, frame] : actor.basis->shapeFrames)
      checkFrame("'" + shape + "'", frame);
  }
  if (actor.scans) {
    const auto& scans = actor.scans;
    for (std::size_t i = 0; i < scans->shapes.size(); ++i)
      if (scans->shapes[i].rows() != scans->neutral.rows())
        throw InputError("actor '" + actor.name + "': scan of '" + scans->shapeNames[i] + "' has " +
                         std::to_string(scans->shapes[i].rows()) + " vertices, the neutral " +
                         std::to_string(scans->neutral.rows()));
    for (const auto& m : actor.layout.markers)
      if (m.vertex && *m.vertex >= scans->vertexCount())
        throw InputError("actor '" + actor.name + "': marker '" + m.name + "' sits on vertex " +
                         std::to_string(*m.vertex) + ", but the neutral scan has " +
                         std::to_string(scans->vertexCount()) + " vertices");
  }
  if (actor.basis && actor.basis->shapeFrames.empty())
    throw InputError("actor '" + actor.name + "': the basis lists no shapes");
  if (actor.scans && actor.basis) {
    std::set<std::string> basisShapes;
    for (const auto& [shape, frame] : actor.basis->shapeFrames) {
      if (!basisShapes.insert(shape).second)
        throw InputError("actor '" + actor.name + "': basis shape '" + shape + "' is listed twice");
      if (actor.scans->shapeIndex(shape) < 0)
        throw InputError("actor '" + actor.name + "': basis shape '" + shape + "' has no scan");
    }
    for (const auto& shape : actor.scans->shapeNames)
      if (!basisShapes.count(shape))
        throw InputError("actor '" + actor.name + "': scan '" + shape + "' has no basis frame");
  }
  if (actor.truth.size() != actor.takes.size() && !actor.truth.empty())
    throw Error("actor '" + actor.name + "': truth is not parallel to the takes");
}

}  // namespace markerlab
