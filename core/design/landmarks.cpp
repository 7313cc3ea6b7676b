#include "core/design/landmarks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/design/surface.h"

namespace markerlab {

namespace {

struct Loop {
  std::vector<Eigen::Vector3d> local;  // (left, up, forward) per loop vertex
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double minX = 0, maxX = 0;
};

// The skin vertex nearest in (left, up) to (x, y) within `radius`, the most forward of them:
// what a finger finds pressing on the face at that height and width.
bool surfaceAt(const std::vector<Eigen::Vector3d>& skin, double x, double y, double radius,
               Eigen::Vector3d& out) {
  bool found = false;
  for (const Eigen::Vector3d& q : skin)
    if (std::hypot(q.x() - x, q.y() - y) <= radius && (!found || q.z() > out.z())) {
      out = q;
      found = true;
    }
  return found;
}

Eigen::Vector3d global(const FaceFrame& f, const Eigen::Vector3d& local) {
  return f.centre + local.x() * f.left + local.y() * f.up + local.z() * f.forward;
}

}  // namespace

std::vector<Landmark> findLandmarks(const Scans& scans, const FaceFrame& frame,
                                    const std::vector<char>& skin) {
  std::vector<Eigen::Vector3d> skinLocal;
  for (int v = 0; v < scans.vertexCount(); ++v)
    if (skin[v]) skinLocal.push_back(frame.local(scans.neutral.row(v).transpose()));
  std::vector<Landmark> out;
  const auto add = [&](const std::string& name, const std::string& side, const Eigen::Vector3d& l) {
    out.push_back({name, side, global(frame, l)});
  };
  // The nose tip: the most forward skin vertex within 5 mm of the midline.
  Eigen::Vector3d tip(0, 0, -std::numeric_limits<double>::infinity());
  for (const Eigen::Vector3d& q : skinLocal)
    if (std::abs(q.x()) < 5 && q.z() > tip.z()) tip = q;

  std::vector<Loop> loops;
  for (const auto& indices : boundaryLoops(scans.vertexCount(), scans.triangles)) {
    Loop l;
    for (int v : indices) l.local.push_back(frame.local(scans.neutral.row(v).transpose()));
    for (const auto& q : l.local) l.centre += q;
    l.centre /= static_cast<double>(l.local.size());
    l.minX = l.maxX = l.local.front().x();
    for (const auto& q : l.local) l.minX = std::min(l.minX, q.x()), l.maxX = std::max(l.maxX, q.x());
    loops.push_back(std::move(l));
  }
  // The mouth: across the midline, below the face centre, the most forward such loop.
  const Loop* mouth = nullptr;
  for (const Loop& l : loops)
    if (l.minX < 0 && l.maxX > 0 && l.centre.y() < 0 && (!mouth || l.centre.z() > mouth->centre.z()))
      mouth = &l;
  // The eyes: one loop on each side above the centre, the most forward on each side.
  const Loop* eye[2] = {nullptr, nullptr};  // left (+x), right
  for (const Loop& l : loops) {
    if (l.centre.y() <= 0 || (l.minX < 0 && l.maxX > 0)) continue;
    const int side = l.centre.x() > 0 ? 0 : 1;
    if (!eye[side] || l.centre.z() > eye[side]->centre.z()) eye[side] = &l;
  }
  if (!mouth || !eye[0] || !eye[1] || tip.z() == -std::numeric_limits<double>::infinity()) {
    if (std::isfinite(tip.z())) add("nose tip", "", tip);
    return out;
  }
  add("nose tip", "", tip);
  Eigen::Vector3d q;
  // Lips: the mouth opening's ends and its upper and lower edge at the midline.
  const auto byX = [](const auto& a, const auto& b) { return a.x() < b.x(); };
  const Eigen::Vector3d cornerL = *std::max_element(mouth->local.begin(), mouth->local.end(), byX);
  const Eigen::Vector3d cornerR = *std::min_element(mouth->local.begin(), mouth->local.end(), byX);
  add("lip corner", "L", cornerL);
  add("lip corner", "R", cornerR);
  const double mouthWidth = cornerL.x() - cornerR.x();
  double upperY = -1e9, lowerY = 1e9;
  for (const auto& p : mouth->local)
    if (std::abs(p.x()) < 0.1 * mouthWidth) upperY = std::max(upperY, p.y()), lowerY = std::min(lowerY, p.y());
  if (surfaceAt(skinLocal, 0, upperY + 3, 3, q)) add("upper lip", "", q);
  if (surfaceAt(skinLocal, 0, lowerY - 3, 3, q)) add("lower lip", "", q);
  if (surfaceAt(skinLocal, 0, lowerY - 0.45 * mouthWidth, 4, q)) add("chin", "", q);
  double browY = 0;
  for (int s = 0; s < 2; ++s) {
    const std::string side = s == 0 ? "L" : "R";
    const Loop& e = *eye[s];
    const auto byOutward = [&](const auto& a, const auto& b) { return std::abs(a.x()) < std::abs(b.x()); };
    const auto byY = [](const auto& a, const auto& b) { return a.y() < b.y(); };
    const Eigen::Vector3d inner = *std::min_element(e.local.begin(), e.local.end(), byOutward);
    const Eigen::Vector3d outer = *std::max_element(e.local.begin(), e.local.end(), byOutward);
    const Eigen::Vector3d top = *std::max_element(e.local.begin(), e.local.end(), byY);
    const Eigen::Vector3d bottom = *std::min_element(e.local.begin(), e.local.end(), byY);
    const double width = std::abs(outer.x() - inner.x());
    add("eye inner corner", side, inner);
    add("eye outer corner", side, outer);
    if (surfaceAt(skinLocal, top.x(), top.y(), 3, q)) add("upper lid", side, q);
    if (surfaceAt(skinLocal, bottom.x(), bottom.y(), 3, q)) add("lower lid", side, q);
    browY = top.y() + 0.8 * width;
    if (surfaceAt(skinLocal, inner.x(), browY, 3, q)) add("brow inner end", side, q);
    if (surfaceAt(skinLocal, top.x(), browY, 3, q)) add("brow", side, q);
    if (surfaceAt(skinLocal, outer.x(), browY - 0.2 * width, 3, q)) add("brow outer end", side, q);
    const double cornerY = 0.5 * (bottom.y() + (s == 0 ? cornerL.y() : cornerR.y()));
    if (surfaceAt(skinLocal, e.centre.x(), cornerY, 4, q)) add("cheek", side, q);
  }
  const double innerY = 0.5 * (eye[0]->centre.y() + eye[1]->centre.y());
  if (surfaceAt(skinLocal, 0, innerY, 3, q)) add("nose bridge", "", q);
  if (surfaceAt(skinLocal, 0, browY + 30, 4, q)) add("forehead", "", q);
  return out;
}

LandmarkPlace nearestLandmark(const std::vector<Landmark>& landmarks, const FaceFrame& frame,
                              const Eigen::Vector3d& p) {
  LandmarkPlace place;
  const Landmark* best = nullptr;
  for (const Landmark& l : landmarks)
    if (!best || (l.positionMm - p).norm() < (best->positionMm - p).norm()) best = &l;
  if (!best) return place;
  place.distanceMm = (best->positionMm - p).norm();
  std::ostringstream text;
  if (place.distanceMm > 40.0) {
    // Far from every landmark: the region says more than a distance to the nearest one.
    double lowest = INFINITY, hindmost = INFINITY;
    for (const Landmark& l : landmarks) {
      const Eigen::Vector3d a = frame.local(l.positionMm);
      lowest = std::min(lowest, a.y());
      hindmost = std::min(hindmost, a.z());
    }
    const Eigen::Vector3d b = frame.local(p);
    const std::string side = std::abs(b.x()) < 1.0 ? "" : b.x() > 0 ? " L" : " R";
    if (b.y() < lowest - 20.0) place.text = "neck" + side;
    else if (b.z() < hindmost - 20.0) place.text = "side of the head" + side;
    if (!place.text.empty()) {
      place.text += ", " + std::to_string(std::lround(place.distanceMm)) + " mm from " + best->name;
      return place;
    }
  }
  text << best->name << (best->side.empty() ? "" : " " + best->side);
  if (place.distanceMm >= 3.0) {
    const Eigen::Vector3d a = frame.local(best->positionMm), b = frame.local(p);
    const double outward = std::abs(b.x()) - std::abs(a.x()), up = b.y() - a.y();
    const char* where = std::abs(up) >= std::abs(outward) ? (up > 0 ? "above" : "below")
                        : (outward > 0 ? "outward" : "toward the midline");
    text << ", " << std::lround(place.distanceMm) << " mm " << where;
  }
  place.text = text.str();
  return place;
}

}  // namespace markerlab
