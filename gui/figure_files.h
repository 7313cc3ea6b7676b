#pragma once
// Which files the figures of an analysis are, and what rendering them needs, without Qt or
// VTK: markerlab-cli checks both before an hour of analysis, and it must not load the GUI
// libraries to do so (only markerlab-figures, which draws them, links those).
#include <filesystem>
#include <string>
#include <vector>

namespace markerlab::gui {

// A file name from an actor's name: letters, digits, '-' and '_' kept, the rest '_'.
std::string figureStem(const std::string& actor);

// What writeFigures writes into `folder` for these actors: per actor <actor>.curve.svg, .pdf,
// .png (every selector, the random band, the compared layouts), <actor>.head.png (the best
// set), <actor>.shapes.svg, .pdf, .png (the best set's per-expression error), and curves.svg,
// .pdf, .png with every actor. A plain capture has no blendshapes and gets no .shapes files,
// but they are listed for every actor: the check before a run knows only the names, and so
// never lets one be overwritten.
std::vector<std::filesystem::path> figureFiles(const std::vector<std::string>& actors,
                                               const std::filesystem::path& folder);

// The picture of a designed layout: `png` (OUT.head.png) and the .svg and .pdf beside it.
std::vector<std::filesystem::path> designFigureFiles(const std::filesystem::path& png);

// Why figures cannot be rendered here ("" if they can): VTK needs an X display.
std::string figuresUnavailableReason();

}  // namespace markerlab::gui
