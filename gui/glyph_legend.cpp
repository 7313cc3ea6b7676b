#include "gui/glyph_legend.h"

namespace markerlab::gui {

namespace {

// A coloured disc of the glyph's colour, then its meaning.
QString swatch(const char* colour, const QString& meaning, bool outline = false) {
  return QString("<span style='color:%1;font-size:large'>%2</span>&nbsp;%3")
      .arg(colour, outline ? "&#9711;" : "&#9679;", meaning);
}

}  // namespace

QString glyphLegendHtml(GlyphLegend which) {
  const QString grey = swatch("#8c8c8c", "head marker (reference)");
  const QString sep = " &nbsp; ";
  switch (which) {
    case GlyphLegend::Frequencies:
      return swatch("#440154", "rarely") + " &#8230; " +
             swatch("#fde725", "often selected at this k (colour and size)") + sep +
             swatch("#000000", "cage: most stable set", true) + sep + grey;
    case GlyphLegend::BeforeAnalysis:
      return "<span style='color:#606060;font-size:large'>&#9675;</span>&nbsp;face marker "
             "(not analysed yet: Analysis › Run)" +
             sep + grey;
    case GlyphLegend::CompleteHead:
      return "Complete set: " + swatch("#fde725", "every face marker used") + sep + grey;
    case GlyphLegend::KeptDropped:
      return swatch("#0072b2", "kept (caged)") + sep +
             "<span style='color:#606060;font-size:large'>&#9675;</span>&nbsp;dropped (small, "
             "white)" +
             sep + grey;
    case GlyphLegend::SelectedHead:
      return "Selected set: " + swatch("#000000", "caged: in the set", true) + sep +
             swatch("#440154", "left out") + sep + grey;
  }
  return {};
}

}  // namespace markerlab::gui
