#include "head_scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellLocator.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace markerlab::gui {

namespace {

// Viridis (van der Walt & Smith, matplotlib): perceptually uniform and colour-blind safe,
// sampled at nine stops and interpolated in RGB.
const double kViridis[9][3] = {
    {0.267004, 0.004874, 0.329415}, {0.275191, 0.194905, 0.496005}, {0.229739, 0.322361, 0.545706},
    {0.172719, 0.448791, 0.557885}, {0.127568, 0.566949, 0.550556}, {0.157851, 0.683765, 0.501686},
    {0.369214, 0.788888, 0.382914}, {0.678489, 0.863742, 0.189503}, {0.993248, 0.906157, 0.143936}};

vtkSmartPointer<vtkActor> glyphActor(vtkPolyData* points, double radius, bool scaled,
                                     int resolution = 20) {
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(std::max(4, resolution * 2 / 3));
  auto mapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
  mapper->SetInputData(points);
  mapper->SetSourceConnection(sphere->GetOutputPort());
  if (scaled) {
    mapper->SetScaleArray("scale");
    mapper->SetScaleModeToScaleByMagnitude();
  } else {
    mapper->SetScaleModeToNoDataScaling();
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

}  // namespace

HeadScene::HeadScene(vtkRenderer* renderer) : renderer_(renderer) {
  colours_ = vtkSmartPointer<vtkLookupTable>::New();
  colours_->SetNumberOfTableValues(256);
  colours_->SetRange(0.0, 1.0);
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0 * 8.0;
    const int a = std::min(7, static_cast<int>(t));
    const double u = t - a;
    colours_->SetTableValue(i, kViridis[a][0] * (1 - u) + kViridis[a + 1][0] * u,
                            kViridis[a][1] * (1 - u) + kViridis[a + 1][1] * u,
                            kViridis[a][2] * (1 - u) + kViridis[a + 1][2] * u, 1.0);
  }
  colours_->Build();
  // Kept or dropped: entry 0 dropped, entry 1 kept (the "frequency" array holds 0 or 1).
  membershipColours_ = vtkSmartPointer<vtkLookupTable>::New();
  membershipColours_->SetNumberOfTableValues(2);
  membershipColours_->SetRange(0.0, 1.0);
  for (int kept = 0; kept < 2; ++kept) {
    const Eigen::Vector3d c = membershipColour(kept == 1);
    membershipColours_->SetTableValue(kept, c.x(), c.y(), c.z(), 1.0);
  }
  membershipColours_->Build();
  scalarBar_ = vtkSmartPointer<vtkScalarBarActor>::New();
  scalarBar_->SetLookupTable(colours_);
  scalarBar_->SetTitle("Selection frequency");
  scalarBar_->SetNumberOfLabels(6);
  scalarBar_->SetLabelFormat("%.1f");
  // Along the bottom, under the chin: a horizontal bar leaves the title room to be read,
  // where a vertical one squeezes it to the bar's width.
  scalarBar_->SetOrientationToHorizontal();
  scalarBar_->SetPosition(0.3, 0.005);
  scalarBar_->SetWidth(0.4);
  scalarBar_->SetHeight(0.11);
  scalarBar_->SetBarRatio(0.25);
  scalarBar_->SetUnconstrainedFontSize(true);
  scalarBar_->SetTextPositionToPrecedeScalarBar();  // labels under the bar, the title over it
  for (vtkTextProperty* t :
       {scalarBar_->GetTitleTextProperty(), scalarBar_->GetLabelTextProperty()}) {
    t->SetColor(0.1, 0.1, 0.1);
    t->ShadowOff();
    t->BoldOff();
    t->ItalicOff();
  }
  setScalarBarFontSize(13);
  scalarBar_->SetVisibility(false);
  renderer_->AddActor2D(scalarBar_);
  // The per-vertex error: white for none to dark red, unlike the markers' viridis.
  meshColours_ = vtkSmartPointer<vtkLookupTable>::New();
  meshColours_->SetNumberOfTableValues(256);
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0;
    meshColours_->SetTableValue(i, 1.0 - 0.35 * t, 1.0 - 0.95 * t, 1.0 - 0.95 * t, 1.0);
  }
  meshColours_->Build();
  meshBar_ = vtkSmartPointer<vtkScalarBarActor>::New();
  meshBar_->SetLookupTable(meshColours_);
  meshBar_->SetNumberOfLabels(3);
  meshBar_->SetLabelFormat("%.2g");
  meshBar_->SetOrientationToVertical();
  meshBar_->SetPosition(0.86, 0.1);
  meshBar_->SetWidth(0.12);
  meshBar_->SetHeight(0.8);
  meshBar_->SetUnconstrainedFontSize(true);
  for (vtkTextProperty* t : {meshBar_->GetTitleTextProperty(), meshBar_->GetLabelTextProperty()}) {
    t->SetColor(0.1, 0.1, 0.1);
    t->ShadowOff();
    t->BoldOff();
    t->ItalicOff();
    t->SetFontSize(11);
  }
  meshBar_->SetVisibility(false);
  renderer_->AddActor2D(meshBar_);
}

HeadScene::~HeadScene() {
  removeActors();
  renderer_->RemoveActor2D(scalarBar_);
  renderer_->RemoveActor2D(meshBar_);
}

void HeadScene::removeActors() {
  for (vtkActor* a : {meshActor_.Get(), faceActor_.Get(), headActor_.Get(), ringActor_.Get(),
                      highlightActor_.Get()})
    if (a) renderer_->RemoveActor(a);
}

void HeadScene::clearModel() {
  removeActors();
  meshActor_ = faceActor_ = headActor_ = ringActor_ = highlightActor_ = nullptr;
  highlighted_.clear();
  mesh_ = nullptr;
  locator_ = nullptr;
  meshMapper_ = nullptr;
  hasModel_ = false;
  hasSelection_ = false;
  membership_ = false;
  layout_ = Layout{};
  scalarBar_->SetVisibility(false);
  meshBar_->SetVisibility(false);
}

bool HeadScene::scalarBarShown() const {
  return scalarBar_->GetVisibility() != 0;
}

Eigen::Vector3d HeadScene::colourOf(double frequency) const {
  double rgb[3];
  colours_->GetColor(std::clamp(frequency, 0.0, 1.0), rgb);
  return {rgb[0], rgb[1], rgb[2]};
}

void HeadScene::setModel(const HeadModel& model, const Layout& layout) {
  removeActors();
  meshActor_ = nullptr;
  mesh_ = nullptr;
  locator_ = nullptr;
  meshMapper_ = nullptr;
  meshBar_->SetVisibility(false);
  model_ = model;
  layout_ = layout;
  hasModel_ = true;
  markerPositions_ = model.markers;
  frequency_.assign(layout.markers.size(), 0.0);
  selected_.assign(layout.markers.size(), 0);
  hasSelection_ = false;
  membership_ = false;

  // Orientation from the data (formats.md: captures come in their own axes). Left-right from
  // the mirror pairs, up from the face's long axis (head markers above the face), front
  // toward the face; left = up x front in a right-handed frame.
  Eigen::Vector3d faceMean = Eigen::Vector3d::Zero(), headMean = Eigen::Vector3d::Zero();
  int nf = 0, nh = 0;
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    if (!model.placed[m]) continue;
    if (layout.markers[m].role == MarkerRole::Face)
      faceMean += model.markers.row(m).transpose(), ++nf;
    else
      headMean += model.markers.row(m).transpose(), ++nh;
  }
  if (nf) faceMean /= nf;
  if (nh) headMean /= nh;
  Eigen::Vector3d lateral = Eigen::Vector3d::Zero();
  for (const auto& g : layout.faceGroups()) {
    if (g.markers.size() != 2 || !model.placed[g.markers[0]] || !model.placed[g.markers[1]])
      continue;
    Eigen::Vector3d d =
        (model.markers.row(g.markers[0]) - model.markers.row(g.markers[1])).transpose();
    if (lateral.squaredNorm() > 0 && d.dot(lateral) < 0) d = -d;
    lateral += d;
  }
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t m = 0; m < layout.markers.size(); ++m)
    if (model.placed[m] && layout.markers[m].role == MarkerRole::Face) {
      const Eigen::Vector3d d = model.markers.row(m).transpose() - faceMean;
      covariance += d * d.transpose();
    }
  if (lateral.norm() < 1e-9) lateral = Eigen::Vector3d::UnitX();
  lateral.normalize();
  const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - lateral * lateral.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(project * covariance * project);
  Eigen::Vector3d up = eigen.eigenvectors().col(2);
  if (nh && up.dot(headMean - faceMean) < 0) up = -up;
  Eigen::Vector3d front = lateral.cross(up).normalized();
  if (nh && front.dot(faceMean - headMean) < 0) front = -front;
  up_ = up;
  front_ = front;
  left_ = up.cross(front).normalized();

  // Extent and glyph size from the marker spacing, so any unit scale or head size works.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  std::vector<double> nearest;
  for (int m = 0; m < markerPositions_.rows(); ++m) {
    if (!model.placed[m]) continue;
    lo = lo.cwiseMin(markerPositions_.row(m).transpose());
    hi = hi.cwiseMax(markerPositions_.row(m).transpose());
    double best = 1e300;
    for (int o = 0; o < markerPositions_.rows(); ++o)
      if (o != m && model.placed[o])
        best = std::min(best, (markerPositions_.row(m) - markerPositions_.row(o)).norm());
    if (best < 1e300) nearest.push_back(best);
  }
  if (model.hasScan) {
    lo = lo.cwiseMin(model.neutral.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(model.neutral.colwise().maxCoeff().transpose());
  }
  centre_ = model.hasScan ? Eigen::Vector3d(0.5 * (lo + hi)) : faceMean;
  extent_ = std::max(1.0, (hi - lo).maxCoeff());
  std::sort(nearest.begin(), nearest.end());
  markerRadius_ = nearest.empty() ? 2.0 : 0.22 * nearest[nearest.size() / 2];

  if (model.hasScan) {
    mesh_ = vtkSmartPointer<vtkPolyData>::New();
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(model.neutral.rows());
    for (int v = 0; v < model.neutral.rows(); ++v)
      points->SetPoint(v, model.neutral(v, 0), model.neutral(v, 1), model.neutral(v, 2));
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    for (int t = 0; t < model.triangles.rows(); ++t) {
      const vtkIdType ids[3] = {model.triangles(t, 0), model.triangles(t, 1),
                                model.triangles(t, 2)};
      cells->InsertNextCell(3, ids);
    }
    mesh_->SetPoints(points);
    mesh_->SetPolys(cells);
    auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
    normals->SetInputData(mesh_);
    normals->SplittingOff();
    normals->ConsistencyOn();
    meshMapper_ = vtkSmartPointer<vtkPolyDataMapper>::New();
    meshMapper_->SetInputConnection(normals->GetOutputPort());
    meshMapper_->SetLookupTable(meshColours_);
    meshMapper_->SetScalarModeToUsePointFieldData();
    meshMapper_->SelectColorArray("distance");
    meshMapper_->ScalarVisibilityOff();
    meshActor_ = vtkSmartPointer<vtkActor>::New();
    meshActor_->SetMapper(meshMapper_);
    meshActor_->GetProperty()->SetColor(0.93, 0.86, 0.80);
    meshActor_->GetProperty()->SetSpecular(0.15);
    meshActor_->GetProperty()->SetSpecularPower(20);
    renderer_->AddActor(meshActor_);
  }
  faceGlyphs_ = vtkSmartPointer<vtkPolyData>::New();
  headGlyphs_ = vtkSmartPointer<vtkPolyData>::New();
  ringGlyphs_ = vtkSmartPointer<vtkPolyData>::New();
  faceActor_ = glyphActor(faceGlyphs_, markerRadius_, true);
  auto* faceMapper = static_cast<vtkGlyph3DMapper*>(faceActor_->GetMapper());
  faceMapper->SetLookupTable(colours_);
  faceMapper->SetScalarModeToUsePointFieldData();
  faceMapper->SelectColorArray("frequency");
  faceMapper->SetScalarRange(0.0, 1.0);
  faceMapper->ScalarVisibilityOff();  // no selection yet: plain white markers
  headActor_ = glyphActor(headGlyphs_, markerRadius_, false);
  headActor_->GetProperty()->SetColor(0.55, 0.55, 0.55);
  // The most stable set: a dark wire cage around the glyph, readable on any colour.
  ringActor_ = glyphActor(ringGlyphs_, markerRadius_ * 1.9, false, 8);  // a sparse cage
  ringActor_->GetProperty()->SetRepresentationToWireframe();
  ringActor_->GetProperty()->SetColor(0.05, 0.05, 0.05);
  ringActor_->GetProperty()->SetLineWidth(1.0);
  ringActor_->GetProperty()->LightingOff();
  renderer_->AddActor(faceActor_);
  renderer_->AddActor(headActor_);
  renderer_->AddActor(ringActor_);
  faceActor_->GetProperty()->SetColor(1.0, 1.0, 1.0);
  // Markers pointed out from elsewhere (a shape's): orange, outside the set's black cage.
  highlightGlyphs_ = vtkSmartPointer<vtkPolyData>::New();
  highlightActor_ = glyphActor(highlightGlyphs_, markerRadius_ * 2.6, false, 10);
  highlightActor_->GetProperty()->SetRepresentationToWireframe();
  highlightActor_->GetProperty()->SetColor(0.95, 0.45, 0.0);
  highlightActor_->GetProperty()->SetLineWidth(2.0);
  highlightActor_->GetProperty()->LightingOff();
  renderer_->AddActor(highlightActor_);
  highlighted_.clear();
  rebuildMarkers();
  setScalarBarVisible(scalarBarWanted_);
  setCamera(CameraPreset::Front);
}

void HeadScene::rebuildMarkers() {
  auto facePoints = vtkSmartPointer<vtkPoints>::New(),
       headPoints = vtkSmartPointer<vtkPoints>::New(),
       ringPoints = vtkSmartPointer<vtkPoints>::New(),
       highlightPoints = vtkSmartPointer<vtkPoints>::New();
  for (int m : highlighted_)
    if (m >= 0 && m < static_cast<int>(layout_.markers.size()) && model_.placed[m])
      highlightPoints->InsertNextPoint(&markerPositions_(m, 0));
  auto frequency = vtkSmartPointer<vtkDoubleArray>::New();
  frequency->SetName("frequency");
  auto scale = vtkSmartPointer<vtkDoubleArray>::New();
  scale->SetName("scale");
  for (std::size_t m = 0; m < layout_.markers.size(); ++m) {
    if (!model_.placed[m]) continue;
    const double* p = &markerPositions_(static_cast<int>(m), 0);
    if (layout_.markers[m].role == MarkerRole::Head) {
      headPoints->InsertNextPoint(p);
      continue;
    }
    facePoints->InsertNextPoint(p);
    const double f = std::clamp(frequency_[m], 0.0, 1.0);
    frequency->InsertNextValue(f);
    scale->InsertNextValue(0.6 + 0.9 * f);  // size grows with frequency
    if (selected_[m]) ringPoints->InsertNextPoint(p);
  }
  faceGlyphs_->SetPoints(facePoints);
  faceGlyphs_->GetPointData()->Initialize();
  faceGlyphs_->GetPointData()->AddArray(frequency);
  faceGlyphs_->GetPointData()->AddArray(scale);
  headGlyphs_->SetPoints(headPoints);
  ringGlyphs_->SetPoints(ringPoints);
  highlightGlyphs_->SetPoints(highlightPoints);
  for (vtkPolyData* d :
       {faceGlyphs_.Get(), headGlyphs_.Get(), ringGlyphs_.Get(), highlightGlyphs_.Get()})
    d->Modified();
}

void HeadScene::setSelection(const std::vector<double>& frequency,
                             const std::vector<char>& selected) {
  showSelection(frequency, selected, true);
}

Eigen::Vector3d HeadScene::membershipColour(bool kept) {
  // The chart's first colour (Okabe-Ito blue) for kept; white, smaller, for dropped.
  return kept ? Eigen::Vector3d(0.0, 0.447, 0.698) : Eigen::Vector3d(1.0, 1.0, 1.0);
}

void HeadScene::setMembership(const std::vector<char>& kept) {
  std::vector<double> category(kept.size(), 0.0);
  for (std::size_t m = 0; m < kept.size(); ++m) category[m] = kept[m] ? 1.0 : 0.0;
  showSelection(category, kept, true, true);
}

void HeadScene::clearSelection() {
  showSelection({}, {}, false);
}

void HeadScene::showSelection(const std::vector<double>& frequency,
                              const std::vector<char>& selected, bool analysed, bool membership) {
  if (!hasModel_) return;
  membership_ = analysed && membership;
  auto* faceMapper = static_cast<vtkGlyph3DMapper*>(faceActor_->GetMapper());
  faceMapper->SetLookupTable(membership_ ? membershipColours_ : colours_);
  frequency_ = frequency;
  selected_ = selected;
  frequency_.resize(layout_.markers.size(), 0.0);
  selected_.resize(layout_.markers.size(), 0);
  hasSelection_ = analysed;
  faceActor_->GetMapper()->SetScalarVisibility(analysed);  // else plain white glyphs
  rebuildMarkers();
  setScalarBarVisible(scalarBarWanted_);
}

void HeadScene::setMeshScalars(const std::vector<double>& values, const std::string& title) {
  if (!mesh_ || static_cast<vtkIdType>(values.size()) != mesh_->GetNumberOfPoints()) return;
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName("distance");
  array->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
  double largest = 0.0;
  for (std::size_t v = 0; v < values.size(); ++v) {
    array->SetValue(static_cast<vtkIdType>(v), values[v]);
    if (std::isfinite(values[v])) largest = std::max(largest, values[v]);
  }
  mesh_->GetPointData()->AddArray(array);
  mesh_->Modified();
  // At least 0.5 mm, so that a set that is nearly perfect reads as nearly white.
  const double top = std::max(0.5, largest);
  meshColours_->SetRange(0.0, top);
  meshMapper_->SetScalarRange(0.0, top);
  meshMapper_->ScalarVisibilityOn();
  meshActor_->GetProperty()->SetColor(1.0, 1.0, 1.0);
  meshBar_->SetTitle(title.c_str());
  meshBar_->SetVisibility(true);
}

void HeadScene::clearMeshScalars() {
  if (meshMapper_) meshMapper_->ScalarVisibilityOff();
  if (meshActor_) meshActor_->GetProperty()->SetColor(0.93, 0.86, 0.80);
  meshBar_->SetVisibility(false);
}

void HeadScene::setHighlighted(const std::vector<int>& layoutMarkers) {
  highlighted_ = layoutMarkers;
  if (hasModel_) rebuildMarkers();
}

void HeadScene::setMeshPoints(const VertexMatrix& vertices) {
  if (!hasModel_ || !mesh_ || vertices.rows() != mesh_->GetNumberOfPoints()) return;
  vtkPoints* points = mesh_->GetPoints();
  for (int v = 0; v < vertices.rows(); ++v)
    points->SetPoint(v, vertices(v, 0), vertices(v, 1), vertices(v, 2));
  points->Modified();
  locator_ = nullptr;  // the surface moved
  mesh_->Modified();
  for (std::size_t m = 0; m < layout_.markers.size(); ++m) {
    const auto& vertex = layout_.markers[m].vertex;
    if (vertex && *vertex < vertices.rows())
      markerPositions_.row(static_cast<int>(m)) = vertices.row(*vertex);
  }
  rebuildMarkers();
}

void HeadScene::setSelection(const ActorAnalysis& analysis, const SweepPoint& point) {
  std::vector<double> frequency(layout_.markers.size(), 0.0);
  std::vector<char> selected(layout_.markers.size(), 0);
  for (std::size_t i = 0; i < analysis.faceMarkerLayoutIndex.size(); ++i)
    frequency[analysis.faceMarkerLayoutIndex[i]] = point.frequency[i];
  for (int m : point.faceMarkers) selected[analysis.faceMarkerLayoutIndex[m]] = 1;
  setSelection(frequency, selected);
}

void HeadScene::setScalarBarFontSize(int pixels) {
  scalarBar_->GetTitleTextProperty()->SetFontSize(pixels);
  scalarBar_->GetLabelTextProperty()->SetFontSize(std::max(6, pixels * 9 / 10));
}

void HeadScene::fitScalarBar(int pixels, int viewHeight) {
  const double share = static_cast<double>(pixels) / std::max(1, viewHeight);
  if (share <= 0.11) {
    scalarBar_->SetHeight(0.11);
    scalarBar_->SetBarRatio(0.25);
    return;
  }
  // More room for the text, not a thicker bar over the chin.
  scalarBar_->SetHeight(share);
  scalarBar_->SetBarRatio(0.25 * 0.11 / share);
}

int HeadScene::scalarBarPixels(int viewHeight) const {
  return static_cast<int>(scalarBar_->GetHeight() * viewHeight);
}

void HeadScene::setScalarBarVisible(bool visible) {
  scalarBarWanted_ = visible;
  // The frequency bar explains frequencies only: kept or dropped has its legend.
  scalarBar_->SetVisibility(visible && hasModel_ && hasSelection_ && !membership_);
}

void HeadScene::setCamera(CameraPreset preset) {
  vtkCamera* camera = renderer_->GetActiveCamera();
  Eigen::Vector3d direction = front_;
  if (preset == CameraPreset::Left) direction = left_;
  if (preset == CameraPreset::Right) direction = -left_;
  const Eigen::Vector3d position = centre_ + direction * extent_ * 2.6;
  camera->SetFocalPoint(centre_.data());
  camera->SetPosition(position.data());
  camera->SetViewUp(up_.data());
  camera->SetViewAngle(30.0);
  renderer_->ResetCameraClippingRange();
}

void HeadScene::resetCamera() {
  setCamera(CameraPreset::Front);
}

Eigen::Vector2d HeadScene::project(int marker) const {
  const double* p = &markerPositions_(marker, 0);
  renderer_->SetWorldPoint(p[0], p[1], p[2], 1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  return {d[0], d[1]};
}

bool HeadScene::hidden(int marker) const {
  if (!meshActor_ || !mesh_) return false;
  // The ray from the camera to the marker: hidden when the scan is hit well before it (more
  // than a glyph's size: the marker sits on the surface it would hit itself).
  vtkCamera* camera = renderer_->GetActiveCamera();
  const Eigen::Vector3d eye(camera->GetPosition());
  const Eigen::Vector3d p = markerPositions_.row(marker).transpose();
  const double distance = (p - eye).norm();
  if (distance <= 0.0) return false;
  const Eigen::Vector3d direction = (p - eye) / distance;
  const double margin = 3.0 * markerRadius_;
  if (distance <= margin) return false;
  const Eigen::Vector3d end = p - direction * margin;
  if (!locator_) {
    locator_ = vtkSmartPointer<vtkCellLocator>::New();
    locator_->SetDataSet(mesh_);
    locator_->BuildLocator();
  }
  double t = 0.0, hit[3], parametric[3];
  int subId = 0;
  return locator_->IntersectWithLine(eye.data(), end.data(), 1e-6, t, hit, parametric, subId) != 0;
}

int HeadScene::pick(double x, double y, double maxPixels) const {
  std::vector<std::pair<double, int>> near;
  for (std::size_t m = 0; m < layout_.markers.size(); ++m) {
    if (!model_.placed[m]) continue;
    const double d = (project(static_cast<int>(m)) - Eigen::Vector2d(x, y)).norm();
    if (d <= maxPixels) near.push_back({d, static_cast<int>(m)});
  }
  std::sort(near.begin(), near.end());
  for (const auto& [d, m] : near)
    if (!hidden(m)) return m;
  return -1;
}

}  // namespace markerlab::gui
