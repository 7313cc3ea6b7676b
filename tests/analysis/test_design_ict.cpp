// Issue 13's targets on the ICT scans of the shared data, with one shared design: 36 markers
// chosen on actor A's performance truth, judged on A's calibration truth (which the choice
// never saw) against the best 36-marker subset of A's hand-placed 66-marker layout chosen by
// the same search under the same simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/design/layout_design.h"
#include "io/design_io.h"
#include "io/study_io.h"
#include "test_data.h"

using namespace markerlab;

namespace {

struct IctDesign {
  Study study;
  Eigen::MatrixXd performance, calibration;
  LayoutDesign designed;  // on the scan's candidates
  LayoutDesign hand;      // the best subset of A's hand-placed layout
  DesignOptions options;
};

const Study& virtualStudy(const std::filesystem::path& data) {
  static const Study study = readStudy(data / "virtual-actors" / "virtual.study.json");
  return study;
}

const IctDesign& ictDesign(const std::filesystem::path& data) {
  static const IctDesign design = [&] {
    IctDesign d;
    const std::filesystem::path actors = data / "virtual-actors";
    d.study = virtualStudy(data);
    const Actor& a = d.study.actors.front();
    d.performance = readWeightsForShapes(actors / "A" / "performance.weights.csv", a.scans->shapeNames);
    d.calibration = readWeightsForShapes(actors / "A" / "calibration.weights.csv", a.scans->shapeNames);
    d.options.maxFaceMarkers = 36;
    d.options.everyCount = true;
    DesignInput input;
    input.scans = &*a.scans;
    input.actorLayout = &a.layout;
    input.weights = d.performance;
    input.heldOutWeights = d.calibration;
    d.designed = designLayout(input, d.options);
    input.candidatesFrom = &a.layout;
    d.hand = designLayout(input, d.options);
    return d;
  }();
  return design;
}

std::vector<const DesignedMarker*> faceMarkers(const LayoutDesign& d) {
  std::vector<const DesignedMarker*> out;
  for (const DesignedMarker& m : d.markers)
    if (m.role == MarkerRole::Face) out.push_back(&m);
  return out;
}

}  // namespace

static void mirrorPairsAreSymmetricWithin1Mm(const IctDesign& d) {
  SCOPED_TRACE("MirrorPairsAreSymmetricWithin1Mm");
  // The data's README: the neutral is symmetric about x = 0 to 0.05 mm, an independent plane.
  int pairs = 0;
  for (const DesignedMarker* m : faceMarkers(d.designed)) {
    const Eigen::Vector3d mirrored(-m->positionMm.x(), m->positionMm.y(), m->positionMm.z());
    if (m->mirror.empty()) {
      EXPECT_LT(std::abs(m->positionMm.x()), 1.0) << m->name << " is a midline marker";
      continue;
    }
    for (const DesignedMarker& o : d.designed.markers)
      if (o.name == m->mirror) {
        EXPECT_LT((o.positionMm - mirrored).norm(), 1.0) << m->name << " / " << o.name;
        EXPECT_EQ(o.mirror, m->name);
        ++pairs;
      }
  }
  EXPECT_GT(pairs, 20);
}

static void faceMarkersKeepTheSpacingAndSitOnMovingVisibleSkin(const IctDesign& d) {
  SCOPED_TRACE("FaceMarkersKeepTheSpacingAndSitOnMovingVisibleSkin");
  const Scans& scans = *d.study.actors.front().scans;
  const auto face = faceMarkers(d.designed);
  ASSERT_EQ(face.size(), 36u);
  for (std::size_t i = 0; i < face.size(); ++i)
    for (std::size_t j = i + 1; j < face.size(); ++j)
      EXPECT_GE((face[i]->positionMm - face[j]->positionMm).norm(),
                d.options.candidates.minSpacingMm)
          << face[i]->name << " and " << face[j]->name;
  for (const DesignedMarker* m : face) {
    ASSERT_TRUE(m->vertex);
    const int v = *m->vertex;
    double motion = 0;  // computed here from the scans, not taken from the design
    for (const VertexMatrix& s : scans.shapes)
      motion = std::max(motion, (s.row(v) - scans.neutral.row(v)).norm());
    EXPECT_GT(motion, d.options.candidates.minMotionMm) << m->name << " is rigid";
    EXPECT_EQ(d.designed.candidates.exclusion[v], SiteExclusion::None) << m->name;
    EXPECT_EQ(m->positionMm, scans.neutral.row(v).transpose()) << m->name;
    EXPECT_FALSE(m->landmark.text.empty()) << m->name;
  }
}

static void actorsHeadMarkersAreKeptAndProposedHeadSitesAreRigidAndSpread(const IctDesign& d) {
  SCOPED_TRACE("ActorsHeadMarkersAreKeptAndProposedHeadSitesAreRigidAndSpread");
  const Scans& scans = *d.study.actors.front().scans;
  int head = 0;
  for (const DesignedMarker& m : d.designed.markers)
    if (m.role == MarkerRole::Head) {
      ++head;
      EXPECT_TRUE(m.kept) << m.name;
    }
  EXPECT_EQ(head, 6);  // A's layout has 6 head markers
  const std::vector<int>& sites = d.designed.candidates.headVertices;
  ASSERT_GE(sites.size(), 4u);
  for (int v : sites)
    for (const VertexMatrix& s : scans.shapes)
      EXPECT_LT((s.row(v) - scans.neutral.row(v)).norm(), 0.35) << "head site " << v;
  for (std::size_t i = 0; i < sites.size(); ++i)
    for (std::size_t j = i + 1; j < sites.size(); ++j)
      EXPECT_GT((scans.neutral.row(sites[i]) - scans.neutral.row(sites[j])).norm(), 50.0);
}

static void designedLayoutRecoversUnseenWeightsNoWorseThanTheBestHandPlacedSubset(const IctDesign& d) {
  SCOPED_TRACE("DesignedLayoutRecoversUnseenWeightsNoWorseThanTheBestHandPlacedSubset");
  const Scans& scans = *d.study.actors.front().scans;
  ASSERT_EQ(d.hand.faceVertices().size(), 36u);
  // The same simulation for both: calibration truth, 0.2 mm noise, one noise seed.
  const double designed = simulatedMse(scans, d.designed.faceVertices(), d.calibration, 0.2, 99,
                                       SolverMode::Bounded);
  const double hand =
      simulatedMse(scans, d.hand.faceVertices(), d.calibration, 0.2, 99, SolverMode::Bounded);
  std::cout << "calibration weight RMSE: designed 36 " << std::sqrt(designed)
            << ", best 36 of the hand-placed 66 " << std::sqrt(hand) << "\n";
  EXPECT_LE(std::sqrt(designed), std::sqrt(hand));
}

static void reportedErrorsMatchAResimulationWithAnotherNoiseSeed(const IctDesign& d) {
  SCOPED_TRACE("ReportedErrorsMatchAResimulationWithAnotherNoiseSeed");
  const Scans& scans = *d.study.actors.front().scans;
  const std::vector<int> v = d.designed.faceVertices();
  const double heldOut = simulatedMse(scans, v, d.calibration, 0.2, 12345, SolverMode::Bounded);
  const double inSample = simulatedMse(scans, v, d.performance, 0.2, 12345, SolverMode::Bounded);
  std::cout << "held out: reported " << d.designed.mseHeldout << ", re-simulated " << heldOut
            << "; in sample: reported " << d.designed.mse << ", re-simulated " << inSample << "\n";
  EXPECT_NEAR(d.designed.mseHeldout / heldOut, 1.0, 0.10);
  EXPECT_NEAR(d.designed.mse / inSample, 1.0, 0.10);
}

// The built-in mix, few markers, few restarts: seconds, not the full size.
static DesignOptions smallDesign(int markers) {
  DesignOptions small;
  small.maxFaceMarkers = markers;
  small.builtinCombinations = 100;
  small.screenFrames = 60;
  small.pfaRestarts = 100;
  return small;
}

TEST(DesignIct, SameSeedSameDesignForAnyThreadCount) {
  MARKERLAB_REQUIRE_DATA(data);
  const Actor& a = virtualStudy(data).actors.front();
  DesignOptions small = smallDesign(10);
  DesignInput input;
  input.scans = &*a.scans;
  input.actorLayout = &a.layout;
  small.threads = 1;
  const LayoutDesign one = designLayout(input, small);
  small.threads = 2;
  const LayoutDesign two = designLayout(input, small);
  EXPECT_EQ(one.faceVertices(), two.faceVertices());
  EXPECT_EQ(one.mse, two.mse);
  EXPECT_EQ(one.mseHeldout, two.mseHeldout);
  ASSERT_EQ(one.selectors.size(), 2u);
  EXPECT_EQ(one.selectors[1].set.vertices, two.selectors[1].set.vertices);  // PFA's
  EXPECT_EQ(designedLayoutJson(one), designedLayoutJson(two));
}

TEST(DesignIct, SelectorAskedForMakesTheLayoutWhateverItsError) {
  MARKERLAB_REQUIRE_DATA(data);
  const Actor& a = virtualStudy(data).actors.front();
  DesignOptions small = smallDesign(12);
  small.randomDraws = 0;
  small.selector = DesignSelector::Pfa;
  DesignInput input;
  input.scans = &*a.scans;
  input.actorLayout = &a.layout;
  const LayoutDesign d = designLayout(input, small);
  EXPECT_EQ(d.selector, "pfa");
  EXPECT_TRUE(d.selectorAsked);
  ASSERT_EQ(d.selectors.size(), 2u);
  EXPECT_EQ(d.mseHeldout, d.selectors[1].set.mseHeldout);
  std::vector<int> face = d.faceVertices(), pfa = d.selectors[1].set.vertices;
  std::sort(face.begin(), face.end());
  std::sort(pfa.begin(), pfa.end());
  EXPECT_EQ(face, pfa);
  const std::string report = designReportJson(d, {});
  EXPECT_NE(report.find("\"asked (--selector)\""), std::string::npos);
}

TEST(DesignIct, KeepExtendsALayoutByTheBestMarkersAroundIt) {
  MARKERLAB_REQUIRE_DATA(data);
  const Actor& a = virtualStudy(data).actors.front();
  Layout keep;  // A's head markers and four of its hand-placed face pairs
  for (const LayoutMarker& m : a.layout.markers)
    if (m.role == MarkerRole::Head || m.name.starts_with("EyelidUpper") ||
        m.name.starts_with("MouthCorner") || m.name.starts_with("BrowMid") ||
        m.name.starts_with("JawMid"))
      keep.markers.push_back(m);
  DesignOptions small = smallDesign(16);
  small.randomDraws = 0;
  DesignInput input;
  input.scans = &*a.scans;
  input.keep = &keep;
  const LayoutDesign extended = designLayout(input, small);
  const auto face = faceMarkers(extended);
  ASSERT_EQ(face.size(), 16u);
  int kept = 0;
  for (const DesignedMarker* m : face) {
    if (m->kept) {
      ++kept;
      EXPECT_NE(keep.indexOf(m->name), -1) << m->name;
      continue;
    }
    for (const DesignedMarker* o : face) {
      if (o == m) continue;
      EXPECT_GE((m->positionMm - o->positionMm).norm(), small.candidates.minSpacingMm)
          << m->name << " and " << o->name;
    }
  }
  EXPECT_EQ(kept, 8);
  int head = 0;
  for (const DesignedMarker& m : extended.markers) head += m.role == MarkerRole::Head && m.kept;
  EXPECT_EQ(head, 6);
  EXPECT_NO_THROW(toLayout(extended).validate());
}

static const SelectorDesign& selectorOf(const LayoutDesign& d, const std::string& name) {
  for (const SelectorDesign& s : d.selectors)
    if (s.selector == name) return s;
  throw std::runtime_error("no selector " + name);
}

static void pfasSetKeepsPairsAndSpacingAndItsErrorsAreItsSitesOwn(const IctDesign& d) {
  SCOPED_TRACE("PfasSetKeepsPairsAndSpacingAndItsErrorsAreItsSitesOwn");
  const Scans& scans = *d.study.actors.front().scans;
  ASSERT_EQ(d.designed.selectors.size(), 2u);
  const SelectorDesign& pfa = selectorOf(d.designed, "pfa");
  const std::vector<int>& v = pfa.set.vertices;
  ASSERT_GE(v.size(), 20u);
  ASSERT_LE(v.size(), 36u);
  EXPECT_GT(pfa.k, 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(d.designed.candidates.exclusion[v[i]], SiteExclusion::None) << v[i];
    for (std::size_t j = i + 1; j < v.size(); ++j)
      EXPECT_GE((scans.neutral.row(v[i]) - scans.neutral.row(v[j])).norm(),
                d.options.candidates.minSpacingMm);
  }
  // Pairs together: every off-midline site's mirror image (x -> -x, the data's plane) is
  // another site of the set, within 1 mm.
  for (int a : v) {
    const Eigen::RowVector3d p = scans.neutral.row(a);
    if (std::abs(p.x()) < 1.0) continue;
    double nearest = 1e9;
    for (int b : v) nearest = std::min(nearest, (scans.neutral.row(b) - Eigen::RowVector3d(-p.x(), p.y(), p.z())).norm());
    EXPECT_LT(nearest, 1.0) << "vertex " << a << " has no partner in PFA's set";
  }
  // The reported held-out error is a simulation of these sites on the calibration truth with
  // the held-out noise; the in-sample one agrees with a re-simulation with another seed.
  const double heldOut = simulatedMse(scans, v, d.calibration, 0.2,
                                      heldOutNoiseSeed(d.options.seed), SolverMode::Bounded);
  EXPECT_DOUBLE_EQ(pfa.set.mseHeldout, heldOut);
  const double inSample = simulatedMse(scans, v, d.performance, 0.2, 777, SolverMode::Bounded);
  EXPECT_NEAR(pfa.set.mse / inSample, 1.0, 0.10);
  // Its markers are the layout's form of the same sites.
  std::vector<int> face;
  for (const DesignedMarker& m : pfa.set.markers)
    if (m.role == MarkerRole::Face) face.push_back(*m.vertex);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  std::sort(face.begin(), face.end());
  EXPECT_EQ(face, sorted);
  // The default keeps the lower held-out error, and says which.
  const SelectorDesign& greedy = selectorOf(d.designed, "greedy");
  std::cout << "PFA: " << v.size() << " markers (k = " << pfa.k << ", q = " << pfa.q
            << "), weight RMSE " << std::sqrt(pfa.set.mse) << " in sample, "
            << std::sqrt(pfa.set.mseHeldout) << " held out; greedy "
            << greedy.set.vertices.size() << ": " << std::sqrt(greedy.set.mse) << ", "
            << std::sqrt(greedy.set.mseHeldout) << "\n";
  const SelectorDesign& better =
      pfa.set.mseHeldout < greedy.set.mseHeldout ? pfa : greedy;
  EXPECT_EQ(d.designed.selector, better.selector);
  EXPECT_FALSE(d.designed.selectorAsked);
  EXPECT_EQ(d.designed.mseHeldout, better.set.mseHeldout);
}

static void greedysSequenceHoldsEveryCountEachJudgedAsTheChoice(const IctDesign& d) {
  SCOPED_TRACE("GreedysSequenceHoldsEveryCountEachJudgedAsTheChoice");
  const Scans& scans = *d.study.actors.front().scans;
  const std::vector<DesignedSet>& sequence = d.designed.greedySequence;
  ASSERT_GE(sequence.size(), 10u);
  const SelectorDesign& greedy = selectorOf(d.designed, "greedy");
  EXPECT_EQ(sequence.back().vertices, greedy.set.vertices);
  EXPECT_EQ(sequence.back().mseHeldout, greedy.set.mseHeldout);
  for (std::size_t c = 1; c < sequence.size(); ++c)
    EXPECT_GT(sequence[c].vertices.size(), sequence[c - 1].vertices.size()) << c;
  for (std::size_t c : {std::size_t{2}, sequence.size() / 2}) {
    EXPECT_DOUBLE_EQ(sequence[c].mseHeldout,
                     simulatedMse(scans, sequence[c].vertices, d.calibration, 0.2,
                                  heldOutNoiseSeed(d.options.seed), SolverMode::Bounded));
    int face = 0;
    for (const DesignedMarker& m : sequence[c].markers) face += m.role == MarkerRole::Face;
    EXPECT_EQ(face, static_cast<int>(sequence[c].vertices.size()));
  }
}

static void theDesignBeatsRandomPairedLayoutsOfItsSize(const IctDesign& d) {
  SCOPED_TRACE("TheDesignBeatsRandomPairedLayoutsOfItsSize");
  EXPECT_EQ(d.designed.randomDraws, 100);
  EXPECT_EQ(d.designed.randomPercentile, 0.0);  // none of 100 random layouts does better
}

// One test for everything judged on the shared design: each test is its own process under
// ctest, and the design takes a quarter of a minute.
TEST(DesignIct, ActorAsLayoutOnTheIctScans) {
  MARKERLAB_REQUIRE_DATA(data);
  mirrorPairsAreSymmetricWithin1Mm(ictDesign(data));
  faceMarkersKeepTheSpacingAndSitOnMovingVisibleSkin(ictDesign(data));
  actorsHeadMarkersAreKeptAndProposedHeadSitesAreRigidAndSpread(ictDesign(data));
  designedLayoutRecoversUnseenWeightsNoWorseThanTheBestHandPlacedSubset(ictDesign(data));
  reportedErrorsMatchAResimulationWithAnotherNoiseSeed(ictDesign(data));
  theDesignBeatsRandomPairedLayoutsOfItsSize(ictDesign(data));
  pfasSetKeepsPairsAndSpacingAndItsErrorsAreItsSitesOwn(ictDesign(data));
  greedysSequenceHoldsEveryCountEachJudgedAsTheChoice(ictDesign(data));
}
