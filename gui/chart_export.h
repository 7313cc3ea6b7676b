#pragma once
// A QChart as a figure for a paper: SVG and PDF as vectors (text stays text, fonts embedded
// by Qt's PDF engine), PNG at a chosen DPI, each at a physical size in mm. The chart is laid
// out at that size with 1 px = 1/134 in (so the screen's 9-10 pt text prints at ~7 pt), then
// drawn scaled onto the device; afterwards it gets its old size and title back.
//
// Every export writes a temporary file next to the target and renames it into place
// (QSaveFile), so a failure never leaves half a figure; a failure throws std::runtime_error
// whose message names the file. Works headless (QT_QPA_PLATFORM=offscreen) once a
// QApplication exists, and for a chart in a view as well as for one in no scene at all.
#include <QString>

class QChart;

namespace markerlab::gui {

// One journal column.
inline constexpr double kFigureWidthMm = 85.0;
inline constexpr double kFigureHeightMm = 65.0;
inline constexpr int kFigureDpi = 300;

// Series with this dynamic property set to true (e.g. the chart's selection ring) are left
// out of exported figures.
inline constexpr char kExportHiddenProperty[] = "markerlabExportHidden";

// `title` is shown above the plot for the export only ("" for none: a caption usually
// carries it). The SVG and PDF also carry it as their document title.
void exportChartSvg(QChart* chart, const QString& path, double widthMm = kFigureWidthMm,
                    double heightMm = kFigureHeightMm, const QString& title = {});
void exportChartPdf(QChart* chart, const QString& path, double widthMm = kFigureWidthMm,
                    double heightMm = kFigureHeightMm, const QString& title = {});
// round(widthMm / 25.4 * dpi) x round(heightMm / 25.4 * dpi) pixels, the DPI stored in the file.
void exportChartPng(QChart* chart, const QString& path, double widthMm = kFigureWidthMm,
                    double heightMm = kFigureHeightMm, int dpi = kFigureDpi,
                    const QString& title = {});

}  // namespace markerlab::gui
