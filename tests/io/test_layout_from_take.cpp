// Layout proposals (core/layout_from_take): side tokens in names, and the mirror pairs the
// geometry finds in the shared captures (data/facial-sing/README.md, the virtual actors'
// layouts).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "core/capture/layout_from_take.h"
#include "io/c3d_reader.h"
#include "io/layout_io.h"
#include "test_data.h"

using namespace markerlab;

namespace {

using Roles = std::map<std::string, std::pair<MarkerRole, std::string>>;

Roles rolesAndMirrors(const Layout& layout) {
  Roles out;
  for (const LayoutMarker& m : layout.markers) out[m.name] = {m.role, m.mirror};
  return out;
}

std::vector<std::string> headNames(const Layout& layout) {
  std::vector<std::string> out;
  for (int i : layout.headMarkers()) out.push_back(layout.markers[i].name);
  return out;
}

// A symmetric face about x = 0 (+ some offset and noise-free), one frame.
Take face(const std::vector<std::pair<std::string, Eigen::Vector3d>>& markers) {
  Take t;
  t.source = "synthetic";
  t.rateHz = 100;
  t.positionsMm.resize(2, 3 * static_cast<int>(markers.size()));
  for (std::size_t m = 0; m < markers.size(); ++m) {
    t.markerNames.push_back(markers[m].first);
    for (int f = 0; f < 2; ++f)
      t.positionsMm.block<1, 3>(f, 3 * static_cast<int>(m)) = markers[m].second.transpose();
  }
  return t;
}

}  // namespace

TEST(MirrorNames, SideTokensInEveryCommonStyle) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"Brow_L", "Brow_R"},     {"brow_r", "brow_l"},       {"L_Brow", "R_Brow"},
      {"r_brow", "l_brow"},     {"LeftBrow", "RightBrow"},  {"brow_right", "brow_left"},
      {"LEFT_EYE", "RIGHT_EYE"}, {"LBrow", "RBrow"},        {"BrowL", "BrowR"},
      {"Brow-L", "Brow-R"},     {"cheek.l", "cheek.r"},     {"RS", "LS"},
      {"Lip3L", "Lip3R"},       {"MouthCorner_Left", "MouthCorner_Right"}};
  for (const auto& [name, partner] : cases) {
    const auto c = mirrorNameCandidates(name);
    EXPECT_NE(std::find(c.begin(), c.end(), partner), c.end()) << name;
  }
  for (const char* none : {"Chin", "NoseTip", "EAR", "Lip", "section10-1", "root-3", "R", "Jaw"})
    EXPECT_TRUE(mirrorNameCandidates(none).empty()) << none;
}

TEST(LayoutFromTake, FacialSingPairsFromGeometryAloneMatchTheReadme) {
  MARKERLAB_REQUIRE_DATA(data);
  const Take take = readC3d(data / "facial-sing" / "Facial-Sing.c3d");
  const Layout expected = readLayout(data / "facial-sing" / "facial-sing.layout.json");
  LayoutProposalOptions options;
  options.headMarkers = {"root-1", "root-2", "root-3", "root-4", "root-5", "root-6"};
  const LayoutProposal p = proposeLayout(take, options);
  // The README's table: 3 head pairs, 13 face pairs, 5 midline markers; Unlabeled1 left out.
  EXPECT_EQ(rolesAndMirrors(p.layout), rolesAndMirrors(expected));
  EXPECT_EQ(p.pairsFromNames, 0);
  EXPECT_EQ(p.pairsFromGeometry, 16);
  EXPECT_EQ(p.midline, (std::vector<std::string>{"section7-1", "section7-2", "section10-2",
                                                 "section13-2", "section14-2"}));
  EXPECT_TRUE(p.unpaired.empty());
  ASSERT_EQ(p.leftOut.size(), 1u);
  EXPECT_EQ(p.leftOut[0].name, "Unlabeled1");
  EXPECT_EQ(p.leftOut[0].note, "valid in only 35 of 3000 frames");
  // Normal (1.000, 0.025, -0.012) in the README: essentially x.
  EXPECT_GT(p.planeNormal.x(), 0.999);
  EXPECT_NEAR(p.planeNormal.y(), 0.025, 0.01);
  EXPECT_NEAR(p.planeNormal.z(), -0.012, 0.015);
  // Mirror errors of the README's pairs are 1.9..32.5 mm: mean (2 * sum / 2) about 5.7 mm.
  EXPECT_GT(p.meanMirrorErrorMm, 3.0);
  EXPECT_LT(p.meanMirrorErrorMm, 8.0);
}

TEST(LayoutFromTake, VirtualActorPairsFromNamesMatchItsLayout) {
  MARKERLAB_REQUIRE_DATA(data);
  for (const char* actor : {"A", "B", "C"}) {
    const auto folder = data / "virtual-actors" / actor;
    const Layout expected = readLayout(folder / "markers.layout.json");
    LayoutProposalOptions options;
    options.headMarkers = headNames(expected);
    const LayoutProposal p = proposeLayout(readC3d(folder / "performance.c3d"), options);
    EXPECT_EQ(rolesAndMirrors(p.layout), rolesAndMirrors(expected)) << actor;
    EXPECT_EQ(p.pairsFromGeometry, 0) << actor;
    EXPECT_TRUE(p.unpaired.empty()) << actor;
    EXPECT_TRUE(p.leftOut.empty()) << actor;
  }
}

TEST(LayoutFromTake, NamesTheGeometryContradictsStayUnpairedWithTheReason) {
  const Take t = face({{"Brow_L", {30, 0, 50}},
                       {"Brow_R", {-30, 0, 50}},
                       {"Cheek_L", {40, 0, 0}},
                       {"Cheek_R", {-40, 0, 0}},
                       {"Mouth_L", {20, 0, -40}},
                       {"Mouth_R", {-5, 40, -60}},  // far from the mirror image of Mouth_L
                       {"Lid_L", {25, 0, 30}},      // no Lid_R
                       {"Chin", {0, 0, -60}},
                       {"Nose", {0.5, 5, 10}}});
  const LayoutProposal p = proposeLayout(t, {});
  EXPECT_EQ(p.pairsFromNames, 2);
  EXPECT_EQ(p.midline, (std::vector<std::string>{"Chin", "Nose"}));
  ASSERT_EQ(p.unpaired.size(), 3u);
  EXPECT_EQ(p.unpaired[0].name, "Mouth_L");
  EXPECT_EQ(p.unpaired[0].note,
            "pairs by name with 'Mouth_R', but the geometry disagrees: its mirror image is 47.2 "
            "mm from 'Mouth_R' and 28.3 mm from 'Chin'");
  EXPECT_EQ(p.unpaired[1].name, "Mouth_R");
  EXPECT_EQ(p.unpaired[2].name, "Lid_L");
  EXPECT_EQ(p.unpaired[2].note, "its name has a side but the take has no 'Lid_R'");
  EXPECT_NEAR(std::abs(p.planeNormal.x()), 1.0, 1e-9);
  EXPECT_NEAR(p.planeOffset, 0.0, 1e-9);
}

TEST(LayoutFromTake, HeadMarkersMustExistAndBeAtLeastThree) {
  const Take t = face({{"A", {1, 0, 0}}, {"B", {-1, 0, 0}}, {"C", {0, 1, 0}}});
  LayoutProposalOptions options;
  options.headMarkers = {"A", "Z", "B"};
  try {
    proposeLayout(t, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "head marker 'Z' is not in the take synthetic");
  }
  options.headMarkers = {"A", "B"};
  try {
    proposeLayout(t, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--head names 2 markers; removing head motion needs at least 3");
  }
}
