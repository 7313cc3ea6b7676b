#pragma once
// The error curve of every analysed actor (the poster's Figure 2, with the selectors beside
// PFA): error against the number of face markers or against k. Per actor, in its colour: every
// selector's sets as a line with points (a shape and a dash per selector), the compared
// layouts as labelled points, the random band as a shaded 10-90 % area with its median dashed;
// each actor's best set in a hollow black ring, the current set in a second ring. Hover shows
// a point's count, error and selector; a click on any point makes that set current.
#include <QChart>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <vector>

#include "curve_model.h"

class QAreaSeries;
class QChartView;
class QAbstractAxis;
class QLineSeries;
class QScatterSeries;
class QXYSeries;

namespace markerlab::gui {

// One set on the chart: its actor, the selector key (curve_model.h), its count and PFA's k.
struct ChartSet {
  QString actor, selector;
  int count = -1, k = 0;
  bool valid() const { return !actor.isEmpty() && count >= 0; }
  bool operator==(const ChartSet&) const = default;
};

class CurveChart : public QWidget {
  Q_OBJECT
 public:
  enum class XAxis { Markers, K };

  explicit CurveChart(QWidget* parent = nullptr);
  ~CurveChart() override;

  // Adds the actor's curves, or replaces them in place (same colour and legend position) when
  // the actor is shown already: results arrive actor by actor and may be re-run.
  void setCurve(const ActorCurve& curve);
  void removeCurve(const QString& actor);
  void clear();

  // The error axis' title while no curve is shown: a study of plain captures says mm before
  // its run, not weight MSE.
  void setEmptyMetric(bool reconstruction);

  // Against k only PFA has a place: the other selectors and the band are hidden.
  void setXAxis(XAxis axis);
  XAxis xAxis() const { return xAxis_; }
  // Log or linear error axis (every error axis when actors mix metrics). A log axis cannot
  // show errors <= 0 (the complete set has error 0): those points are left out while it is on.
  void setLogarithmic(bool log);
  bool logarithmic() const { return log_; }
  // Held-out errors (each selector's error on frames it never saw) instead of the errors over
  // every frame; sets without one are left out. The band stays: a random layout saw no frames.
  void setHeldOut(bool heldOut);
  bool heldOut() const { return heldOut_; }

  // Rings that set; an invalid or unknown one clears the ring. Does not emit setClicked: it is
  // how the rest of the window reports the current set.
  void setSelected(const ChartSet& set);
  void setSelected(const QString& actor, int k);  // PFA's set at k
  ChartSet selected() const { return selected_; }
  QString selectedActor() const { return selected_.actor; }
  int selectedK() const { return selected_.k; }

  int seriesCount() const;  // actors shown
  // Points plotted of one selector (finite, > 0 on a log axis; default PFA).
  int pointCount(const QString& actor, const QString& selector = kPfa) const;
  int bandPointCount(const QString& actor) const;  // counts the band is drawn at
  QPointF bestPoint(const QString& actor) const;  // (x, y) of the best ring; NaN if not plotted
  // The chart-value position of point i of a selector; NaN when it is not plotted.
  QPointF pointValue(const QString& actor, int i, const QString& selector = kPfa) const;
  const std::vector<ActorCurve>& curves() const { return curves_; }

  // The set nearest to a position in the view (its viewport's pixels) within a few pixels,
  // over every actor and selector, and the text hover shows there ("" for nothing).
  ChartSet setAt(QPoint viewPosition) const;
  QString hoverTextAt(QPoint viewPosition) const;
  QString hoverText() const { return hoverText_; }  // what the pointer shows now
  // Where a set's point is in the view's viewport (for tests); (-1, -1) when not plotted.
  QPoint viewPositionOf(const ChartSet& set) const;

  QChart* chart() const { return chart_; }
  QChartView* view() const { return view_; }

 signals:
  void setClicked(const markerlab::gui::ChartSet& set);
  void pointClicked(const QString& actor, int k);  // a PFA point: its k

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  // The series of one selector of one actor.
  struct ShownSelector {
    QString selector;
    QLineSeries* line = nullptr;  // none for a compared layout
    QScatterSeries* points = nullptr;
    std::vector<int> plotted;  // index into the selector's points of each point shown
  };
  // The series of one actor, parallel to curves_. Series and axes live as long as what they
  // show: Qt Charts deletes the graphics of a removed axis only later, from the event loop,
  // so rebuilding them would leave stale axes in a figure exported straight after a change.
  struct Shown {
    std::vector<ShownSelector> selectors;
    QAreaSeries* band = nullptr;  // owns its upper and lower lines
    QLineSeries* median = nullptr;
    QScatterSeries* ring = nullptr;  // the best set
    QLineSeries* key = nullptr;      // the legend entry naming the actor, in its colour
    std::vector<int> bandPlotted;    // index into the band of each count drawn
  };
  struct Hit {
    int actor = -1, selector = -1, point = -1;  // selector -1 and point >= 0: the band
  };

  void syncSelectors(std::size_t a);
  ShownSelector makeSelector(std::size_t slot, const SelectorCurve& curve);
  Shown makeShown(std::size_t slot);
  void dropSeries(QAbstractSeries* s);
  void dropShown(Shown& s);
  QScatterSeries* legendKeyFor(const SelectorCurve& curve);
  void refresh();  // points, axes, ranges and titles from curves_ and the toggles
  bool plottable(const ChartPoint& p, const QString& selector) const;
  double xOf(const ChartPoint& p) const;
  double yOf(const ChartPoint& p) const { return shownError(p, heldOut_); }
  int indexOf(const QString& actor) const;
  Hit hitAt(QPoint viewPosition) const;
  QPointF viewPosition(QPointF value, QAbstractSeries* series) const;
  void updateSelectionRing();
  QAbstractAxis* yAxisOf(const ActorCurve& c) const;
  void attachBoth(QAbstractSeries* s, QAbstractAxis* y);
  void place(QXYSeries* series, const QList<QPointF>& points, QAbstractAxis* y);
  void setYRanges(const double (&yMin)[2], const double (&yMax)[2], bool anyMse, bool anyMm);
  std::vector<QAbstractSeries*> seriesOf(const Shown& s) const;

  QChart* chart_ = nullptr;  // owned by view_; owns the series and axes
  QAbstractAxis* x_ = nullptr;
  // [side][log]: left shows weight MSE (or mm when every actor is a plain capture), right
  // shows mm when actors mix metrics. The unused ones are hidden, not removed (see Shown).
  QAbstractAxis* y_[2][2] = {{nullptr, nullptr}, {nullptr, nullptr}};
  QChartView* view_ = nullptr;
  QScatterSeries* selectionRing_ = nullptr;
  QScatterSeries* bandKey_ = nullptr;  // the legend entry of every actor's band
  std::vector<std::pair<QString, QScatterSeries*>> selectorKeys_;  // legend: shape per selector
  std::vector<ActorCurve> curves_;
  std::vector<Shown> shown_;
  std::vector<std::size_t> colourSlot_;  // per curve: palette index, fixed when first added
  std::size_t nextColourSlot_ = 0;
  bool mixed_ = false;  // actors mix weight MSE and reconstruction error
  bool emptyReconstruction_ = false;
  XAxis xAxis_ = XAxis::Markers;
  bool log_ = false;
  bool heldOut_ = false;
  ChartSet selected_;
  QString hoverText_;
};

}  // namespace markerlab::gui

Q_DECLARE_METATYPE(markerlab::gui::ChartSet)
