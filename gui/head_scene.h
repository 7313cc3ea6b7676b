#pragma once
// The VTK scene of one head: the scan shaded with normals, every face marker a sphere glyph
// coloured by its selection frequency (a perceptual colour map, with a titled scalar bar) and
// sized by it, the most stable set's markers ringed, head markers in neutral grey. Lives on
// the GUI thread; knows nothing of Qt widgets, so it also renders offscreen for figures.
#include <vtkSmartPointer.h>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/study/analysis.h"
#include "core/animation/head_model.h"
#include "core/capture/layout.h"

class vtkActor;
class vtkCellLocator;
class vtkGlyph3DMapper;
class vtkLookupTable;
class vtkPoints;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkScalarBarActor;

namespace markerlab::gui {

enum class CameraPreset { Front, Left, Right };

class HeadScene {
 public:
  explicit HeadScene(vtkRenderer* renderer);
  ~HeadScene();

  void setModel(const HeadModel& model, const Layout& layout);
  // Nothing shown: no head, no markers, no bar (a view of a study that has gone).
  void clearModel();
  // Per layout marker: frequency in [0, 1] for face markers (ignored for head markers);
  // `selected`: the most stable set at the chosen k.
  void setSelection(const std::vector<double>& frequency, const std::vector<char>& selected);
  // The same from an analysis: the frequencies and the stable set of one sweep point, its
  // face-marker indices mapped to the layout's.
  void setSelection(const ActorAnalysis& analysis, const SweepPoint& point);
  // A set of a selector without restarts (greedy, consensus, a layout, the edited set): each
  // face marker kept (a strong blue, caged) or dropped (small, white), per layout marker;
  // two categories with a legend, not the frequency colour bar.
  void setMembership(const std::vector<char>& kept);
  bool showsMembership() const { return membership_; }
  static Eigen::Vector3d membershipColour(bool kept);  // RGB in 0..1
  // No analysis to show: face markers in a plain white, not the colour of frequency 0, and no
  // frequency bar, so that a head before the analysis cannot be read as a result.
  void clearSelection();
  bool hasSelection() const { return hasSelection_; }
  // Layout markers to point out (the markers that see a shape most): a bright orange cage,
  // larger than the set's, over whatever the selection shows. Empty: none.
  void setHighlighted(const std::vector<int>& layoutMarkers);
  const std::vector<int>& highlighted() const { return highlighted_; }
  // Morphed vertex positions (same count as the neutral); marker glyphs on vertices follow.
  void setMeshPoints(const VertexMatrix& vertices);
  // The user's wish; the bar shows only while there are frequencies to explain.
  void setScalarBarVisible(bool visible);
  bool scalarBarShown() const;
  // Colours the mesh by one value per vertex (its own colour map and a titled bar from 0 to
  // the largest value), or back to plain skin.
  void setMeshScalars(const std::vector<double>& values, const std::string& title);
  void clearMeshScalars();
  // Text height of the scalar bar in pixels: figures rendered large scale it with the image.
  void setScalarBarFontSize(int pixels);
  // Keeps the bar with its title and labels at least `pixels` high in a view `viewHeight`
  // high: its share of a small view grows, or the title is cut.
  void fitScalarBar(int pixels, int viewHeight);
  int scalarBarPixels(int viewHeight) const;  // the bar's height with its text, in pixels
  void setCamera(CameraPreset preset);  // oriented from the data: symmetry, head markers
  void resetCamera();

  // The marker nearest to a display position (pixels, origin bottom left) within maxPixels,
  // or -1. Projects the markers with the renderer's current camera; a marker the scan hides
  // (the far cheek from the side) is not picked, so a click edits the marker it lands on.
  int pick(double displayX, double displayY, double maxPixels) const;
  Eigen::Vector2d project(int marker) const;  // display coordinates of a marker
  const Layout& layout() const { return layout_; }
  bool hasModel() const { return hasModel_; }
  // The colour the map gives a frequency (for tests and legends), RGB in 0..1.
  Eigen::Vector3d colourOf(double frequency) const;

 private:
  void showSelection(const std::vector<double>& frequency, const std::vector<char>& selected,
                     bool analysed, bool membership = false);
  bool hidden(int marker) const;  // behind the scan, seen from the camera
  void rebuildMarkers();
  void removeActors();
  vtkRenderer* renderer_;
  Layout layout_;
  HeadModel model_;
  bool hasModel_ = false;
  bool hasSelection_ = false;
  bool membership_ = false;
  bool scalarBarWanted_ = true;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> markerPositions_;
  std::vector<double> frequency_;
  std::vector<char> selected_;
  std::vector<int> highlighted_;
  double markerRadius_ = 2.0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero(), front_{0, 0, 1}, up_{0, 1, 0}, left_{1, 0, 0};
  double extent_ = 200.0;

  vtkSmartPointer<vtkPolyData> mesh_;
  mutable vtkSmartPointer<vtkCellLocator> locator_;  // of mesh_ as it is now, built on a pick
  vtkSmartPointer<vtkActor> meshActor_;
  vtkSmartPointer<vtkPolyDataMapper> meshMapper_;
  vtkSmartPointer<vtkLookupTable> meshColours_;
  vtkSmartPointer<vtkScalarBarActor> meshBar_;
  vtkSmartPointer<vtkPolyData> faceGlyphs_, headGlyphs_, ringGlyphs_, highlightGlyphs_;
  vtkSmartPointer<vtkActor> faceActor_, headActor_, ringActor_, highlightActor_;
  vtkSmartPointer<vtkLookupTable> colours_, membershipColours_;
  vtkSmartPointer<vtkScalarBarActor> scalarBar_;
};

}  // namespace markerlab::gui
