#pragma once
// What the marker glyphs of a head view mean, as a line of rich text under the view: the
// colours and the cages are not self-explanatory, and the head before an analysis must not
// be read as a result.
#include <QString>

namespace markerlab::gui {

enum class GlyphLegend {
  Frequencies,     // the main head after an analysis: colour and size by selection frequency
  BeforeAnalysis,  // the main head before one: plain markers
  CompleteHead,    // the comparison's left head: every face marker used
  SelectedHead,    // its right head: the compared set caged, the others left out
  KeptDropped,     // the main head with a set that has no frequencies: kept or dropped
};

QString glyphLegendHtml(GlyphLegend which);

}  // namespace markerlab::gui
