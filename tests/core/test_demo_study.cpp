#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "core/util/error.h"
#include "demo/demo_study.h"
#include "demo/detail/capture.h"
#include "demo/detail/capture_settings.h"
#include "same_bits.h"

using namespace markerlab;

namespace {

// One study for the tests that only look; generating it takes a fraction of a second.
const DemoStudy& sharedDemo() {
  static const DemoStudy d = makeDemoStudyWithTruth();
  return d;
}

using markerlab::test::sameBits;

bool sameTake(const Take& a, const Take& b) {
  return a.source == b.source && a.markerNames == b.markerNames && a.rateHz == b.rateHz &&
         sameBits(a.positionsMm, b.positionsMm);
}

bool sameLayout(const Layout& a, const Layout& b) {
  if (a.markers.size() != b.markers.size()) return false;
  for (std::size_t i = 0; i < a.markers.size(); ++i) {
    const auto &x = a.markers[i], &y = b.markers[i];
    if (x.name != y.name || x.role != y.role || x.mirror != y.mirror || x.vertex != y.vertex)
      return false;
  }
  return true;
}

bool sameWeights(const WeightTable& a, const WeightTable& b) {
  return a.shapeNames == b.shapeNames && a.frames == b.frames && sameBits(a.values, b.values);
}

bool sameActor(const Actor& a, const Actor& b) {
  if (a.name != b.name || !sameLayout(a.layout, b.layout)) return false;
  const Scans &s = *a.scans, &t = *b.scans;
  if (s.neutralSource != t.neutralSource || !sameBits(s.neutral, t.neutral) ||
      !sameBits(s.triangles, t.triangles) || s.shapeNames != t.shapeNames ||
      s.shapes.size() != t.shapes.size())
    return false;
  for (std::size_t i = 0; i < s.shapes.size(); ++i)
    if (!sameBits(s.shapes[i], t.shapes[i])) return false;
  if (a.basis->neutralFrame != b.basis->neutralFrame ||
      a.basis->shapeFrames != b.basis->shapeFrames || !sameTake(*a.basisTake, *b.basisTake) ||
      a.takes.size() != b.takes.size() || a.truth.size() != b.truth.size())
    return false;
  for (std::size_t i = 0; i < a.takes.size(); ++i)
    if (!sameTake(a.takes[i], b.takes[i]) || !sameWeights(*a.truth[i], *b.truth[i])) return false;
  return true;
}

Eigen::Vector3d vertex(const Scans& scans, int shape, int v) {
  return (shape < 0 ? scans.neutral : scans.shapes[shape]).row(v).transpose();
}

Eigen::Vector3d reflected(const Eigen::Vector3d& p) {
  return {-p.x(), p.y(), p.z()};
}

// The vertex at exactly (-x, y, z) of each vertex, or -1.
std::vector<int> mirrorVertices(const Scans& scans) {
  std::map<std::tuple<double, double, double>, int> at;
  for (int v = 0; v < scans.vertexCount(); ++v)
    at[{scans.neutral(v, 0), scans.neutral(v, 1), scans.neutral(v, 2)}] = v;
  std::vector<int> mirror(scans.vertexCount(), -1);
  for (int v = 0; v < scans.vertexCount(); ++v) {
    // -0.0 and 0.0 compare equal in the map, so midline vertices find themselves.
    auto it = at.find({-scans.neutral(v, 0), scans.neutral(v, 1), scans.neutral(v, 2)});
    if (it != at.end()) mirror[v] = it->second;
  }
  return mirror;
}

std::string mirrorShapeName(const std::string& name) {
  if (name.size() > 2 && name.ends_with("_L")) return name.substr(0, name.size() - 1) + "R";
  if (name.size() > 2 && name.ends_with("_R")) return name.substr(0, name.size() - 1) + "L";
  return name;
}

// Layout index of each take column.
std::vector<int> layoutIndices(const Actor& actor, const Take& take) {
  std::vector<int> out;
  for (const auto& name : take.markerNames) out.push_back(actor.layout.indexOf(name));
  return out;
}

double rotationAngleDeg(const Eigen::Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

}  // namespace

TEST(DemoStudy, SameSeedGivesTheSameStudyBitForBit) {
  const Study& a = sharedDemo().study;
  const Study b = makeDemoStudy(DemoOptions{2026});
  ASSERT_EQ(a.actors.size(), b.actors.size());
  EXPECT_EQ(a.source, b.source);
  for (std::size_t i = 0; i < a.actors.size(); ++i)
    EXPECT_TRUE(sameActor(a.actors[i], b.actors[i])) << a.actors[i].name;
}

TEST(DemoStudy, AnotherSeedGivesOtherTakes) {
  const Study& a = sharedDemo().study;
  const Study b = makeDemoStudy(DemoOptions{1});
  ASSERT_EQ(a.actors.size(), b.actors.size());
  for (std::size_t i = 0; i < a.actors.size(); ++i) {
    EXPECT_FALSE(sameTake(a.actors[i].takes[0], b.actors[i].takes[0])) << a.actors[i].name;
    EXPECT_FALSE(sameTake(*a.actors[i].basisTake, *b.actors[i].basisTake)) << a.actors[i].name;
    EXPECT_FALSE(sameWeights(*a.actors[i].truth[0], *b.actors[i].truth[0])) << a.actors[i].name;
  }
}

// A fingerprint (FNV-1a over the bits of every number) of the default study, so that a
// platform or compiler that computes it differently is caught. Update the value when the demo
// is changed on purpose.
TEST(DemoStudy, DefaultStudyHasItsKnownFingerprint) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  auto add = [&](const double* data, Eigen::Index n) {
    for (Eigen::Index i = 0; i < n; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, data + i, sizeof bits);
      for (int byte = 0; byte < 8; ++byte)
        hash = (hash ^ ((bits >> (8 * byte)) & 0xFF)) * 0x100000001b3ULL;
    }
  };
  for (const auto& actor : sharedDemo().study.actors) {
    add(actor.scans->neutral.data(), actor.scans->neutral.size());
    for (const auto& shape : actor.scans->shapes) add(shape.data(), shape.size());
    add(actor.basisTake->positionsMm.data(), actor.basisTake->positionsMm.size());
    for (const auto& take : actor.takes) add(take.positionsMm.data(), take.positionsMm.size());
    for (const auto& truth : actor.truth) add(truth->values.data(), truth->values.size());
  }
  EXPECT_EQ(hash, 14056417951490255754ULL);
}

TEST(DemoStudy, EveryActorPassesValidation) {
  const Study& study = sharedDemo().study;
  EXPECT_EQ(study.source, "demo/demo.study.json");
  ASSERT_EQ(study.actors.size(), 3u);
  std::set<std::string> names;
  for (const auto& actor : study.actors) {
    SCOPED_TRACE(actor.name);
    names.insert(actor.name);
    EXPECT_NO_THROW(validateActor(actor));
    ASSERT_FALSE(actor.isPlainCapture());
    ASSERT_EQ(actor.takes.size(), 1u);
    ASSERT_EQ(actor.truth.size(), 1u);
    ASSERT_TRUE(actor.truth[0].has_value());
    EXPECT_EQ(actor.takes[0].source, "demo/" + actor.name + "/performance.csv");
    EXPECT_EQ(actor.basisTake->source, "demo/" + actor.name + "/calibration.csv");
    for (const Take* take : {&actor.takes[0], &*actor.basisTake}) {
      EXPECT_EQ(take->rateHz, 100.0);
      EXPECT_EQ(take->markerCount(), static_cast<int>(actor.layout.markers.size()));
    }
    const int frames = actor.takes[0].frameCount() + actor.basisTake->frameCount();
    EXPECT_LT(frames, 4000) << "the demo is meant to analyse in seconds";
    EXPECT_GE(actor.takes[0].frameCount(), 1000);
    EXPECT_LE(actor.takes[0].frameCount(), 1500);
  }
  EXPECT_EQ(names.size(), 3u);
}

TEST(DemoStudy, HeadIsAClosedMirrorSymmetricMesh) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    const Scans& scans = *actor.scans;
    EXPECT_GE(scans.vertexCount(), 3000);
    EXPECT_LE(scans.vertexCount(), 5000);
    const double width = scans.neutral.col(0).maxCoeff() - scans.neutral.col(0).minCoeff();
    EXPECT_NEAR(width, 150.0, 12.0);
    // Face toward +Z, Y up: the front-most point is the nose tip, on the midline, below the
    // eyes and well in front of the origin.
    Eigen::Index noseTip = 0;
    EXPECT_GT(scans.neutral.col(2).maxCoeff(&noseTip), 100.0);
    EXPECT_EQ(scans.neutral(noseTip, 0), 0.0);
    EXPECT_GT(scans.neutral(noseTip, 1), -20.0);
    EXPECT_LT(scans.neutral(noseTip, 1), 30.0);
    EXPECT_GT(scans.neutral.col(1).maxCoeff(), 120.0) << "the crown";

    const std::vector<int> mirror = mirrorVertices(scans);
    for (int v = 0; v < scans.vertexCount(); ++v) ASSERT_GE(mirror[v], 0) << "vertex " << v;

    // Closed and consistently oriented: every edge is used once in each direction.
    std::map<std::pair<int, int>, int> edges;
    std::set<std::array<int, 3>> triangles;
    double volume = 0.0;
    for (int t = 0; t < scans.triangles.rows(); ++t) {
      const int a = scans.triangles(t, 0), b = scans.triangles(t, 1), c = scans.triangles(t, 2);
      ASSERT_TRUE(a >= 0 && b >= 0 && c >= 0 && a < scans.vertexCount() &&
                  b < scans.vertexCount() && c < scans.vertexCount());
      ++edges[{a, b}], ++edges[{b, c}], ++edges[{c, a}];
      std::array<int, 3> sorted{a, b, c};
      std::sort(sorted.begin(), sorted.end());
      triangles.insert(sorted);
      volume += vertex(scans, -1, a).dot(vertex(scans, -1, b).cross(vertex(scans, -1, c))) / 6.0;
    }
    for (const auto& [edge, count] : edges) {
      ASSERT_EQ(count, 1) << edge.first << "-" << edge.second;
      ASSERT_EQ(edges.count({edge.second, edge.first}), 1u) << edge.first << "-" << edge.second;
    }
    EXPECT_GT(volume, 1.0e6) << "normals point outward (a head holds a few litres)";
    // The triangulation is its own mirror image too.
    for (const auto& t : triangles) {
      std::array<int, 3> m{mirror[t[0]], mirror[t[1]], mirror[t[2]]};
      std::sort(m.begin(), m.end());
      ASSERT_TRUE(triangles.count(m));
    }
  }
}

TEST(DemoStudy, LayoutIsSymmetricWithPairsOnMirrorVertices) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    const Layout& layout = actor.layout;
    const Scans& scans = *actor.scans;
    EXPECT_GE(layout.headMarkers().size(), 4u);
    EXPECT_LE(layout.headMarkers().size(), 6u);
    EXPECT_GE(layout.faceMarkers().size(), 55u);
    EXPECT_LE(layout.faceMarkers().size(), 65u);
    std::set<int> vertices;
    int midline = 0;
    for (const auto& m : layout.markers) {
      ASSERT_TRUE(m.vertex.has_value()) << m.name;
      ASSERT_LT(*m.vertex, scans.vertexCount()) << m.name;
      EXPECT_TRUE(vertices.insert(*m.vertex).second) << m.name << " shares its vertex";
      const Eigen::Vector3d p = vertex(scans, -1, *m.vertex);
      if (m.mirror.empty()) {
        ++midline;
        EXPECT_EQ(p.x(), 0.0) << m.name;
        continue;
      }
      const auto& partner = layout.markers[layout.indexOf(m.mirror)];
      EXPECT_EQ(vertex(scans, -1, *partner.vertex), reflected(p)) << m.name;
      // +X is the actor's left.
      if (m.name.ends_with("_L")) {
        EXPECT_GT(p.x(), 0.0) << m.name;
      } else {
        EXPECT_LT(p.x(), 0.0) << m.name;
      }
    }
    EXPECT_GE(midline, 3);
  }
}

TEST(DemoStudy, MarkersSitOnNeighbouringVerticesFromActorToActor) {
  const auto& actors = sharedDemo().study.actors;
  for (std::size_t i = 1; i < actors.size(); ++i) {
    ASSERT_EQ(actors[i].layout.markers.size(), actors[0].layout.markers.size());
    int moved = 0;
    for (std::size_t m = 0; m < actors[0].layout.markers.size(); ++m) {
      const auto& a = actors[0].layout.markers[m];
      const auto& b = actors[i].layout.markers[m];
      EXPECT_EQ(a.name, b.name);
      const Eigen::Vector3d pa = vertex(*actors[0].scans, -1, *a.vertex);
      const Eigen::Vector3d pb = vertex(*actors[i].scans, -1, *b.vertex);
      EXPECT_LT((pa - pb).norm(), 25.0) << a.name << " stays where it belongs on the face";
      moved += a.vertex != b.vertex;
    }
    EXPECT_GT(moved, 20) << actors[i].name;
  }
}

TEST(DemoStudy, LeftAndRightShapesAreExactMirrorImages) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    const Scans& scans = *actor.scans;
    const std::vector<int> mirror = mirrorVertices(scans);
    int pairs = 0;
    for (int s = 0; s < static_cast<int>(scans.shapeNames.size()); ++s) {
      const int other = scans.shapeIndex(mirrorShapeName(scans.shapeNames[s]));
      ASSERT_GE(other, 0) << scans.shapeNames[s] << " has no mirror shape";
      pairs += other != s;
      for (int v = 0; v < scans.vertexCount(); ++v)
        ASSERT_EQ(vertex(scans, other, v), reflected(vertex(scans, s, mirror[v])))
            << scans.shapeNames[s] << " vertex " << v;
    }
    EXPECT_GE(pairs, 10);
  }
}

TEST(DemoStudy, HeadMarkersAndSkullStayRigidInEveryShape) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    const Scans& scans = *actor.scans;
    double headFrontY = 0.0;
    for (int h : actor.layout.headMarkers())
      if (actor.layout.markers[h].name == "HeadFront")
        headFrontY = scans.neutral(*actor.layout.markers[h].vertex, 1);
    ASSERT_GT(headFrontY, 90.0);
    for (int s = 0; s < static_cast<int>(scans.shapes.size()); ++s) {
      for (int h : actor.layout.headMarkers()) {
        const int v = *actor.layout.markers[h].vertex;
        EXPECT_LT((vertex(scans, s, v) - vertex(scans, -1, v)).norm(), 0.05)
            << actor.layout.markers[h].name << " in " << scans.shapeNames[s];
      }
      // The top and the back of the skull.
      for (int v = 0; v < scans.vertexCount(); ++v) {
        if (scans.neutral(v, 1) <= headFrontY - 5.0 && scans.neutral(v, 2) >= -20.0) continue;
        ASSERT_LT((vertex(scans, s, v) - vertex(scans, -1, v)).norm(), 0.05)
            << "vertex " << v << " in " << scans.shapeNames[s];
      }
    }
  }
}

TEST(DemoStudy, ShapesMoveTheFaceLikeARealFaceAndAreIndependentAtTheMarkers) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    const Scans& scans = *actor.scans;
    const std::vector<int> face = actor.layout.faceMarkers();
    const int shapeCount = static_cast<int>(scans.shapes.size());
    EXPECT_GE(shapeCount, 15);
    EXPECT_LE(shapeCount, 25);
    ASSERT_GE(scans.shapeIndex("jawOpen"), 0);
    Eigen::MatrixXd basis(3 * face.size(), shapeCount);
    for (int s = 0; s < shapeCount; ++s) {
      double largest = 0.0;
      for (std::size_t i = 0; i < face.size(); ++i) {
        const int v = *actor.layout.markers[face[i]].vertex;
        const Eigen::Vector3d d = vertex(scans, s, v) - vertex(scans, -1, v);
        basis.block(3 * static_cast<Eigen::Index>(i), s, 3, 1) = d;
        largest = std::max(largest, d.norm());
      }
      EXPECT_GE(largest, 2.0) << scans.shapeNames[s] << " must be visible on some marker";
      EXPECT_LE(largest, 40.0) << scans.shapeNames[s];
      if (scans.shapeNames[s] == "jawOpen") {
        EXPECT_GE(largest, 25.0);
      }
    }
    // Linearly independent with room to spare for 0.2 mm noise.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(basis);
    EXPECT_GT(svd.singularValues().minCoeff(), 2.0);
  }
}

TEST(DemoStudy, BasisFramesHoldEachShapeAtFullWeight) {
  for (std::size_t a = 0; a < sharedDemo().study.actors.size(); ++a) {
    const Actor& actor = sharedDemo().study.actors[a];
    SCOPED_TRACE(actor.name);
    const WeightTable& w = sharedDemo().truth[a].calibration.weights;
    const int shapeCount = static_cast<int>(actor.scans->shapeNames.size());
    ASSERT_EQ(w.shapeNames, actor.scans->shapeNames);
    ASSERT_EQ(w.values.rows(), actor.basisTake->frameCount());
    ASSERT_EQ(static_cast<int>(w.frames.size()), actor.basisTake->frameCount());
    EXPECT_EQ(actor.basisTake->frameCount(), 100 + 120 * shapeCount);
    ASSERT_EQ(static_cast<int>(actor.basis->shapeFrames.size()), shapeCount);
    // The neutral frame lies in the middle of an initial neutral second.
    EXPECT_EQ(actor.basis->neutralFrame, 50);
    for (int fr = 0; fr < 100; ++fr) EXPECT_EQ(w.values.row(fr).maxCoeff(), 0.0);
    for (int k = 0; k < shapeCount; ++k) {
      const auto& [name, frame] = actor.basis->shapeFrames[k];
      EXPECT_EQ(name, actor.scans->shapeNames[k]);
      EXPECT_EQ(frame, 100 + 120 * k + 60);
      for (int fr = frame - 3; fr <= frame + 3; ++fr)
        for (int s = 0; s < shapeCount; ++s)
          EXPECT_EQ(w.values(fr, s), s == k ? 1.0 : 0.0) << name << " frame " << fr;
    }
    EXPECT_GE(w.values.minCoeff(), 0.0);
    EXPECT_LE(w.values.maxCoeff(), 1.0);
    for (int fr = 0; fr < w.values.rows(); ++fr)
      EXPECT_LE((w.values.row(fr).array() > 0.0).count(), 1) << "one shape at a time";
  }
}

TEST(DemoStudy, PerformanceIsSparseSmoothAndPlaysEveryShape) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    const WeightTable& w = *actor.truth[0];
    ASSERT_EQ(w.shapeNames, actor.scans->shapeNames);
    ASSERT_EQ(w.values.rows(), actor.takes[0].frameCount());
    for (int fr = 0; fr < w.values.rows(); ++fr) ASSERT_EQ(w.frames[fr], fr);
    EXPECT_GE(w.values.minCoeff(), 0.0);
    EXPECT_LE(w.values.maxCoeff(), 1.0);
    double meanActive = 0.0;
    for (int fr = 0; fr < w.values.rows(); ++fr) {
      const auto active = (w.values.row(fr).array() > 1e-9).count();
      EXPECT_LE(active, 6) << "frame " << fr;
      meanActive += static_cast<double>(active) / w.values.rows();
      if (fr == 0) continue;
      // A syllable or a blink may change a weight by 0.85 within a tenth of a second.
      EXPECT_LT((w.values.row(fr) - w.values.row(fr - 1)).cwiseAbs().maxCoeff(), 0.15)
          << "frame " << fr;
    }
    EXPECT_GT(meanActive, 1.0);
    EXPECT_LT(meanActive, 4.0);
    for (int s = 0; s < w.values.cols(); ++s)
      EXPECT_GE(w.values.col(s).maxCoeff(), 0.3) << w.shapeNames[s] << " is played";
  }
  const auto& actors = sharedDemo().study.actors;
  EXPECT_FALSE(sameWeights(*actors[0].truth[0], *actors[1].truth[0]));
}

TEST(DemoStudy, HeadMovesSmoothlyWithinAFewDegreesAndMillimetres) {
  const auto& d = sharedDemo();
  std::set<std::tuple<double, double, double>> placements;
  for (std::size_t a = 0; a < d.study.actors.size(); ++a) {
    SCOPED_TRACE(d.study.actors[a].name);
    struct Limits {
      const DemoTakeTruth* truth;
      double maxDeg, maxMm;
    };
    for (const Limits& l :
         {Limits{&d.truth[a].calibration, 5.0, 8.0}, Limits{&d.truth[a].takes[0], 12.0, 25.0}}) {
      const auto& poses = l.truth->headPoses;
      ASSERT_EQ(static_cast<Eigen::Index>(poses.size()), l.truth->weights.values.rows());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : poses) mean += p.translationMm / static_cast<double>(poses.size());
      double largestTurn = 0.0;
      for (std::size_t fr = 0; fr < poses.size(); ++fr) {
        const auto& p = poses[fr];
        EXPECT_LT((p.rotation.transpose() * p.rotation - Eigen::Matrix3d::Identity()).norm(),
                  1e-12);
        EXPECT_NEAR(p.rotation.determinant(), 1.0, 1e-12);
        largestTurn = std::max(largestTurn, rotationAngleDeg(p.rotation));
        EXPECT_LT((p.translationMm - mean).norm(), l.maxMm);
        if (fr > 0) {
          EXPECT_LT(rotationAngleDeg(p.rotation * poses[fr - 1].rotation.transpose()), 0.5);
          EXPECT_LT((p.translationMm - poses[fr - 1].translationMm).norm(), 1.0);
        }
      }
      EXPECT_LT(largestTurn, l.maxDeg);
      EXPECT_GT(largestTurn, 1.0) << "the head does move";
      placements.insert({mean.x(), mean.y(), mean.z()});
      EXPECT_GT(mean.y(), 1000.0) << "the actor stands in a capture volume";
    }
  }
  EXPECT_EQ(placements.size(), 6u);
}

// Undoing the known head pose of a captured frame gives the morph of the scans with the
// true weights, up to the 0.2 mm noise.
TEST(DemoStudy, CaptureIsTheMorphWithTheTrueWeightsPlusNoise) {
  const auto& d = sharedDemo();
  for (std::size_t a = 0; a < d.study.actors.size(); ++a) {
    const Actor& actor = d.study.actors[a];
    SCOPED_TRACE(actor.name);
    const Scans& scans = *actor.scans;
    const Take& take = actor.takes[0];
    const DemoTakeTruth& truth = d.truth[a].takes[0];
    const std::vector<int> columns = layoutIndices(actor, take);

    const int fr = take.frameCount() / 2;
    const HeadPose& pose = truth.headPoses[fr];
    const Eigen::VectorXd w = truth.weights.values.row(fr).transpose();
    for (int c = 0; c < take.markerCount(); ++c) {
      if (!take.valid(fr, c)) continue;
      const int v = *actor.layout.markers[columns[c]].vertex;
      const Eigen::Vector3d inScan =
          pose.rotation.transpose() * (take.position(fr, c) - pose.translationMm);
      Eigen::Vector3d morph = vertex(scans, -1, v);
      for (int s = 0; s < w.size(); ++s)
        morph += w[s] * (vertex(scans, s, v) - vertex(scans, -1, v));
      EXPECT_LT((inScan - morph).cwiseAbs().maxCoeff(), 6 * kDemoNoiseSigmaMm)
          << take.markerNames[c];
    }

    for (const auto& [t, tt] :
         {std::pair{&take, &truth}, std::pair{&*actor.basisTake, &d.truth[a].calibration}}) {
      double sum = 0.0, sumSquares = 0.0, largest = 0.0;
      long n = 0;
      const std::vector<int> cols = layoutIndices(actor, *t);
      for (int f = 0; f < t->frameCount(); ++f) {
        const MarkerPositionsMm clean = demoMarkerPositionsMm(
            scans, actor.layout, tt->weights.values.row(f).transpose(), tt->headPoses[f]);
        for (int c = 0; c < t->markerCount(); ++c) {
          if (!t->valid(f, c)) continue;
          for (int k = 0; k < 3; ++k) {
            const double r = t->positionsMm(f, 3 * c + k) - clean(cols[c], k);
            sum += r;
            sumSquares += r * r;
            largest = std::max(largest, std::abs(r));
            ++n;
          }
        }
      }
      EXPECT_NEAR(std::sqrt(sumSquares / n), kDemoNoiseSigmaMm, 0.005) << t->source;
      EXPECT_NEAR(sum / n, 0.0, 0.002) << t->source;
      EXPECT_LT(largest, 6.5 * kDemoNoiseSigmaMm) << t->source;
    }
  }
}

TEST(DemoStudy, GapsAreShortOcclusionsOfFaceMarkersAwayFromTheBasisFrames) {
  for (const auto& actor : sharedDemo().study.actors) {
    SCOPED_TRACE(actor.name);
    for (const Take* take : {&actor.takes[0], &*actor.basisTake}) {
      SCOPED_TRACE(take->source);
      const std::vector<int> columns = layoutIndices(actor, *take);
      long invalid = 0, faceSamples = 0;
      for (int c = 0; c < take->markerCount(); ++c) {
        const bool head = actor.layout.markers[columns[c]].role == MarkerRole::Head;
        int run = 0;
        for (int fr = 0; fr <= take->frameCount(); ++fr) {
          const bool gap = fr < take->frameCount() && !take->valid(fr, c);
          if (fr < take->frameCount()) {
            for (int k = 0; k < 3; ++k)
              ASSERT_EQ(std::isnan(take->positionsMm(fr, 3 * c + k)), gap)
                  << "a gap takes all three coordinates";
            if (gap) {
              ASSERT_FALSE(head) << take->markerNames[c] << " frame " << fr;
            }
            if (!head) ++faceSamples;
          }
          if (gap) {
            ++run, ++invalid;
          } else if (run > 0) {
            EXPECT_GE(run, kDemoGapMinFrames) << take->markerNames[c];
            EXPECT_LE(run, kDemoGapMaxFrames) << take->markerNames[c];
            run = 0;
          }
        }
      }
      const double fraction = static_cast<double>(invalid) / faceSamples;
      EXPECT_GT(fraction, 0.008);
      EXPECT_LT(fraction, 0.015);
    }
    std::vector<int> basisFrames{actor.basis->neutralFrame};
    for (const auto& [shape, frame] : actor.basis->shapeFrames) basisFrames.push_back(frame);
    for (int frame : basisFrames)
      for (int fr = frame - 3; fr <= frame + 3; ++fr)
        for (int c = 0; c < actor.basisTake->markerCount(); ++c)
          ASSERT_TRUE(actor.basisTake->valid(fr, c)) << "frame " << fr;
  }
}

TEST(DemoStudy, TakesListMarkersInOtherOrdersThanTheLayout) {
  const auto& actors = sharedDemo().study.actors;
  std::vector<std::string> layoutOrder;
  for (const auto& m : actors[0].layout.markers) layoutOrder.push_back(m.name);
  EXPECT_EQ(actors[0].takes[0].markerNames, layoutOrder);
  int reordered = 0;
  for (const auto& actor : actors) {
    EXPECT_EQ(actor.takes[0].markerNames, actor.basisTake->markerNames);
    std::vector<std::string> names;
    for (const auto& m : actor.layout.markers) names.push_back(m.name);
    reordered += actor.takes[0].markerNames != names;
  }
  EXPECT_GE(reordered, 1) << "readers must match markers by name";
}

TEST(DemoStudy, MarkerPositionsRejectWhatTheyCannotPlace) {
  const Actor& actor = sharedDemo().study.actors[0];
  const Eigen::VectorXd tooFew = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(demoMarkerPositionsMm(*actor.scans, actor.layout, tooFew, HeadPose{}), InputError);
  Layout layout = actor.layout;
  layout.markers[0].vertex.reset();
  const Eigen::VectorXd none =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(actor.scans->shapes.size()));
  EXPECT_THROW(demoMarkerPositionsMm(*actor.scans, layout, none, HeadPose{}), InputError);
  // With no weights and no motion the markers sit on their neutral vertices.
  const MarkerPositionsMm p = demoMarkerPositionsMm(*actor.scans, actor.layout, none, HeadPose{});
  for (std::size_t m = 0; m < actor.layout.markers.size(); ++m)
    EXPECT_EQ(p.row(static_cast<Eigen::Index>(m)).transpose(),
              vertex(*actor.scans, -1, *actor.layout.markers[m].vertex));
}
