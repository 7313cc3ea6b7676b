#pragma once
// What `markerlab-cli design` writes (formats.md, "Designed layouts"): the layout with
// `vertex` and `position` for every marker, the printable table a technician places markers
// from (CSV and Markdown), and the report of the expected weight error (JSON).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/design/layout_design.h"

namespace markerlab {

// OUT.layout.json -> OUT.table.csv, OUT.table.md, OUT.report.json (beside it; a name without
// ".layout.json" keeps its stem).
struct DesignOutputPaths {
  std::filesystem::path layout, tableCsv, tableMarkdown, report, picture;
};
DesignOutputPaths designOutputPaths(const std::filesystem::path& layout);

std::string designedLayoutJson(const LayoutDesign& design);   // positions with 3 decimals (um)
std::string designTableCsv(const LayoutDesign& design);       // number,name,role,side,x,y,z,...
std::string designTableMarkdown(const LayoutDesign& design, const std::string& title);

struct DesignReportContext {
  std::string tool, study, actor, weightsSource, heldOutSource;
  int maxFaceMarkers = 0;
  double noiseMm = 0.0, minSpacingMm = 0.0, minMotionMm = 0.0;
  unsigned long long seed = 0;
  std::vector<std::string> shapeNames;
};
std::string designReportJson(const LayoutDesign& design, const DesignReportContext& context);

// Writes the layout, both tables and the report atomically; refuses (FileError) before writing
// anything when one of them exists and `overwrite` is false.
void writeDesign(const DesignOutputPaths& paths, const LayoutDesign& design,
                 const DesignReportContext& context, bool overwrite);

// A weights CSV as frames x shapes in `shapeNames` order. Throws FileError naming the file when
// a shape of the scans has no column or a column names a shape the scans do not have.
Eigen::MatrixXd readWeightsForShapes(const std::filesystem::path& path,
                                     const std::vector<std::string>& shapeNames);

}  // namespace markerlab
