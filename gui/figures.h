#pragma once
// The figures of an analysis without a window: the error chart and the head with the
// selection glyphs, as `markerlab-cli analyze --figures` writes them and as the GUI exports
// the head. Needs a QApplication (the chart) and an X display (VTK's OpenGL, offscreen).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/study/analysis.h"
#include "core/animation/head_model.h"
#include "core/study/study.h"

class vtkCamera;

namespace markerlab::gui {

class HeadScene;

// Renders the head offscreen at width x height, larger than any window if asked, with the
// frequencies and the stable set of `point` (nullptr: the bare head) and writes a PNG through
// a temporary file renamed into place. The camera is copied when given, else the front view.
// Throws std::runtime_error naming the file.
void renderHeadPng(const HeadModel& model, const Layout& layout, const ActorAnalysis* analysis,
                   const SweepPoint* point, const std::filesystem::path& path, int width,
                   int height, bool scalarBar, vtkCamera* camera = nullptr);
// The same with the scene set up by `configure` (a selection, highlighted markers, a camera
// preset), called after the model is set and before the picture is taken.
void renderHeadPng(const HeadModel& model, const Layout& layout,
                   const std::function<void(HeadScene&)>& configure,
                   const std::filesystem::path& path, int width, int height, bool scalarBar,
                   vtkCamera* camera = nullptr);

// What writeFigures writes into `folder`: per actor <actor>.curve.svg, .pdf, .png (every
// selector, the random band, the compared layouts), <actor>.head.png (the best set) and, for
// an actor with blendshapes, <actor>.shapes.svg, .pdf, .png (the best set's per-expression
// error); and curves.svg, .pdf, .png with every actor. For the check before a run that nothing
// would be overwritten.
std::vector<std::filesystem::path> figurePaths(const Study& study,
                                               const std::filesystem::path& folder);

// Writes the figures (creating a QApplication on the offscreen platform if there is none).
// Returns the files written.
std::vector<std::filesystem::path> writeFigures(const Study& study, const StudyAnalysis& analysis,
                                                const std::filesystem::path& folder);

// The height of the per-expression figure (one column wide) for that many shapes, in mm.
double shapeFigureHeightMm(int shapes);

// Why figures cannot be rendered here ("" if they can): VTK needs an X display.
std::string figuresUnavailableReason();

}  // namespace markerlab::gui
