#include "demo/detail/demo_layout.h"

#include <string>
#include <vector>

namespace markerlab::demo {
namespace {

// Marker spots on the reference head (mm, x >= 0), after the layout of the virtual actors.
struct MarkerSpot {
  const char* name;  // without the side suffix for a pair
  double x, y;       // x = 0: a midline marker
};

const MarkerSpot kFaceSpots[] = {
    {"ForeheadCenter", 0, 90},  {"Glabella", 0, 55},          {"NoseBridge", 0, 33},
    {"NoseTip", 0, 4},          {"Philtrum", 0, -18},         {"UpperLipCenter", 0, -26},
    {"LowerLipCenter", 0, -41}, {"ChinCrease", 0, -53},       {"Chin", 0, -65},
    {"ChinBottom", 0, -80},     {"ForeheadInner", 17, 85},    {"ForeheadOuter", 43, 79},
    {"BrowInner", 15, 62},      {"BrowMid", 31, 65},          {"BrowOuter", 48, 63},
    {"EyelidUpper", 33, 42},    {"EyelidLower", 32, 26},      {"EyeInner", 12, 32},
    {"EyeOuter", 54, 34},       {"CheekInner", 23, 12},       {"CheekBone", 51, 16},
    {"CheekMid", 40, -1},       {"CheekOuter", 66, -5},       {"CheekLower", 44, -27},
    {"NoseSide", 10, 16},       {"NoseWing", 15, -5},         {"NasolabialUpper", 22, -14},
    {"NasolabialMid", 29, -25}, {"NasolabialLower", 35, -39}, {"MouthCorner", 26, -35},
    {"UpperLip", 13.5, -27},    {"LowerLip", 12.5, -43},      {"Dimple", 36, -48},
    {"ChinSide", 22, -59},      {"JawFront", 36, -62},        {"JawMid", 52, -49},
};

// Head markers on the skull, which no shape reaches: by column (0 = face, 40 = back; 20 is
// the actor's left side) and height on the reference head.
struct SkullSpot {
  const char* name;
  int column;
  double y;
};
const SkullSpot kSkullSpots[] = {
    {"HeadFront", 0, 122},  // at the hairline
    {"HeadTop", kColumns / 2, 138},
    {"Temple", 22, 80},  // above and slightly behind the ear
    {"BehindEar", 27, 0},
};

// Re-attaching markers in a new session never hits the same spot: each marker moves to a
// neighbouring vertex (or stays), pairs stay mirrored and midline markers on the midline.
int nudged(int vertex, Random& rng, const std::vector<bool>& used) {
  const bool midline = onMidline(vertex);
  const int choices = midline ? 3 : 5;  // stay, ring -1/+1, column -1/+1
  const int first = static_cast<int>(rng.below(choices));
  for (int i = 0; i < choices; ++i) {
    const int choice = (first + i) % choices;
    int ring = ringOf(vertex), column = columnOf(vertex);
    if (choice == 1) ring -= 1;
    if (choice == 2) ring += 1;
    if (choice == 3) column -= 1;
    if (choice == 4) column += 1;
    if (ring < 0 || ring >= kRings) continue;
    if (!midline && (column < 1 || column >= kColumns / 2)) continue;
    const int v = vertexAt(ring, column);
    if (!used[v]) return v;
  }
  return vertex;  // not reached: the markers are twice the mesh spacing apart or more
}

}  // namespace

Layout makeLayout(const VertexMatrix& neutral, const FaceProportions& f, Random& rng) {
  Layout layout;
  std::vector<bool> used(kVertexCount, false);
  auto place = [&](const std::string& name, MarkerRole role, int vertex, bool pair) {
    const int v = nudged(vertex, rng, used);
    if (!pair) {
      used[v] = true;
      layout.markers.push_back({name, role, "", v});
      return;
    }
    used[v] = used[mirrorVertex(v)] = true;
    layout.markers.push_back({name + "_L", role, name + "_R", v});
    layout.markers.push_back({name + "_R", role, name + "_L", mirrorVertex(v)});
  };
  for (const auto& spot : kSkullSpots)
    place(spot.name, MarkerRole::Head, columnVertexNear(neutral, f, spot.column, spot.y),
          spot.column % (kColumns / 2) != 0);
  for (const auto& spot : kFaceSpots)
    place(spot.name, MarkerRole::Face, frontVertexNear(neutral, f, spot.x, spot.y), spot.x != 0);
  return layout;
}

}  // namespace markerlab::demo
