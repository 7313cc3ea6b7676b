#include "demo/demo_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "core/util/error.h"
#include "core/util/random.h"

namespace markerlab {
namespace {

// The head is a deformed UV sphere around the Y axis. An even column count puts column 0 (the
// face) and column kColumns / 2 (the back of the head) on the midline, and column j mirrors
// column kColumns - j, so every vertex has an exact mirror vertex.
constexpr int kColumns = 80;
constexpr int kRings = 60;  // between the two poles
constexpr int kVertexCount = 2 + kRings * kColumns;

// The calibration take: the actor holds the neutral face for a second, then each shape in
// turn, as in the virtual actors of the shared data.
constexpr int kNeutralFrames = 100;
constexpr int kRampFrames = 30;
constexpr int kHoldFrames = 60;
constexpr int kFramesPerShape = 2 * kRampFrames + kHoldFrames;
constexpr int kNeutralBasisFrame = kNeutralFrames / 2;

int shapeSectionStart(int shape) {
  return kNeutralFrames + kFramesPerShape * shape;
}
int shapeBasisFrame(int shape) {
  return shapeSectionStart(shape) + kRampFrames + kHoldFrames / 2;
}

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Compact support instead of a Gaussian: exactly zero beyond the radius, so that whatever a
// shape does not reach (the skull, where the head markers sit) stays rigid to the last bit.
double falloff(double distanceSquared, double radius) {
  const double q = 1.0 - distanceSquared / (radius * radius);
  return q > 0.0 ? q * q * q : 0.0;
}

double bump(double a, double b) {
  return falloff(a * a + b * b, 1.0);
}

int vertexAt(int ring, int column) {
  return 1 + ring * kColumns + ((column % kColumns) + kColumns) % kColumns;
}
int ringOf(int vertex) {
  return (vertex - 1) / kColumns;
}
int columnOf(int vertex) {
  return (vertex - 1) % kColumns;
}
bool isPole(int vertex) {
  return vertex == 0 || vertex == kVertexCount - 1;
}

int mirrorVertex(int vertex) {
  if (isPole(vertex)) return vertex;
  return vertexAt(ringOf(vertex), kColumns - columnOf(vertex));
}

// Which vertices carry the left half: columns 1 .. kColumns/2 - 1 have x > 0 (+X is the
// actor's left); the two midline columns and the poles have x = 0.
bool onLeftHalf(int vertex) {
  if (isPole(vertex)) return false;
  const int c = columnOf(vertex);
  return c > 0 && c < kColumns / 2;
}
bool onMidline(int vertex) {
  if (isPole(vertex)) return true;
  const int c = columnOf(vertex);
  return c == 0 || c == kColumns / 2;
}

Eigen::Vector3d reflected(const Eigen::Vector3d& p) {
  return {-p.x(), p.y(), p.z()};
}

// Formulas are symmetric only up to rounding; copying the left half makes the mirror exact.
void makeSymmetric(VertexMatrix& field) {
  for (int v = 0; v < kVertexCount; ++v) {
    if (onMidline(v)) field(v, 0) = 0.0;
    if (!onLeftHalf(v)) continue;
    field.row(mirrorVertex(v)) = reflected(field.row(v).transpose()).transpose();
  }
}

VertexMatrix mirroredField(const VertexMatrix& field) {
  VertexMatrix out(field.rows(), 3);
  for (int v = 0; v < kVertexCount; ++v)
    out.row(v) = reflected(field.row(mirrorVertex(v)).transpose()).transpose();
  return out;
}

struct FaceProportions {
  double widthScale;      // 1: a head 150 mm wide
  double heightScale;     // 1: 225 mm from the crown to under the chin
  double jawTaper;        // how much narrower the jaw is than the skull
  double noseMm;          // how far the nose tip stands out of the face
  double chinMm;          // how far the chin stands out
  double expressiveness;  // scales every expression
};

struct ActorRecipe {
  const char* name;
  FaceProportions face;
  Eigen::Vector3d placementMm;  // where in the capture volume the head is at rest
  int performanceFrames;
  enum class ColumnOrder { Layout, Alphabetical, Shuffled } columnOrder;
};

// The three actors differ in face and performance; Ben's and Cleo's takes list the markers in
// another order than their layout, as real exports do, so that readers must match by name.
const ActorRecipe kActors[] = {
    {"Ada",
     {1.00, 1.00, 0.22, 22.0, 8.0, 1.00},
     {50.0, 1500.0, 200.0},
     1200,
     ActorRecipe::ColumnOrder::Layout},
    {"Ben",
     {1.05, 1.04, 0.12, 26.0, 11.0, 1.10},
     {-90.0, 1460.0, 320.0},
     1300,
     ActorRecipe::ColumnOrder::Alphabetical},
    {"Cleo",
     {0.96, 0.97, 0.28, 19.0, 6.0, 1.05},
     {130.0, 1590.0, 80.0},
     1400,
     ActorRecipe::ColumnOrder::Shuffled},
};

// Independent random streams, so that changing one part of the demo leaves the others alone.
enum class Stream : std::uint64_t {
  Markers = 1,
  CalibrationMotion,
  CalibrationNoise,
  CalibrationGaps,
  PerformanceWeights,
  PerformanceMotion,
  PerformanceNoise,
  PerformanceGaps,
  ColumnOrder,
};

Random streamFor(const DemoOptions& options, std::size_t actor, Stream stream) {
  return Random(options.seed, actor, static_cast<std::uint64_t>(stream));
}

// A smooth, human-looking head: a superellipse profile (flat forehead and face, not a ball),
// a narrower jaw, and nose, brows, eye sockets, cheekbones, lips and chin pushed out of the
// front. Feature sizes are for the reference head and scale with the actor's proportions.
Eigen::Vector3d headPoint(const FaceProportions& f, double theta, double phi) {
  const double uy = std::cos(theta);
  const double n = uy > 0.0 ? 2.6 : 4.0;  // the crown rounder than the jaw
  const double ring = std::pow(1.0 - std::pow(std::abs(uy), n), 1.0 / n);
  const double ux = ring * std::sin(phi);
  const double uz = ring * std::cos(phi);
  const double taper = 1.0 - f.jawTaper * smoothstep(-uy / 0.9);
  const double depthMm = 100.0 + 8.0 * (2.0 * smoothstep(0.5 + uz) - 1.0);  // face deeper than back
  const double x = 75.0 * f.widthScale * taper * ux;
  const double y = f.heightScale * (25.0 + (112.5 + 2.5 * uy) * uy);
  double z = depthMm * uz;

  const double xs = x / f.widthScale;
  const double ys = y / f.heightScale;
  const double ax = std::abs(xs);
  const double relief = f.noseMm * bump(xs / 14.0, (ys - 4.0) / 14.0) +
                        0.35 * f.noseMm * bump(xs / 9.0, (ys - 24.0) / 24.0) -
                        7.0 * bump((ax - 32.0) / 16.0, (ys - 34.0) / 12.0) +
                        3.0 * bump((ax - 28.0) / 28.0, (ys - 57.0) / 9.0) +
                        3.0 * bump((ax - 47.0) / 18.0, (ys - 12.0) / 15.0) +
                        5.0 * bump(xs / 26.0, (ys + 34.0) / 13.0) +
                        f.chinMm * bump(xs / 24.0, (ys + 66.0) / 15.0);
  z += smoothstep((std::cos(phi) - 0.4) / 0.4) * relief;
  return {x, y, z};
}

VertexMatrix makeNeutral(const FaceProportions& f) {
  VertexMatrix v(kVertexCount, 3);
  v.row(0) = headPoint(f, 0.0, 0.0).transpose();
  v.row(kVertexCount - 1) = headPoint(f, std::numbers::pi, 0.0).transpose();
  for (int r = 0; r < kRings; ++r) {
    // Rings closer together around the face (t = 1/2) than at the poles, where the skull
    // needs no detail: 3.5 mm apart at the mouth and eyes.
    const double t = static_cast<double>(r + 1) / (kRings + 1);
    const double theta = std::numbers::pi * t + 0.4 * std::sin(2.0 * std::numbers::pi * t) / 2.0;
    for (int c = 0; c < kColumns; ++c)
      v.row(vertexAt(r, c)) =
          headPoint(f, theta, 2.0 * std::numbers::pi * c / kColumns).transpose();
  }
  makeSymmetric(v);
  return v;
}

// Counter-clockwise seen from outside. The quad diagonal flips at the midline so that the
// triangulation, too, is its own mirror image.
TriangleMatrix makeTriangles() {
  std::vector<std::array<int, 3>> t;
  for (int c = 0; c < kColumns; ++c) {
    t.push_back({0, vertexAt(0, c), vertexAt(0, c + 1)});
    t.push_back({kVertexCount - 1, vertexAt(kRings - 1, c + 1), vertexAt(kRings - 1, c)});
  }
  for (int r = 0; r + 1 < kRings; ++r)
    for (int c = 0; c < kColumns; ++c) {
      const int a = vertexAt(r, c), b = vertexAt(r + 1, c), cc = vertexAt(r + 1, c + 1),
                d = vertexAt(r, c + 1);
      if (c < kColumns / 2) {
        t.push_back({a, b, cc});
        t.push_back({a, cc, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, cc, d});
      }
    }
  TriangleMatrix out(static_cast<Eigen::Index>(t.size()), 3);
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = t[i][k];
  return out;
}

// The front vertex nearest to (x, y) of the reference head, scaled to the actor: on the
// midline column for x = 0, else on the left half.
int frontVertexNear(const VertexMatrix& neutral, const FaceProportions& f, double x, double y) {
  const double tx = x * f.widthScale, ty = y * f.heightScale;
  int best = -1;
  double bestDistance = 0.0;
  const int firstColumn = x == 0.0 ? 0 : 1;
  const int lastColumn = x == 0.0 ? 0 : kColumns / 4;
  for (int r = 0; r < kRings; ++r)
    for (int c = firstColumn; c <= lastColumn; ++c) {
      const int v = vertexAt(r, c);
      const double dx = neutral(v, 0) - tx, dy = neutral(v, 1) - ty;
      const double d = dx * dx + dy * dy;
      if (best < 0 || d < bestDistance) {
        best = v;
        bestDistance = d;
      }
    }
  return best;
}

// The vertex of a column nearest to height y (reference head), for the markers on the skull.
int columnVertexNear(const VertexMatrix& neutral, const FaceProportions& f, int column, double y) {
  int best = -1;
  double bestDistance = 0.0;
  for (int r = 0; r < kRings; ++r) {
    const int v = vertexAt(r, column);
    const double d = std::abs(neutral(v, 1) - y * f.heightScale);
    if (best < 0 || d < bestDistance) {
      best = v;
      bestDistance = d;
    }
  }
  return best;
}

// A region of the face that an expression moves: everything within radiusMm of centreMm,
// fading smoothly to nothing at the border.
struct Handle {
  Eigen::Vector3d centreMm;
  double radiusMm;
  Eigen::Vector3d moveMm;
};

using DisplacementField = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

DisplacementField handles(std::vector<Handle> hs) {
  return [hs = std::move(hs)](const Eigen::Vector3d& p) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const auto& h : hs) d += falloff((p - h.centreMm).squaredNorm(), h.radiusMm) * h.moveMm;
    return d;
  };
}

Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  Eigen::Matrix3d k;
  k << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + k;
  k /= angle;
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

struct ShapeRecipe {
  std::string name;  // of the left one for a pair
  bool pair;
  DisplacementField field;
};

// The blendshapes, modelled on the ARKit/ICT ones the real data uses, with the magnitudes
// of a real face at weight 1: jaw about 30 mm at the chin, smile 14 mm at the mouth corner,
// brows and eyelids 7-8 mm. Mouth and cheek shapes reach wide, as on a real face, so that they
// are not drowned by the jaw in the PCA. Pairs are made for the left side and mirrored.
std::vector<ShapeRecipe> shapeRecipes(const VertexMatrix& neutral, const FaceProportions& f) {
  const double e = f.expressiveness;
  const double s = 0.5 * (f.widthScale + f.heightScale);
  auto at = [&](double x, double y) {
    return neutral.row(frontVertexNear(neutral, f, x, y)).transpose().eval();
  };
  auto h = [&](double x, double y, double radius, double dx, double dy, double dz) {
    return Handle{at(x, y), radius * s, Eigen::Vector3d(dx, dy, dz) * e};
  };

  std::vector<ShapeRecipe> r;
  r.push_back({"browDown_L", true,
               handles({h(31, 64, 36, -3.0, -6.5, 1.0), h(15, 62, 18, -2.0, -2.0, 0.5)})});
  r.push_back({"browInnerUp_L", true,
               handles({h(15, 63, 28, -0.5, 7.0, 1.0), h(17, 85, 28, 0.0, 4.0, 0.0)})});
  r.push_back({"browOuterUp_L", true,
               handles({h(47, 62, 28, 0.5, 7.0, 0.0), h(43, 80, 26, 0.0, 3.5, 0.0)})});
  r.push_back({"cheekPuff_L", true, handles({h(42, -14, 44, 8.0, -1.0, 9.0)})});
  r.push_back(
      {"eyeBlink_L", true, handles({h(32, 42, 18, 0.0, -8.0, 1.5), h(32, 26, 10, 0.0, 2.0, 0.0)})});

  // The jaw turns about a hinge below the ears; the turn fades out above the mouth and toward
  // the back of the head, so the skull stays put.
  {
    const Eigen::Vector3d hinge(0.0, 10.0 * f.heightScale, -5.0);
    const Eigen::Matrix3d turn =
        rotationFromVector(Eigen::Vector3d(14.0 * e * std::numbers::pi / 180.0, 0.0, 0.0));
    const double mouthY = -34.0 * f.heightScale;
    r.push_back({"jawOpen", false, [=](const Eigen::Vector3d& p) {
                   const double mask =
                       smoothstep((mouthY + 6.0 - p.y()) / 12.0) * smoothstep((p.z() + 5.0) / 40.0);
                   if (mask == 0.0) return Eigen::Vector3d::Zero().eval();
                   return (mask * (turn * (p - hinge) + hinge - p)).eval();
                 }});
  }
  r.push_back({"lipLowerDown", false, handles({h(0, -42, 34, 0.0, -10.0, 2.0)})});
  r.push_back({"lipUpperUp", false, handles({h(0, -25, 32, 0.0, 8.0, 3.0)})});
  r.push_back({"mouthFrown_L", true,
               handles({h(26, -35, 36, 2.0, -11.0, -2.0), h(36, -48, 26, 0.0, -4.0, 0.0)})});
  // The lips push forward and gather toward the midline.
  {
    const Eigen::Vector3d centre = at(0, -34);
    const double radius = 38.0 * s;
    r.push_back({"mouthPucker", false, [=](const Eigen::Vector3d& p) {
                   const double k = falloff((p - centre).squaredNorm(), radius);
                   return (k * e * Eigen::Vector3d(-0.4 * p.x(), 0.0, 12.0)).eval();
                 }});
  }
  r.push_back({"mouthSmile_L", true,
               handles({h(26, -35, 44, 9.0, 10.0, -5.5), h(40, -1, 32, 2.0, 5.0, 2.0)})});
  r.push_back({"noseSneer_L", true,
               handles({h(14, -3, 20, 2.0, 6.0, 2.0), h(22, -14, 20, 0.5, 6.0, 0.0),
                        h(10, 16, 12, 0.0, 2.0, 0.5)})});
  return r;
}

std::string rightName(const std::string& leftName) {
  return leftName.substr(0, leftName.size() - 2) + "_R";
}

Scans makeScans(const ActorRecipe& actor) {
  Scans scans;
  scans.neutralSource = std::string("demo/") + actor.name + "/neutral.obj";
  scans.neutral = makeNeutral(actor.face);
  scans.triangles = makeTriangles();
  for (const auto& recipe : shapeRecipes(scans.neutral, actor.face)) {
    VertexMatrix d(kVertexCount, 3);
    for (int v = 0; v < kVertexCount; ++v)
      d.row(v) = recipe.field(scans.neutral.row(v).transpose()).transpose();
    if (recipe.pair) {
      scans.shapeNames.push_back(recipe.name);
      scans.shapes.push_back(scans.neutral + d);
      scans.shapeNames.push_back(rightName(recipe.name));
      scans.shapes.push_back(scans.neutral + mirroredField(d));
    } else {
      makeSymmetric(d);
      scans.shapeNames.push_back(recipe.name);
      scans.shapes.push_back(scans.neutral + d);
    }
  }
  return scans;
}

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

// Smooth random head motion: random keys every keyFrames, joined by a Catmull-Rom spline.
// Keys stay within 0.8 of the amplitude, so that the spline's overshoot stays within it.
std::vector<HeadPose> headMotion(Random& rng, int frames, int keyFrames,
                                 const Eigen::Vector3d& maxTurnDeg,
                                 const Eigen::Vector3d& maxShiftMm,
                                 const Eigen::Vector3d& placementMm) {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  std::vector<Vector6d> keys(frames / keyFrames + 4);
  for (auto& k : keys) {
    for (int a = 0; a < 3; ++a) k[a] = (1.6 * rng.uniform() - 0.8) * maxTurnDeg[a];
    for (int a = 0; a < 3; ++a) k[3 + a] = (1.6 * rng.uniform() - 0.8) * maxShiftMm[a];
  }
  std::vector<HeadPose> poses(frames);
  for (int fr = 0; fr < frames; ++fr) {
    const int seg = fr / keyFrames;
    const double u = static_cast<double>(fr % keyFrames) / keyFrames;
    const Vector6d &p0 = keys[seg], &p1 = keys[seg + 1], &p2 = keys[seg + 2], &p3 = keys[seg + 3];
    const Vector6d q =
        0.5 * (2.0 * p1 + (p2 - p0) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
               (3.0 * p1 - p0 - 3.0 * p2 + p3) * u * u * u);
    poses[fr].rotation = rotationFromVector(q.head<3>() * (std::numbers::pi / 180.0));
    poses[fr].translationMm = placementMm + q.tail<3>();
  }
  return poses;
}

Eigen::MatrixXd calibrationWeights(int shapeCount) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(shapeSectionStart(shapeCount), shapeCount);
  for (int k = 0; k < shapeCount; ++k)
    for (int i = 0; i < kFramesPerShape; ++i) {
      double value = 1.0;
      if (i < kRampFrames) value = smoothstep(static_cast<double>(i) / kRampFrames);
      if (i >= kRampFrames + kHoldFrames)
        value = smoothstep(static_cast<double>(kFramesPerShape - i) / kRampFrames);
      w(shapeSectionStart(k) + i, k) = value;
    }
  return w;
}

// A performance: the actor talks (phrases of back-to-back syllables that open the jaw, now
// and then with a lip shape) and, independently, makes sparse, overlapping expressions: every
// few tenths of a second one shape (now and then with its mirror, as faces are mostly
// symmetric) rises, holds and falls within 0.7-1.7 s, with at most six shapes at once.
// Talking gives the take the large, varied motion of real speech: the noise stays near 1 % of
// the marker variance, so that the poster's 98 % of variance is signal, not noise. Expressions
// come in shuffled rounds so every shape is played. A shape never overlaps itself, so weights
// stay in [0, 1].
Eigen::MatrixXd performanceWeights(const Scans& scans, int frames, Random& rng) {
  const int shapeCount = static_cast<int>(scans.shapeNames.size());
  const double seconds = frames / kDemoRateHz;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(frames, shapeCount);
  std::vector<std::vector<std::pair<double, double>>> playing(shapeCount);
  auto isFree = [&](int shape, double start, double end) {
    for (const auto& [from, to] : playing[shape])
      if (start < to + 0.1 && from < end + 0.1) return false;
    return true;
  };
  // How many shapes play at some time of [start, end]: a face does a few things at once.
  auto playingDuring = [&](double start, double end) {
    int n = 0;
    for (int shape = 0; shape < shapeCount; ++shape)
      n += std::any_of(playing[shape].begin(), playing[shape].end(),
                       [&](const auto& p) { return start < p.second && p.first < end; });
    return n;
  };
  auto play = [&](int shape, double start, double end, double attack, double release, double peak) {
    playing[shape].emplace_back(start, end);
    for (int fr = static_cast<int>(std::ceil(start * kDemoRateHz));
         fr < frames && fr / kDemoRateHz <= end; ++fr) {
      const double t = fr / kDemoRateHz;
      w(fr, shape) += peak * smoothstep((t - start) / attack) * smoothstep((end - t) / release);
    }
  };

  const int jaw = scans.shapeIndex("jawOpen");
  const int lips[] = {scans.shapeIndex("lipLowerDown"), scans.shapeIndex("lipUpperUp"),
                      scans.shapeIndex("mouthPucker")};
  for (double now = 0.5 + rng.uniform(); now < seconds - 1.5;) {
    const double phraseEnd = std::min(now + 2.0 + 2.0 * rng.uniform(), seconds - 0.5);
    for (double syllable = 0.22 + 0.18 * rng.uniform(); now + syllable < phraseEnd;
         syllable = 0.22 + 0.18 * rng.uniform()) {
      // Syllables touch but do not overlap: each starts and ends at weight 0.
      play(jaw, now, now + syllable, syllable / 2, syllable / 2, 0.3 + 0.6 * rng.uniform());
      const int lip = lips[rng.below(std::size(lips))];
      if (rng.uniform() < 0.4 && isFree(lip, now, now + syllable))
        play(lip, now, now + syllable, syllable / 2, syllable / 2, 0.2 + 0.4 * rng.uniform());
      now += syllable;
    }
    now = phraseEnd + 0.3 + 0.5 * rng.uniform();
  }

  std::vector<int> round;
  for (double now = 0.5, wait = 0.0; now < seconds - 0.8; now += wait) {
    const double duration = 0.7 + rng.uniform();
    const double end = std::min(now + duration, seconds - 0.2);
    if (round.empty()) {
      round.resize(shapeCount);
      for (int i = 0; i < shapeCount; ++i) round[i] = i;
      for (int i = shapeCount - 1; i > 0; --i)
        std::swap(round[i], round[rng.below(static_cast<std::uint64_t>(i) + 1)]);
    }
    // The next shape of the round that is free now; a busy one waits for a later turn.
    auto next = std::find_if(round.rbegin(), round.rend(),
                             [&](int shape) { return isFree(shape, now, end); });
    // When the face is busy, try again a little later rather than lose the turn.
    wait = 0.05;
    if (next == round.rend() || playingDuring(now, end) > 4) continue;
    wait = 0.2 + 0.3 * rng.uniform();
    const int shape = *next;
    round.erase(std::next(next).base());
    const double attack = (end - now) * (0.25 + 0.15 * rng.uniform());
    const double release = (end - now) * (0.25 + 0.15 * rng.uniform());
    const double peak = 0.55 + 0.45 * rng.uniform();
    play(shape, now, end, attack, release, peak);
    const std::string& name = scans.shapeNames[shape];
    if (rng.uniform() < 0.35 && name.size() > 2 && name[name.size() - 2] == '_') {
      const std::string other = name.substr(0, name.size() - 1) + (name.back() == 'L' ? "R" : "L");
      const int mirror = scans.shapeIndex(other);
      if (mirror >= 0 && isFree(mirror, now, end)) {
        play(mirror, now, end, attack, release, peak * (0.8 + 0.2 * rng.uniform()));
        std::erase(round, mirror);
      }
    }
  }
  return w;
}

WeightTable weightTable(const Scans& scans, Eigen::MatrixXd values) {
  WeightTable t;
  t.shapeNames = scans.shapeNames;
  t.frames.resize(values.rows());
  for (int fr = 0; fr < static_cast<int>(values.rows()); ++fr) t.frames[fr] = fr;
  t.values = std::move(values);
  return t;
}

// Take column c holds layout marker columns[c].
Take capture(std::string source, const Scans& scans, const Layout& layout,
             const std::vector<int>& columns, const DemoTakeTruth& truth, Random& noise) {
  Take take;
  take.source = std::move(source);
  take.rateHz = kDemoRateHz;
  for (int m : columns) take.markerNames.push_back(layout.markers[m].name);
  const int frames = static_cast<int>(truth.weights.values.rows());
  take.positionsMm.resize(frames, 3 * static_cast<Eigen::Index>(columns.size()));
  for (int fr = 0; fr < frames; ++fr) {
    const MarkerPositionsMm clean = demoMarkerPositionsMm(
        scans, layout, truth.weights.values.row(fr).transpose(), truth.headPoses[fr]);
    for (std::size_t c = 0; c < columns.size(); ++c)
      for (int a = 0; a < 3; ++a)
        take.positionsMm(fr, 3 * static_cast<Eigen::Index>(c) + a) =
            clean(columns[c], a) + kDemoNoiseSigmaMm * noise.normal();
  }
  return take;
}

// Occlusions: runs of kDemoGapMinFrames..kDemoGapMaxFrames invalid samples on face markers
// (head markers stay visible, as on the real data) until kDemoGapFraction of the face samples
// are gone. Runs never touch, so every gap in the take is one run, and never cover gapFree.
void punchGaps(Take& take, const Layout& layout, const std::vector<bool>& gapFree, Random& rng) {
  std::vector<int> faceColumns;
  for (int c = 0; c < take.markerCount(); ++c)
    if (layout.markers[layout.indexOf(take.markerNames[c])].role == MarkerRole::Face)
      faceColumns.push_back(c);
  const int frames = take.frameCount();
  const long target =
      std::lround(kDemoGapFraction * frames * static_cast<double>(faceColumns.size()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long invalid = 0;
  for (int attempt = 0; invalid < target && attempt < 100000; ++attempt) {
    const int column = faceColumns[rng.below(faceColumns.size())];
    const int length =
        kDemoGapMinFrames + static_cast<int>(rng.below(kDemoGapMaxFrames - kDemoGapMinFrames + 1));
    const int start = static_cast<int>(rng.below(static_cast<std::uint64_t>(frames - length + 1)));
    bool free = true;
    for (int fr = std::max(0, start - 1); fr <= std::min(frames - 1, start + length); ++fr)
      free = free && take.valid(fr, column);
    for (int fr = start; fr < start + length; ++fr) free = free && !gapFree[fr];
    if (!free) continue;
    for (int fr = start; fr < start + length; ++fr)
      for (int a = 0; a < 3; ++a) take.positionsMm(fr, 3 * column + a) = nan;
    invalid += length;
  }
}

std::vector<int> columnOrder(const Layout& layout, ActorRecipe::ColumnOrder order, Random& rng) {
  std::vector<int> columns(layout.markers.size());
  for (std::size_t i = 0; i < columns.size(); ++i) columns[i] = static_cast<int>(i);
  if (order == ActorRecipe::ColumnOrder::Alphabetical)
    std::sort(columns.begin(), columns.end(),
              [&](int a, int b) { return layout.markers[a].name < layout.markers[b].name; });
  if (order == ActorRecipe::ColumnOrder::Shuffled)
    for (std::size_t i = columns.size() - 1; i > 0; --i)
      std::swap(columns[i], columns[rng.below(i + 1)]);
  return columns;
}

std::pair<Actor, DemoActorTruth> makeActor(const DemoOptions& options, std::size_t index) {
  const ActorRecipe& recipe = kActors[index];
  const std::string folder = std::string("demo/") + recipe.name + "/";
  Actor actor;
  DemoActorTruth truth;
  actor.name = recipe.name;
  Scans scans = makeScans(recipe);
  Random markerRng = streamFor(options, index, Stream::Markers);
  actor.layout = makeLayout(scans.neutral, recipe.face, markerRng);
  Random orderRng = streamFor(options, index, Stream::ColumnOrder);
  const std::vector<int> columns = columnOrder(actor.layout, recipe.columnOrder, orderRng);
  const int shapeCount = static_cast<int>(scans.shapeNames.size());

  BasisFrames basis;
  basis.neutralFrame = kNeutralBasisFrame;
  for (int k = 0; k < shapeCount; ++k)
    basis.shapeFrames.emplace_back(scans.shapeNames[k], shapeBasisFrame(k));

  {
    truth.calibration.weights = weightTable(scans, calibrationWeights(shapeCount));
    const int frames = static_cast<int>(truth.calibration.weights.values.rows());
    Random motion = streamFor(options, index, Stream::CalibrationMotion);
    truth.calibration.headPoses =
        headMotion(motion, frames, 150, {2.5, 3.0, 1.5}, {3.0, 2.0, 3.0}, recipe.placementMm);
    Random noise = streamFor(options, index, Stream::CalibrationNoise);
    Take take =
        capture(folder + "calibration.csv", scans, actor.layout, columns, truth.calibration, noise);
    std::vector<bool> gapFree(frames, false);
    auto keepFree = [&](int frame) {
      for (int fr = frame - kDemoBasisGapFreeFrames; fr <= frame + kDemoBasisGapFreeFrames; ++fr)
        gapFree[fr] = true;
    };
    keepFree(basis.neutralFrame);
    for (const auto& [shape, frame] : basis.shapeFrames) keepFree(frame);
    Random gaps = streamFor(options, index, Stream::CalibrationGaps);
    punchGaps(take, actor.layout, gapFree, gaps);
    actor.basisTake = std::move(take);
  }
  {
    DemoTakeTruth performance;
    Random weights = streamFor(options, index, Stream::PerformanceWeights);
    performance.weights =
        weightTable(scans, performanceWeights(scans, recipe.performanceFrames, weights));
    Random motion = streamFor(options, index, Stream::PerformanceMotion);
    performance.headPoses = headMotion(motion, recipe.performanceFrames, 70, {8.0, 9.0, 5.0},
                                       {12.0, 8.0, 12.0}, recipe.placementMm);
    Random noise = streamFor(options, index, Stream::PerformanceNoise);
    Take take =
        capture(folder + "performance.csv", scans, actor.layout, columns, performance, noise);
    Random gaps = streamFor(options, index, Stream::PerformanceGaps);
    punchGaps(take, actor.layout, std::vector<bool>(recipe.performanceFrames, false), gaps);
    actor.takes.push_back(std::move(take));
    actor.truth.push_back(performance.weights);
    truth.takes.push_back(std::move(performance));
  }
  actor.basis = std::move(basis);
  actor.scans = std::move(scans);
  return {std::move(actor), std::move(truth)};
}

}  // namespace

MarkerPositionsMm demoMarkerPositionsMm(const Scans& scans, const Layout& layout,
                                        const Eigen::VectorXd& weights, const HeadPose& pose) {
  const int shapeCount = static_cast<int>(scans.shapes.size());
  if (weights.size() != shapeCount)
    throw InputError(std::to_string(weights.size()) + " weights for " + std::to_string(shapeCount) +
                     " shapes");
  MarkerPositionsMm out(static_cast<Eigen::Index>(layout.markers.size()), 3);
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    const auto& marker = layout.markers[m];
    if (!marker.vertex || *marker.vertex >= scans.vertexCount())
      throw InputError("marker '" + marker.name + "' has no vertex in the scan");
    const int v = *marker.vertex;
    // Explicit sums in a fixed order keep the result identical whatever Eigen vectorises.
    double p[3];
    for (int a = 0; a < 3; ++a) {
      const double n = scans.neutral(v, a);
      double sum = n;
      for (int i = 0; i < shapeCount; ++i)
        if (weights[i] != 0.0) sum += weights[i] * (scans.shapes[i](v, a) - n);
      p[a] = sum;
    }
    for (int a = 0; a < 3; ++a)
      out(static_cast<Eigen::Index>(m), a) = pose.rotation(a, 0) * p[0] +
                                             pose.rotation(a, 1) * p[1] +
                                             pose.rotation(a, 2) * p[2] + pose.translationMm[a];
  }
  return out;
}

DemoStudy makeDemoStudyWithTruth(const DemoOptions& options) {
  DemoStudy demo;
  demo.study.source = "demo/demo.study.json";
  for (std::size_t i = 0; i < std::size(kActors); ++i) {
    auto [actor, truth] = makeActor(options, i);
    demo.study.actors.push_back(std::move(actor));
    demo.truth.push_back(std::move(truth));
  }
  return demo;
}

Study makeDemoStudy(const DemoOptions& options) {
  return makeDemoStudyWithTruth(options).study;
}

}  // namespace markerlab
