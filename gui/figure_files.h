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
// .png and <actor>.head.png (the best set), and curves.svg, .pdf, .png with every actor.
std::vector<std::filesystem::path> figureFiles(const std::vector<std::string>& actors,
                                               const std::filesystem::path& folder);

// Why figures cannot be rendered here ("" if they can): VTK needs an X display.
std::string figuresUnavailableReason();

}  // namespace markerlab::gui
