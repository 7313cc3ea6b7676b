#pragma once
// The head of a designed layout: the neutral scan, the layout's chosen sites as coloured
// glyphs (head markers grey, as HeadScene draws them) and the candidate sites the design chose
// from as small grey points. For the design panel and the design's figure.
#include <vtkSmartPointer.h>
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/animation/scans.h"
#include "core/capture/layout.h"

class vtkActor;
class vtkRenderer;

namespace markerlab::gui {

class HeadScene;

class DesignScene {
 public:
  explicit DesignScene(vtkRenderer* renderer);
  ~DesignScene();

  // `layout`'s markers sit on their vertices (those without one are not drawn); the camera
  // faces the front when `resetCamera`.
  void show(const Scans& scans, const Layout& layout, bool resetCamera);
  // Vertices of the neutral drawn as small grey points (empty: none).
  void setCandidates(const std::vector<int>& vertices);
  void clear();

  const Layout& layout() const { return layout_; }
  const std::vector<int>& candidates() const { return candidates_; }
  // The face markers' vertices, in layout order.
  std::vector<int> faceVertices() const;
  // Display coordinates (pixels, origin bottom left) of layout marker m with the current
  // camera; nullopt-like NaN when it has no vertex.
  Eigen::Vector2d project(int marker) const;
  HeadScene& head() { return *head_; }

 private:
  vtkRenderer* renderer_;
  std::unique_ptr<HeadScene> head_;
  const Scans* scans_ = nullptr;
  Layout layout_;
  std::vector<int> candidates_;
  vtkSmartPointer<vtkActor> candidateActor_;
};

}  // namespace markerlab::gui
