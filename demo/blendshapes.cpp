#include "demo/detail/blendshapes.h"

#include <functional>
#include <numbers>
#include <utility>
#include <vector>

#include "demo/detail/demo_math.h"

namespace markerlab::demo {
namespace {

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

}  // namespace

Scans makeScans(const std::string& actorName, const FaceProportions& face) {
  Scans scans;
  scans.neutralSource = "demo/" + actorName + "/neutral.obj";
  scans.neutral = makeNeutral(face);
  scans.triangles = makeTriangles();
  for (const auto& recipe : shapeRecipes(scans.neutral, face)) {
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

}  // namespace markerlab::demo
