#include "figure_files.h"

#include <cctype>
#include <cstdlib>

namespace markerlab::gui {

std::string figureStem(const std::string& actor) {
  std::string out;
  for (unsigned char c : actor) out += std::isalnum(c) || c == '-' || c == '_' ? char(c) : '_';
  return out.empty() ? "actor" : out;
}

std::vector<std::filesystem::path> figureFiles(const std::vector<std::string>& actors,
                                               const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> out;
  for (const std::string& a : actors)
    for (const char* suffix : {".curve.svg", ".curve.pdf", ".curve.png", ".head.png",
                               ".shapes.svg", ".shapes.pdf", ".shapes.png"})
      out.push_back(folder / (figureStem(a) + suffix));
  for (const char* name : {"curves.svg", "curves.pdf", "curves.png"}) out.push_back(folder / name);
  return out;
}

std::vector<std::filesystem::path> designFigureFiles(const std::filesystem::path& png) {
  std::filesystem::path svg = png, pdf = png;
  return {png, svg.replace_extension(".svg"), pdf.replace_extension(".pdf")};
}

std::string figuresUnavailableReason() {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
    return "the head figure is rendered with OpenGL and needs an X display, but $DISPLAY is not "
           "set (run under xvfb-run -a)";
  return "";
}

}  // namespace markerlab::gui
