#pragma once
// --figures from a markerlab-cli that links neither Qt nor VTK: the figures are drawn by
// markerlab-figures, a separate program installed beside markerlab-cli, run on the
// results.json just written. A headless run (a cluster node, a CI job) so never maps the GUI
// libraries, and a crash in the renderer cannot take the results with it: they are written
// before it starts.
#include <filesystem>
#include <string>
#include <vector>

namespace markerlab::cli {

// Throws InputError ("--figures: ...") when figures cannot be drawn here: markerlab-cli built
// without the GUI, no X display, no markerlab-figures beside markerlab-cli. Called before any
// work, so that an hour of analysis is not refused at its end.
void requireFigures();

// Throws FileError for the first figure of `actors` that exists in `folder` already.
void refuseExistingFigures(const std::vector<std::string>& actors,
                           const std::filesystem::path& folder);

// Runs markerlab-figures on `results` (replacing figures there: the caller has checked) with
// this program's stdout and stderr, and returns its exit status.
int drawFigures(const std::filesystem::path& results, bool quiet);

// The same for a designed layout's picture (`png`, OUT.head.png, and its .svg and .pdf).
void refuseExistingDesignFigures(const std::filesystem::path& png);

// Runs markerlab-figures --design on the layout just written, the actor's scans read from the
// study; returns its exit status.
int drawDesignFigures(const std::filesystem::path& layout, const std::filesystem::path& study,
                      const std::string& actor, bool quiet);

}  // namespace markerlab::cli
