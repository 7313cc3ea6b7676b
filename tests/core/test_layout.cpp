#include <gtest/gtest.h>

#include "core/util/error.h"
#include "core/capture/layout.h"

using namespace markerlab;

static Layout smallLayout() {
  Layout l;
  l.markers = {{"H1", MarkerRole::Head, "", {}},  {"H2", MarkerRole::Head, "", {}},
               {"H3", MarkerRole::Head, "", {}},  {"Brow_L", MarkerRole::Face, "Brow_R", 4},
               {"Nose", MarkerRole::Face, "", 7}, {"Brow_R", MarkerRole::Face, "Brow_L", 5}};
  return l;
}

TEST(Layout, GroupsPairsAndMidlineMarkers) {
  const Layout l = smallLayout();
  EXPECT_NO_THROW(l.validate());
  EXPECT_EQ(l.headMarkers(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(l.faceMarkers(), (std::vector<int>{3, 4, 5}));
  const auto groups = l.faceGroups();
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].markers, (std::vector<int>{3, 5}));
  EXPECT_EQ(groups[1].markers, (std::vector<int>{4}));
}

TEST(Layout, RejectsNonReciprocalMirrorNamingBoth) {
  Layout l = smallLayout();
  l.markers[5].mirror = "Nose";
  try {
    l.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'Brow_L' names 'Brow_R'"), std::string::npos) << e.what();
  }
}

TEST(Layout, RejectsDuplicateNamesAndUnknownMirrors) {
  Layout l = smallLayout();
  l.markers[4].name = "H1";
  EXPECT_THROW(l.validate(), InputError);
  l = smallLayout();
  l.markers[3].mirror = "Brow_X";
  EXPECT_THROW(l.validate(), InputError);
  l = smallLayout();
  l.markers[5].role = MarkerRole::Head;
  EXPECT_THROW(l.validate(), InputError);
}
