#include "core/animation/head_model.h"

#include <cmath>
#include <limits>

#include "core/capture/marker_data.h"
#include "core/capture/stabilizer.h"

namespace markerlab {

namespace {

// The stabilised rest pose: every layout marker averaged over the valid frames of +-5 frames
// around the reference frame, which is frame 0 of the first take or the basis neutral frame.
MarkerRestMm restPose(const Actor& actor) {
  const Layout& layout = actor.layout;
  const Take& take = actor.basisTake ? *actor.basisTake : actor.takes.front();
  const int around = actor.basisTake && actor.basis ? actor.basis->neutralFrame : 0;
  const FrameMatrix ordered = inLayoutOrder(take, layout);
  const std::vector<int> head = layout.headMarkers();
  const int markers = static_cast<int>(layout.markers.size());
  MarkerRestMm rest = MarkerRestMm::Constant(markers, 3, std::numeric_limits<double>::quiet_NaN());
  // The first frame from `around` on with all head markers is the reference.
  int reference = -1;
  for (int f = std::max(0, around); f < ordered.rows() && reference < 0; ++f) {
    bool all = true;
    for (int m : head) all = all && sampleValid(ordered, f, m);
    if (all) reference = f;
  }
  if (reference < 0) return rest;
  const StabilisedTake s = stabilise(ordered, head, markerColumns(ordered, reference, head));
  const int first = std::max(0, reference - 5);
  const int last = std::min(static_cast<int>(ordered.rows()) - 1, reference + 5);
  for (int m = 0; m < markers; ++m) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int f = first; f <= last; ++f)
      if (sampleValid(s.positionsMm, f, m))
        sum += s.positionsMm.block<1, 3>(f, 3 * m).transpose(), ++n;
    if (n) rest.row(m) = (sum / n).transpose();
  }
  return rest;
}

}  // namespace

HeadModel makeHeadModel(const Actor& actor) {
  HeadModel model;
  const Layout& layout = actor.layout;
  const int markers = static_cast<int>(layout.markers.size());
  model.markers = MarkerRestMm::Constant(markers, 3, std::numeric_limits<double>::quiet_NaN());
  model.placed.assign(markers, 0);
  if (actor.scans) {
    model.hasScan = true;
    model.neutral = actor.scans->neutral;
    model.triangles = actor.scans->triangles;
  }
  std::vector<int> onVertex, without;
  for (int m = 0; m < markers; ++m) {
    const auto& v = layout.markers[m].vertex;
    if (model.hasScan && v && *v < model.neutral.rows()) {
      model.markers.row(m) = model.neutral.row(*v);
      model.placed[m] = 1;
      onVertex.push_back(m);
    } else {
      without.push_back(m);
    }
  }
  if (without.empty()) return model;
  const MarkerRestMm rest = restPose(actor);
  if (!model.hasScan) {
    for (int m : without)
      if (rest.row(m).allFinite()) model.markers.row(m) = rest.row(m), model.placed[m] = 1;
    return model;
  }
  // Register the rest pose to the scan on the markers that have vertices.
  std::vector<int> shared;
  for (int m : onVertex)
    if (rest.row(m).allFinite()) shared.push_back(m);
  if (shared.size() < 3) return model;  // cannot place the others on this scan
  Eigen::Matrix3Xd from(3, shared.size()), to(3, shared.size());
  for (std::size_t i = 0; i < shared.size(); ++i) {
    from.col(static_cast<int>(i)) = rest.row(shared[i]).transpose();
    to.col(static_cast<int>(i)) = model.markers.row(shared[i]).transpose();
  }
  const RigidTransform toScan = fitRigid(from, to);
  for (int m : without)
    if (rest.row(m).allFinite()) {
      model.markers.row(m) = toScan.apply(rest.row(m).transpose()).transpose();
      model.placed[m] = 1;
    }
  return model;
}

HeadMorph::HeadMorph(const Scans& scans) {
  const int v = scans.vertexCount();
  neutral_ = Eigen::Map<const Eigen::VectorXd>(scans.neutral.data(), 3 * v);
  deltas_.resize(3 * v, static_cast<int>(scans.shapes.size()));
  for (std::size_t s = 0; s < scans.shapes.size(); ++s)
    deltas_.col(static_cast<int>(s)) =
        Eigen::Map<const Eigen::VectorXd>(scans.shapes[s].data(), 3 * v) - neutral_;
}

void HeadMorph::apply(const Eigen::VectorXd& weights, VertexMatrix& out) const {
  out.resize(neutral_.size() / 3, 3);
  Eigen::Map<Eigen::VectorXd> flat(out.data(), neutral_.size());
  flat = neutral_;
  flat.noalias() +=
      deltas_ * weights.unaryExpr([](double w) { return std::isfinite(w) ? w : 0.0; });
}

}  // namespace markerlab
