#pragma once
// The figures of an analysis without a window: the error chart and the head with the
// selection glyphs, as markerlab-figures writes them (for `markerlab-cli --figures`) and as
// the GUI exports the head. Needs a QApplication (the chart) and an X display (VTK's OpenGL, offscreen).
// What the files are called, and the check for a display, are in figure_files.h (no Qt).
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

// Writes the figures (creating a QApplication on the offscreen platform if there is none):
// the files figure_files.h names for the analysis's actors (an actor without per-expression
// errors, a plain capture, has no .shapes files). Returns the files written.
std::vector<std::filesystem::path> writeFigures(const Study& study, const StudyAnalysis& analysis,
                                                const std::filesystem::path& folder);

// The height of the per-expression figure (one column wide) for that many shapes, in mm.
double shapeFigureHeightMm(int shapes);

}  // namespace markerlab::gui
