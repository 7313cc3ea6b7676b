#include "design_io.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "atomic_file.h"
#include "csv_writer.h"
#include "file_error.h"
#include "json_util.h"
#include "layout_io.h"
#include "weights_csv.h"

namespace markerlab {

namespace fs = std::filesystem;
using json_util::Json;

namespace {

double micrometres(double mm) { return std::round(mm * 1000.0) / 1000.0; }

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

const char* roleName(MarkerRole role) { return role == MarkerRole::Head ? "head" : "face"; }

std::string sideName(const DesignedMarker& m) { return m.side.empty() ? "mid" : m.side; }

}  // namespace

DesignOutputPaths designOutputPaths(const fs::path& layout) {
  std::string stem = layout.filename().string();
  const std::string suffix = ".layout.json";
  if (stem.size() > suffix.size() && stem.ends_with(suffix))
    stem.resize(stem.size() - suffix.size());
  else
    stem = layout.stem().string();
  const fs::path folder = layout.parent_path();
  return {layout, folder / (stem + ".table.csv"), folder / (stem + ".table.md"),
          folder / (stem + ".report.json"), folder / (stem + ".head.png")};
}

std::string designedLayoutJson(const LayoutDesign& design) {
  Json j = Json::parse(layoutToJson(toLayout(design)));
  for (std::size_t i = 0; i < design.markers.size(); ++i) {
    const DesignedMarker& m = design.markers[i];
    if (!m.vertex) continue;
    j["markers"][i]["position"] = {micrometres(m.positionMm.x()), micrometres(m.positionMm.y()),
                                   micrometres(m.positionMm.z())};
  }
  return j.dump(2) + "\n";
}

std::string designTableCsv(const LayoutDesign& design) {
  std::string out = csvRow({"number", "name", "role", "side", "x_mm", "y_mm", "z_mm",
                            "nearest_landmark", "landmark_distance_mm", "vertex", "kept"});
  for (const DesignedMarker& m : design.markers) {
    const bool placed = m.vertex.has_value();
    out += csvRow({std::to_string(m.number), m.name, roleName(m.role), sideName(m),
                   placed ? fixed(m.positionMm.x(), 1) : "", placed ? fixed(m.positionMm.y(), 1) : "",
                   placed ? fixed(m.positionMm.z(), 1) : "", m.landmark.text,
                   placed && !m.landmark.text.empty() ? fixed(m.landmark.distanceMm, 1) : "",
                   placed ? std::to_string(*m.vertex) : "", m.kept ? "yes" : "no"});
  }
  return out;
}

std::string designTableMarkdown(const LayoutDesign& design, const std::string& title) {
  std::ostringstream s;
  s << "# " << title << "\n\n"
    << "Positions on the neutral scan (mm, the scan's axes). Head markers first, then the face "
       "from the top down; the numbers are those of the picture.\n\n"
    << "| # | name | role | side | position (mm) | nearest landmark | vertex |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const DesignedMarker& m : design.markers) {
    s << "| " << m.number << " | " << m.name << (m.kept ? " (kept)" : "") << " | "
      << roleName(m.role) << " | " << sideName(m) << " | ";
    if (m.vertex)
      s << "(" << fixed(m.positionMm.x(), 1) << ", " << fixed(m.positionMm.y(), 1) << ", "
        << fixed(m.positionMm.z(), 1) << ") | " << m.landmark.text << " | " << *m.vertex;
    else
      s << "(not on the scan) |  | ";
    s << " |\n";
  }
  return s.str();
}

std::string designReportJson(const LayoutDesign& d, const DesignReportContext& c) {
  Json j;
  j["format"] = "markerlab-design-report";
  j["version"] = 1;
  j["tool"] = c.tool;
  j["study"] = c.study;
  j["actor"] = c.actor;
  j["parameters"] = {{"markers", c.maxFaceMarkers}, {"noise_mm", c.noiseMm},
                     {"min_spacing_mm", c.minSpacingMm}, {"min_motion_mm", c.minMotionMm},
                     {"seed", c.seed}};
  int face = 0, head = 0;
  for (const DesignedMarker& m : d.markers) (m.role == MarkerRole::Face ? face : head)++;
  j["face_markers"] = face;
  j["head_markers"] = head;
  j["candidates"] = {{"vertices_eligible", d.candidates.eligibleVertices},
                     {"sites", d.candidateSites},
                     {"units", d.candidateUnits},
                     {"units_after_thinning", d.unitsAfterThinning}};
  j["chosen_on"] = {{"weights", c.weightsSource}, {"frames", d.framesChosenOn},
                    {"mse", d.mse}, {"rmse", std::sqrt(d.mse)}};
  j["held_out"] = {{"weights", c.heldOutSource}, {"frames", d.framesHeldOut},
                   {"mse", d.mseHeldout}, {"rmse", std::sqrt(d.mseHeldout)}};
  Json shapes = Json::object();
  for (std::size_t s = 0; s < c.shapeNames.size() && s < d.shapeRmseHeldout.size(); ++s)
    shapes[c.shapeNames[s]] = d.shapeRmseHeldout[s];
  j["held_out"]["shape_rmse"] = shapes;
  j["unconstrained_closed_form_mse"] = d.closedFormMse;
  j["selector"] = {{"name", d.selector},
                   {"rule", d.selectorAsked ? "asked (--selector)" : "the lower held-out error"}};
  Json selectors = Json::array();
  for (const SelectorDesign& s : d.selectors) {
    Json e = {{"name", s.selector},
              {"face_markers", s.set.vertices.size()},
              {"mse", s.set.mse},
              {"rmse", std::sqrt(s.set.mse)},
              {"mse_held_out", s.set.mseHeldout},
              {"rmse_held_out", std::sqrt(s.set.mseHeldout)}};
    if (s.selector == "pfa") e["k"] = s.k, e["principal_components"] = s.q;
    selectors.push_back(e);
  }
  j["selectors"] = selectors;
  if (d.randomDraws > 0)
    j["random"] = {{"draws", d.randomDraws}, {"mse_median", d.randomMedianMse},
                   {"mse_p10", d.randomP10Mse}, {"percentile", d.randomPercentile}};
  return j.dump(2) + "\n";
}

void writeDesign(const DesignOutputPaths& paths, const LayoutDesign& design,
                 const DesignReportContext& context, bool overwrite) {
  for (const fs::path& p : {paths.layout, paths.tableCsv, paths.tableMarkdown, paths.report})
    if (!overwrite && fs::exists(p))
      throw FileError(p, "", "exists already; choose another name or pass --force");
  if (!paths.layout.parent_path().empty()) fs::create_directories(paths.layout.parent_path());
  writeFileAtomically(paths.layout, designedLayoutJson(design));
  writeFileAtomically(paths.tableCsv, designTableCsv(design));
  writeFileAtomically(paths.tableMarkdown,
                      designTableMarkdown(design, "Marker layout for actor " + context.actor));
  writeFileAtomically(paths.report, designReportJson(design, context));
}

Eigen::MatrixXd readWeightsForShapes(const fs::path& path,
                                     const std::vector<std::string>& shapeNames) {
  const WeightTable table = readWeightsCsv(path);
  for (const std::string& name : table.shapeNames)
    if (std::find(shapeNames.begin(), shapeNames.end(), name) == shapeNames.end())
      throw FileError(path, "header",
                      "shape '" + name + "' is not among the actor's " +
                          std::to_string(shapeNames.size()) + " scan shapes");
  Eigen::MatrixXd w(table.values.rows(), static_cast<Eigen::Index>(shapeNames.size()));
  for (std::size_t s = 0; s < shapeNames.size(); ++s) {
    const int column = table.shapeIndex(shapeNames[s]);
    if (column < 0)
      throw FileError(path, "header",
                      "no column for the scan shape '" + shapeNames[s] + "' (" +
                          std::to_string(table.shapeNames.size()) + " columns for " +
                          std::to_string(shapeNames.size()) + " shapes)");
    w.col(static_cast<Eigen::Index>(s)) = table.values.col(column);
  }
  if (w.rows() == 0) throw FileError(path, "", "no frames");
  return w;
}

}  // namespace markerlab
