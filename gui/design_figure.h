#pragma once
// The picture of a designed layout (markerlab-cli design --figures, drawn by
// markerlab-figures): the neutral scan from the right, the front and the left, the chosen
// sites coloured, head markers
// grey, every marker numbered as the printable table's rows are (the layout's order, 1..).
// PNG, and SVG and PDF with the numbers as text over the rendered head.
#include <QImage>
#include <QPainter>
#include <filesystem>
#include <vector>

#include "core/animation/scans.h"
#include "core/capture/layout.h"

namespace markerlab::gui {

class DesignScene;

// Three views side by side (the actor's right, the front, the left), each a third as wide.
inline constexpr int kDesignFigureWidth = 2400, kDesignFigureHeight = 1000;

// The front view alone, rendered offscreen (an X display is needed, figures.h); `candidates`:
// vertices drawn as grey points (empty: none); `numbers`: the markers' numbers at their sites.
QImage renderDesignImage(const Scans& scans, const Layout& layout,
                         const std::vector<int>& candidates, int width, int height, bool numbers);

// Layout marker m's number at its site, m + 1, dark on a white halo, for a picture of `scene`
// `height` pixels high (the scene's display coordinates, origin bottom left); markers with
// visible[m] == 0 (hidden behind the head) are left out.
void paintMarkerNumbers(QPainter& painter, const DesignScene& scene,
                        const std::vector<char>& visible, int height, double fontPixels);

// Writes designFigureFiles(png): the three views, every marker numbered where it is seen, as
// PNG (kDesignFigureWidth x kDesignFigureHeight, 300 dpi) and .svg and .pdf, each through a
// temporary file renamed into place; returns the files. Throws std::runtime_error naming a file
// that cannot be written.
std::vector<std::filesystem::path> writeDesignFigures(const Scans& scans, const Layout& layout,
                                                      const std::filesystem::path& png);

}  // namespace markerlab::gui
