#include "curve_chart.h"

#include <QAreaSeries>
#include <QChartView>
#include <QCursor>
#include <QLegend>
#include <QLegendMarker>
#include <QLineF>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QMouseEvent>
#include <QPen>
#include <QScatterSeries>
#include <QToolTip>
#include <QValueAxis>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "chart_export.h"
#include "gui/chart_view.h"
#include "nice_axis.h"

namespace markerlab::gui {
namespace {

// Okabe & Ito's colour-blind-safe palette without its black, which the best rings use;
// yellow last because it is the weakest on white paper. Colour tells the actor.
constexpr std::array<QRgb, 7> kPalette = {0x0072B2, 0xD55E00, 0x009E73, 0xE69F00,
                                          0xCC79A7, 0x56B4E9, 0xF0E442};
const QColor kKeyGrey(0x44, 0x44, 0x44);

// Shape and dash tell the selector, so that greyscale prints and overlapping actors still
// read: PFA, the poster's, solid with circles.
struct SelectorStyle {
  QScatterSeries::MarkerShape shape;
  Qt::PenStyle dash;
  double size;
};
SelectorStyle styleOf(const SelectorCurve& s) {
  if (s.compared()) return {QScatterSeries::MarkerShapeStar, Qt::NoPen, 13.0};
  if (s.selector == kPfa) return {QScatterSeries::MarkerShapeCircle, Qt::SolidLine, 8.0};
  if (s.selector == "greedy") return {QScatterSeries::MarkerShapeRectangle, Qt::DashLine, 7.0};
  if (s.selector == kEdited) return {QScatterSeries::MarkerShapePentagon, Qt::NoPen, 13.0};
  if (s.selector == "consensus")
    return {QScatterSeries::MarkerShapeTriangle, Qt::DashDotLine, 9.0};
  return {QScatterSeries::MarkerShapeRotatedRectangle, Qt::DotLine, 9.0};
}

constexpr double kBestRingSize = 17.0;
constexpr double kSelectionRingSize = 25.0;
// How far (px) from a point the pointer still hovers or clicks it.
constexpr double kPickRadiusPx = 12.0;

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

void showInLegend(QChart* chart, QAbstractSeries* series, bool shown) {
  for (QLegendMarker* m : chart->legend()->markers(series)) m->setVisible(shown);
}

QScatterSeries* makeRing(double size, const QPen& pen) {
  auto* ring = new QScatterSeries;
  ring->setMarkerShape(QScatterSeries::MarkerShapeCircle);
  ring->setMarkerSize(size);
  ring->setBrush(Qt::NoBrush);  // hollow: the actor's point stays visible inside
  ring->setPen(pen);
  return ring;
}

}  // namespace

CurveChart::CurveChart(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<ChartSet>();
  chart_ = new QChart;
  // Animations would move points after setCurve returns, which breaks picking and exports.
  chart_->setAnimationOptions(QChart::NoAnimation);
  chart_->setBackgroundRoundness(0);
  chart_->setMargins(QMargins(4, 4, 4, 4));
  chart_->legend()->setAlignment(Qt::AlignTop);
  chart_->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);
  // Actors, selectors, the band and the best ring share one row in a journal column: a
  // smaller font, or Qt elides every entry to "...".
  QFont legendFont = chart_->legend()->font();
  legendFont.setPointSizeF(legendFont.pointSizeF() * 0.85);
  chart_->legend()->setFont(legendFont);

  auto* x = new QValueAxis;
  x->setLabelFormat(QStringLiteral("%d"));
  x->setTickType(QValueAxis::TicksDynamic);
  x->setTickAnchor(0.0);
  chart_->addAxis(x, Qt::AlignBottom);
  x_ = x;
  for (int side = 0; side < 2; ++side) {
    auto* linear = new QValueAxis;
    linear->setLabelFormat(QStringLiteral("%g"));
    linear->setTickType(QValueAxis::TicksDynamic);
    linear->setTickAnchor(0.0);
    auto* log = new QLogValueAxis;
    log->setBase(10.0);
    log->setLabelFormat(QStringLiteral("%g"));
    log->setMinorTickCount(8);
    // Positive from the start: a series attached to a log axis whose range holds 0 makes Qt
    // Charts warn "Logarithms of zero and negative values are undefined" once per series.
    log->setRange(1e-3, 1.0);
    y_[side][0] = linear;
    y_[side][1] = log;
    for (QAbstractAxis* axis : y_[side]) {
      chart_->addAxis(axis, side == 0 ? Qt::AlignLeft : Qt::AlignRight);
      axis->setVisible(false);
    }
  }

  // The band's legend entry: a shaded square, named short. Qt Charts gives every legend entry
  // the same width and elides what does not fit ("random ban..." with three actors in a
  // journal column); the hover text and the guide say it is the 10th to 90th percentile.
  bandKey_ = new QScatterSeries;
  bandKey_->setName(QStringLiteral("random"));
  bandKey_->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
  bandKey_->setMarkerSize(11.0);
  bandKey_->setColor(QColor(0, 0, 0, 45));
  bandKey_->setBorderColor(QColor(0, 0, 0, 90));
  chart_->addSeries(bandKey_);
  attachBoth(bandKey_, y_[0][0]);

  selectionRing_ = makeRing(kSelectionRingSize, QPen(kKeyGrey, 1.5, Qt::DashLine));
  selectionRing_->setName(QStringLiteral("Selected"));
  // An interactive highlight, not part of a figure for a paper.
  selectionRing_->setProperty(kExportHiddenProperty, true);
  chart_->addSeries(selectionRing_);
  attachBoth(selectionRing_, y_[0][0]);
  showInLegend(chart_, selectionRing_, false);

  // Picking is ours, over every series at once: a series' own clicked signal goes to the one
  // drawn on top, which misses where curves overlap.
  view_ = fillWithChartView(this, chart_);
  refresh();
}

CurveChart::~CurveChart() {
  view_->viewport()->removeEventFilter(this);
}

int CurveChart::indexOf(const QString& actor) const {
  for (std::size_t i = 0; i < curves_.size(); ++i)
    if (curves_[i].actor == actor) return static_cast<int>(i);
  return -1;
}

void CurveChart::attachBoth(QAbstractSeries* s, QAbstractAxis* y) {
  bool hasX = false, hasY = false;
  // The y axis first: a series that switches between linear and log keeps a domain whose
  // range is already the new axis', never a log domain holding 0.
  for (QAbstractAxis* axis : s->attachedAxes()) {
    if (axis == x_) hasX = true;
    if (axis == y) hasY = true;
    if (axis->orientation() == Qt::Vertical && axis != y) s->detachAxis(axis);
  }
  if (!hasY) s->attachAxis(y);
  if (!hasX) s->attachAxis(x_);
}

QScatterSeries* CurveChart::legendKeyFor(const SelectorCurve& curve) {
  const QString key = curve.compared() ? QStringLiteral("compared") : curve.selector;
  for (const auto& [name, series] : selectorKeys_)
    if (name == key) return series;
  // An empty series whose legend entry shows the selector's shape in grey, once for all actors.
  const SelectorStyle style = styleOf(curve);
  auto* series = new QScatterSeries;
  series->setName(curve.compared() ? QStringLiteral("compared layout") : curve.label());
  series->setMarkerShape(style.shape);
  series->setMarkerSize(style.size);
  series->setColor(kKeyGrey);
  series->setBorderColor(kKeyGrey);
  chart_->addSeries(series);
  attachBoth(series, y_[0][log_ ? 1 : 0]);
  selectorKeys_.emplace_back(key, series);
  return series;
}

CurveChart::ShownSelector CurveChart::makeSelector(std::size_t slot, const SelectorCurve& curve) {
  const QColor colour(kPalette[slot % kPalette.size()]);
  const SelectorStyle style = styleOf(curve);
  ShownSelector s;
  s.selector = curve.selector;
  if (!curve.compared()) {
    s.line = new QLineSeries;
    s.line->setPen(QPen(colour, curve.selector == kPfa ? 2.0 : 1.5, style.dash));
    chart_->addSeries(s.line);
    showInLegend(chart_, s.line, false);
  }
  s.points = new QScatterSeries;
  s.points->setMarkerShape(style.shape);
  s.points->setMarkerSize(style.size);
  s.points->setColor(colour);
  s.points->setBorderColor(curve.compared() ? Qt::black : colour);
  if (curve.compared()) {  // labelled with the layout's file name
    s.points->setPointLabelsFormat(curve.label());
    s.points->setPointLabelsVisible(true);
    s.points->setPointLabelsColor(colour.darker(130));
    s.points->setPointLabelsClipping(false);
  }
  chart_->addSeries(s.points);
  showInLegend(chart_, s.points, false);  // the selector's key and the actor's key say it all
  legendKeyFor(curve);
  return s;
}

CurveChart::Shown CurveChart::makeShown(std::size_t slot) {
  const QColor colour(kPalette[slot % kPalette.size()]);
  Shown s;
  s.key = new QLineSeries;
  QPen pen(colour, 2.0);
  // Past the palette's end the colours repeat: the second round is dashed.
  if (slot >= kPalette.size()) pen.setStyle(Qt::DashLine);
  s.key->setPen(pen);
  chart_->addSeries(s.key);
  auto* upper = new QLineSeries;
  auto* lower = new QLineSeries;
  s.band = new QAreaSeries(upper, lower);
  upper->setParent(s.band);  // deleted with the area whether or not Qt Charts does it
  lower->setParent(s.band);
  QColor fill = colour;
  fill.setAlphaF(0.16);
  s.band->setBrush(fill);
  QColor edge = colour;
  edge.setAlphaF(0.35);
  s.band->setPen(QPen(edge, 0.8));
  s.band->setName(QStringLiteral("random band"));
  chart_->addSeries(s.band);
  s.median = new QLineSeries;
  s.median->setPen(QPen(colour.lighter(115), 1.2, Qt::DotLine));
  s.median->setName(QStringLiteral("random median"));
  chart_->addSeries(s.median);
  s.ring = makeRing(kBestRingSize, QPen(Qt::black, 2.0));
  s.ring->setName(QStringLiteral("Best set"));
  chart_->addSeries(s.ring);
  return s;
}

void CurveChart::dropSeries(QAbstractSeries* series) {
  if (!series) return;
  chart_->removeSeries(series);
  series->disconnect(this);
  // Later: this may run inside a slot of setClicked, while the click is being handled.
  series->deleteLater();
}

void CurveChart::dropShown(Shown& s) {
  for (QAbstractSeries* series : seriesOf(s)) dropSeries(series);
  s = Shown{};
}

std::vector<QAbstractSeries*> CurveChart::seriesOf(const Shown& s) const {
  std::vector<QAbstractSeries*> out{s.key, s.band, s.median, s.ring};
  for (const ShownSelector& sel : s.selectors) {
    if (sel.line) out.push_back(sel.line);
    out.push_back(sel.points);
  }
  return out;
}

// The actor's selector series follow its curve: kept where the selector stays, made for a new
// one, dropped for one that is gone.
void CurveChart::syncSelectors(std::size_t a) {
  std::vector<ShownSelector> next;
  std::vector<ShownSelector>& old = shown_[a].selectors;
  for (const SelectorCurve& c : curves_[a].selectors) {
    auto it = std::find_if(old.begin(), old.end(),
                           [&](const ShownSelector& s) { return s.selector == c.selector; });
    if (it != old.end()) {
      next.push_back(*it);
      old.erase(it);
    } else {
      next.push_back(makeSelector(colourSlot_[a], c));
    }
  }
  for (ShownSelector& gone : old) {
    dropSeries(gone.line);
    dropSeries(gone.points);
  }
  old = std::move(next);
}

void CurveChart::setCurve(const ActorCurve& curve) {
  int a = indexOf(curve.actor);
  if (a >= 0) {
    curves_[a] = curve;
  } else {
    curves_.push_back(curve);
    colourSlot_.push_back(nextColourSlot_);
    shown_.push_back(makeShown(nextColourSlot_++));
    a = static_cast<int>(curves_.size()) - 1;
  }
  syncSelectors(static_cast<std::size_t>(a));
  refresh();
}

void CurveChart::removeCurve(const QString& actor) {
  const int a = indexOf(actor);
  if (a < 0) return;
  dropShown(shown_[a]);
  curves_.erase(curves_.begin() + a);
  colourSlot_.erase(colourSlot_.begin() + a);
  shown_.erase(shown_.begin() + a);
  refresh();
}

void CurveChart::clear() {
  for (Shown& s : shown_) dropShown(s);
  shown_.clear();
  curves_.clear();
  colourSlot_.clear();
  nextColourSlot_ = 0;
  selected_ = {};
  refresh();
}

void CurveChart::setEmptyMetric(bool reconstruction) {
  emptyReconstruction_ = reconstruction;
  refresh();
}

void CurveChart::setXAxis(XAxis axis) {
  if (axis == xAxis_) return;
  xAxis_ = axis;
  refresh();
}

void CurveChart::setLogarithmic(bool log) {
  if (log == log_) return;
  log_ = log;
  refresh();
}

void CurveChart::setHeldOut(bool heldOut) {
  if (heldOut == heldOut_) return;
  heldOut_ = heldOut;
  refresh();
}

void CurveChart::setSelected(const ChartSet& set) {
  selected_ = set;
  updateSelectionRing();
}

void CurveChart::setSelected(const QString& actor, int k) {
  ChartSet set{actor, kPfa, -1, k};
  if (const int a = indexOf(actor); a >= 0)
    if (const SelectorCurve* pfa = curves_[a].selector(kPfa))
      for (const ChartPoint& p : pfa->points)
        if (p.k == k) set.count = p.count;
  setSelected(set);
}

bool CurveChart::plottable(const ChartPoint& p, const QString& selector) const {
  if (xAxis_ == XAxis::K && selector != kPfa) return false;  // only PFA has a k
  const double e = yOf(p);
  return std::isfinite(e) && (!log_ || e > 0.0);
}

double CurveChart::xOf(const ChartPoint& p) const {
  return xAxis_ == XAxis::Markers ? p.count : p.k;
}

int CurveChart::seriesCount() const {
  return static_cast<int>(curves_.size());
}

int CurveChart::pointCount(const QString& actor, const QString& selector) const {
  const int a = indexOf(actor);
  if (a < 0) return 0;
  for (const ShownSelector& s : shown_[a].selectors)
    if (s.selector == selector) return static_cast<int>(s.plotted.size());
  return 0;
}

int CurveChart::bandPointCount(const QString& actor) const {
  const int a = indexOf(actor);
  return a < 0 ? 0 : static_cast<int>(shown_[a].bandPlotted.size());
}

QPointF CurveChart::pointValue(const QString& actor, int i, const QString& selector) const {
  const int a = indexOf(actor);
  if (a < 0) return {nan(), nan()};
  const SelectorCurve* s = curves_[a].selector(selector);
  if (!s || i < 0 || i >= static_cast<int>(s->points.size()) || !plottable(s->points[i], selector))
    return {nan(), nan()};
  return {xOf(s->points[i]), yOf(s->points[i])};
}

QPointF CurveChart::bestPoint(const QString& actor) const {
  const int a = indexOf(actor);
  if (a < 0) return {nan(), nan()};
  const ActorCurve& c = curves_[a];
  if (const SelectorCurve* s = c.selector(c.bestSelector))
    for (std::size_t i = 0; i < s->points.size(); ++i)
      if (c.isBest(s->selector, s->points[i]))
        return pointValue(actor, static_cast<int>(i), s->selector);
  return {nan(), nan()};
}

QAbstractAxis* CurveChart::yAxisOf(const ActorCurve& c) const {
  return y_[mixed_ && c.reconstruction ? 1 : 0][log_ ? 1 : 0];
}

void CurveChart::setYRanges(const double (&yMin)[2], const double (&yMax)[2], bool anyMse,
                            bool anyMm) {
  for (int side = 0; side < 2; ++side) {
    const bool used = side == 0 || mixed_;
    const bool mm = side == 1 || (anyMm && !anyMse) || (curves_.empty() && emptyReconstruction_);
    const QString title = errorTitle(mm, heldOut_);
    for (int log = 0; log < 2; ++log) {
      y_[side][log]->setVisible(used && log == static_cast<int>(log_));
      y_[side][log]->setTitleText(title);
    }
    const bool any = yMin[side] <= yMax[side];
    auto* la = static_cast<QLogValueAxis*>(y_[side][1]);
    auto* va = static_cast<QValueAxis*>(y_[side][0]);
    if (log_) {
      double lo = 1e-3, hi = 1.0;
      if (any) {  // whole decades: a log axis reads best from one to the next
        lo = std::pow(10.0, std::floor(std::log10(yMin[side])));
        hi = std::pow(10.0, std::ceil(std::log10(yMax[side])));
        if (hi <= lo) hi = lo * 10.0;
      }
      la->setRange(lo, hi);
      // The hidden linear axis gets the same positive range, so that no series ever switches
      // to the log axis from a range holding 0 (Qt Charts warns for each).
      va->setRange(lo, hi);
      continue;
    }
    // Linear: from 0 (the complete set) to the first round tick above the largest error.
    const NiceRange r = niceRangeFromZero(any ? yMax[side] : 0.0);
    va->setRange(0.0, r.max);
    va->setTickInterval(r.step);
    la->setRange(r.max / 1000, r.max);  // positive, for the reason above
  }
}

void CurveChart::refresh() {
  QToolTip::hideText();
  hoverText_.clear();
  bool anyMse = false, anyMm = false;
  for (const ActorCurve& c : curves_) (c.reconstruction ? anyMm : anyMse) = true;
  mixed_ = anyMse && anyMm;
  const bool bandShown = xAxis_ == XAxis::Markers;

  // What is plotted, and its ranges per side.
  double xMin = std::numeric_limits<double>::infinity(), xMax = -xMin;
  double yMin[2] = {xMin, xMin}, yMax[2] = {xMax, xMax};
  auto extend = [&](int side, double x, double y) {
    xMin = std::min(xMin, x);
    xMax = std::max(xMax, x);
    yMin[side] = std::min(yMin[side], y);
    yMax[side] = std::max(yMax[side], y);
  };
  for (std::size_t a = 0; a < curves_.size(); ++a) {
    const ActorCurve& c = curves_[a];
    Shown& shown = shown_[a];
    const int side = mixed_ && c.reconstruction ? 1 : 0;
    for (std::size_t s = 0; s < c.selectors.size(); ++s) {
      const SelectorCurve& sel = c.selectors[s];
      std::vector<int>& plotted = shown.selectors[s].plotted;
      plotted.clear();
      for (std::size_t i = 0; i < sel.points.size(); ++i)
        if (plottable(sel.points[i], sel.selector)) {
          plotted.push_back(static_cast<int>(i));
          extend(side, xOf(sel.points[i]), yOf(sel.points[i]));
        }
    }
    shown.bandPlotted.clear();
    if (bandShown)
      for (std::size_t i = 0; i < c.band.size(); ++i) {
        const BandPoint& b = c.band[i];
        if (!std::isfinite(b.p10) || !std::isfinite(b.p90) || (log_ && b.p10 <= 0.0)) continue;
        shown.bandPlotted.push_back(static_cast<int>(i));
        extend(side, b.count, b.p10);
        extend(side, b.count, b.p90);
      }
  }

  auto* x = static_cast<QValueAxis*>(x_);
  x->setTitleText(xAxis_ == XAxis::Markers ? QStringLiteral("Number of face markers")
                                           : QStringLiteral("k (features kept by PFA)"));
  if (xMin > xMax) xMin = 0, xMax = 10;
  // One unit of room each side, so that the rings at the ends are not cut off.
  x->setRange(xMin - 1, xMax + 1);
  x->setTickInterval(std::max(1.0, niceStep(xMax - xMin + 2, 8.0)));  // counts are integers
  setYRanges(yMin, yMax, anyMse, anyMm);

  bool bestInLegend = false, bandInLegend = false;
  std::vector<QString> selectorsUsed;
  for (std::size_t a = 0; a < curves_.size(); ++a) {
    const ActorCurve& c = curves_[a];
    Shown& shown = shown_[a];
    QAbstractAxis* y = yAxisOf(c);
    QList<QPointF> best;
    for (std::size_t s = 0; s < c.selectors.size(); ++s) {
      const SelectorCurve& sel = c.selectors[s];
      ShownSelector& ss = shown.selectors[s];
      QList<QPointF> points;
      for (int i : ss.plotted) {
        const ChartPoint& p = sel.points[i];
        points.append(QPointF(xOf(p), yOf(p)));
        if (c.isBest(sel.selector, p)) best.append(points.back());
      }
      place(ss.points, points, y);
      if (ss.line) {
        // The line runs left to right: in marker count PFA's order can step back, and a line
        // that doubles back reads as two curves.
        std::stable_sort(points.begin(), points.end(),
                         [](const QPointF& p, const QPointF& q) { return p.x() < q.x(); });
        place(ss.line, points, y);
      }
      if (!ss.plotted.empty()) {
        const QString key = sel.compared() ? QStringLiteral("compared") : sel.selector;
        if (std::find(selectorsUsed.begin(), selectorsUsed.end(), key) == selectorsUsed.end())
          selectorsUsed.push_back(key);
      }
    }
    QList<QPointF> upper, lower, median;
    for (int i : shown.bandPlotted) {
      const BandPoint& b = c.band[i];
      upper.append(QPointF(b.count, b.p90));
      lower.append(QPointF(b.count, b.p10));
      if (std::isfinite(b.median) && (!log_ || b.median > 0))
        median.append(QPointF(b.count, b.median));
    }
    if (log_) {  // see place()
      shown.band->upperSeries()->replace(upper);
      shown.band->lowerSeries()->replace(lower);
      attachBoth(shown.band, y);
    } else {
      attachBoth(shown.band, y);
      shown.band->upperSeries()->replace(upper);
      shown.band->lowerSeries()->replace(lower);
    }
    place(shown.median, median, y);
    place(shown.ring, best, y);
    attachBoth(shown.key, y);
    shown.key->setName(mixed_ && c.reconstruction ? c.actor + QStringLiteral(" (mm, right axis)")
                                                  : c.actor);
    // One "Best set" and one band entry in the legend for all actors; the median is explained
    // in the band's hover text and the guide.
    showInLegend(chart_, shown.ring, !bestInLegend && !best.isEmpty());
    bestInLegend = bestInLegend || !best.isEmpty();
    showInLegend(chart_, shown.band, false);  // bandKey_ stands for every actor's band
    bandInLegend = bandInLegend || !upper.isEmpty();
    showInLegend(chart_, shown.median, false);
  }
  place(bandKey_, {}, y_[0][log_ ? 1 : 0]);
  showInLegend(chart_, bandKey_, bandInLegend);
  for (const auto& [key, series] : selectorKeys_) {
    attachBoth(series, y_[0][log_ ? 1 : 0]);
    // A selector key only while it explains something, and not for PFA alone on the chart.
    const bool used =
        std::find(selectorsUsed.begin(), selectorsUsed.end(), key) != selectorsUsed.end();
    showInLegend(chart_, series, used && selectorsUsed.size() > 1);
  }
  updateSelectionRing();
}

void CurveChart::updateSelectionRing() {
  const int a = indexOf(selected_.actor);
  QList<QPointF> ring;
  if (a >= 0)
    if (const SelectorCurve* s = curves_[a].selector(selected_.selector))
      for (const ChartPoint& p : s->points)
        if (p.count == selected_.count && (s->selector != kPfa || p.k == selected_.k) &&
            plottable(p, s->selector)) {
          ring.append(QPointF(xOf(p), yOf(p)));
          break;
        }
  // The ring must share the selected actor's error axis, which differs when metrics mix.
  place(selectionRing_, ring, a >= 0 ? yAxisOf(curves_[a]) : y_[0][log_ ? 1 : 0]);
}

void CurveChart::place(QXYSeries* series, const QList<QPointF>& points, QAbstractAxis* y) {
  // Qt Charts warns "Logarithms of zero and negative values are undefined" whenever a log
  // domain meets a value <= 0: when a series with a 0 is attached to a log axis, and when a
  // series still on the log axis gets a 0. So towards the log axis the (positive) points go
  // first and the axis after; towards the linear axis the axis first.
  if (log_) {
    series->replace(points);
    attachBoth(series, y);
  } else {
    attachBoth(series, y);
    series->replace(points);
  }
}

QPointF CurveChart::viewPosition(QPointF value, QAbstractSeries* series) const {
  const QPointF inChart = chart_->mapToPosition(value, series);
  return view_->mapFromScene(chart_->mapToScene(inChart));
}

CurveChart::Hit CurveChart::hitAt(QPoint at) const {
  Hit hit;
  double nearest = kPickRadiusPx;
  // Later series are drawn on top: on an exact tie the one the eye sees wins.
  for (std::size_t a = 0; a < curves_.size(); ++a)
    for (std::size_t s = 0; s < curves_[a].selectors.size(); ++s) {
      const ShownSelector& ss = shown_[a].selectors[s];
      for (int i : ss.plotted) {
        const ChartPoint& p = curves_[a].selectors[s].points[i];
        const double d = QLineF(QPointF(at), viewPosition({xOf(p), yOf(p)}, ss.points)).length();
        if (d <= nearest)
          nearest = d, hit = {static_cast<int>(a), static_cast<int>(s), i};
      }
    }
  if (hit.actor >= 0) return hit;
  // Inside a band, at one of its counts: the band's numbers there.
  for (std::size_t a = 0; a < curves_.size(); ++a)
    for (int i : shown_[a].bandPlotted) {
      const BandPoint& b = curves_[a].band[i];
      const QPointF top = viewPosition({double(b.count), b.p90}, shown_[a].band);
      const QPointF bottom = viewPosition({double(b.count), b.p10}, shown_[a].band);
      const double dx = std::abs(at.x() - top.x());
      if (dx <= nearest && at.y() >= top.y() - 2 && at.y() <= bottom.y() + 2)
        nearest = dx, hit = {static_cast<int>(a), -1, i};
    }
  return hit;
}

ChartSet CurveChart::setAt(QPoint viewPosition) const {
  const Hit h = hitAt(viewPosition);
  if (h.actor < 0 || h.selector < 0) return {};
  const SelectorCurve& s = curves_[h.actor].selectors[h.selector];
  const ChartPoint& p = s.points[h.point];
  return {curves_[h.actor].actor, s.selector, p.count, p.k};
}

QString CurveChart::hoverTextAt(QPoint viewPosition) const {
  const Hit h = hitAt(viewPosition);
  if (h.actor < 0) return {};
  const ActorCurve& c = curves_[h.actor];
  if (h.selector < 0) return describeBand(c, c.band[h.point]);
  return describePoint(c, c.selectors[h.selector], c.selectors[h.selector].points[h.point],
                       heldOut_);
}

QPoint CurveChart::viewPositionOf(const ChartSet& set) const {
  const int a = indexOf(set.actor);
  if (a < 0) return {-1, -1};
  for (std::size_t s = 0; s < curves_[a].selectors.size(); ++s) {
    const SelectorCurve& sel = curves_[a].selectors[s];
    if (sel.selector != set.selector) continue;
    for (int i : shown_[a].selectors[s].plotted) {
      const ChartPoint& p = sel.points[i];
      if (p.count == set.count && (sel.selector != kPfa || p.k == set.k))
        return viewPosition({xOf(p), yOf(p)}, shown_[a].selectors[s].points).toPoint();
    }
  }
  return {-1, -1};
}

bool CurveChart::eventFilter(QObject* watched, QEvent* event) {
  if (watched != view_->viewport()) return QWidget::eventFilter(watched, event);
  if (event->type() == QEvent::MouseMove) {
    const auto* e = static_cast<QMouseEvent*>(event);
    hoverText_ = hoverTextAt(e->position().toPoint());
    if (hoverText_.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(e->globalPosition().toPoint(), hoverText_, view_);
  } else if (event->type() == QEvent::MouseButtonRelease) {
    const auto* e = static_cast<QMouseEvent*>(event);
    if (e->button() != Qt::LeftButton) return false;
    const ChartSet set = setAt(e->position().toPoint());  // a copy: a slot may clear the chart
    if (!set.valid()) return false;
    setSelected(set);
    emit setClicked(set);
    if (set.selector == kPfa) emit pointClicked(set.actor, set.k);
  } else if (event->type() == QEvent::Leave) {
    hoverText_.clear();
    QToolTip::hideText();
  }
  return false;
}

}  // namespace markerlab::gui
