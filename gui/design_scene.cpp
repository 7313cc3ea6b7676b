#include "design_scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <limits>

#include "head_scene.h"

namespace markerlab::gui {

DesignScene::DesignScene(vtkRenderer* renderer)
    : renderer_(renderer), head_(std::make_unique<HeadScene>(renderer)) {
  head_->setScalarBarVisible(false);  // the colour marks the chosen sites, not a frequency
}

DesignScene::~DesignScene() {
  if (candidateActor_) renderer_->RemoveActor(candidateActor_);
}

void DesignScene::show(const Scans& scans, const Layout& layout, bool resetCamera) {
  scans_ = &scans;
  layout_ = layout;
  HeadModel model;
  model.hasScan = true;
  model.neutral = scans.neutral;
  model.triangles = scans.triangles;
  model.markers = MarkerRestMm::Constant(static_cast<Eigen::Index>(layout.markers.size()), 3,
                                         std::numeric_limits<double>::quiet_NaN());
  model.placed.assign(layout.markers.size(), 0);
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    const auto& v = layout.markers[m].vertex;
    if (!v || *v < 0 || *v >= scans.vertexCount()) continue;
    model.markers.row(static_cast<Eigen::Index>(m)) = scans.neutral.row(*v);
    model.placed[m] = 1;
  }
  // setModel points the camera at the front; a slider step keeps the user's view.
  vtkSmartPointer<vtkCamera> camera;
  if (!resetCamera && head_->hasModel()) {
    camera = vtkSmartPointer<vtkCamera>::New();
    camera->DeepCopy(renderer_->GetActiveCamera());
  }
  head_->setModel(model, layout);
  // Every chosen face site at the top of the colour map, without the frequency's cage.
  std::vector<double> chosen(layout.markers.size(), 0.0);
  for (std::size_t m = 0; m < layout.markers.size(); ++m)
    chosen[m] = layout.markers[m].role == MarkerRole::Face ? 1.0 : 0.0;
  head_->setSelection(chosen, std::vector<char>(layout.markers.size(), 0));
  head_->setScalarBarVisible(false);
  if (camera) renderer_->GetActiveCamera()->DeepCopy(camera);
  setCandidates(candidates_);
}

void DesignScene::setCandidates(const std::vector<int>& vertices) {
  candidates_ = vertices;
  if (candidateActor_) renderer_->RemoveActor(candidateActor_);
  candidateActor_ = nullptr;
  if (!scans_ || vertices.empty()) return;
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  for (int v : vertices) {
    if (v < 0 || v >= scans_->vertexCount()) continue;
    const vtkIdType id = points->InsertNextPoint(scans_->neutral(v, 0), scans_->neutral(v, 1),
                                                 scans_->neutral(v, 2));
    cells->InsertNextCell(1, &id);
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetVerts(cells);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  candidateActor_ = vtkSmartPointer<vtkActor>::New();
  candidateActor_->SetMapper(mapper);
  candidateActor_->GetProperty()->SetColor(0.45, 0.45, 0.45);
  candidateActor_->GetProperty()->SetPointSize(4.0);
  candidateActor_->GetProperty()->SetRenderPointsAsSpheres(true);
  candidateActor_->GetProperty()->LightingOff();
  renderer_->AddActor(candidateActor_);
}

void DesignScene::clear() {
  head_->clearModel();
  candidates_.clear();
  setCandidates({});
  scans_ = nullptr;
  layout_ = Layout{};
}

std::vector<int> DesignScene::faceVertices() const {
  std::vector<int> out;
  for (const LayoutMarker& m : layout_.markers)
    if (m.role == MarkerRole::Face && m.vertex) out.push_back(*m.vertex);
  return out;
}

Eigen::Vector2d DesignScene::project(int marker) const {
  const auto& v = layout_.markers.at(static_cast<std::size_t>(marker)).vertex;
  if (!scans_ || !v || *v < 0 || *v >= scans_->vertexCount())
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  renderer_->SetWorldPoint(scans_->neutral(*v, 0), scans_->neutral(*v, 1), scans_->neutral(*v, 2),
                           1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  return {d[0], d[1]};
}

}  // namespace markerlab::gui
