#pragma once
// The error curve of every analysed actor (the poster's Figure 2): error against the number
// of face markers or against k, one line with points per actor, each actor's best set in a
// hollow black ring, the selected point in a second ring. Click a point to select that set.
#include <QChart>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <vector>

#include "curve_model.h"

class QChartView;
class QAbstractAxis;
class QScatterSeries;
class QXYSeries;

namespace markerlab::gui {

class CurveChart : public QWidget {
  Q_OBJECT
 public:
  enum class XAxis { Markers, K };

  explicit CurveChart(QWidget* parent = nullptr);

  // Adds the actor's curve, or replaces it in place (same colour and legend position) when a
  // curve of that actor is shown already: results arrive actor by actor and may be re-run.
  void setCurve(const ActorCurve& curve);
  void removeCurve(const QString& actor);
  void clear();

  void setXAxis(XAxis axis);
  XAxis xAxis() const { return xAxis_; }
  // Log or linear error axis (every error axis when actors mix metrics). A log axis cannot
  // show errors <= 0 (the complete set has error 0): those points are left out while it is on.
  void setLogarithmic(bool log);
  bool logarithmic() const { return log_; }

  // Rings the point of that actor and k; an unknown actor or k (e.g. "" and -1) clears the
  // ring. Does not emit pointClicked: it is how the rest of the window reports a selection.
  void setSelected(const QString& actor, int k);
  QString selectedActor() const { return selectedActor_; }
  int selectedK() const { return selectedK_; }

  int seriesCount() const;                        // actors shown
  int pointCount(const QString& actor) const;     // points plotted (finite, > 0 on a log axis)
  QPointF bestPoint(const QString& actor) const;  // (x, y) of the best ring; NaN if not plotted
  // The chart-value position of point i of the actor; NaN when it is not plotted.
  QPointF pointValue(const QString& actor, int i) const;
  const std::vector<ActorCurve>& curves() const { return curves_; }

  QChart* chart() const { return chart_; }
  QChartView* view() const { return view_; }

 signals:
  void pointClicked(const QString& actor, int k);

 private:
  // The series of one actor, parallel to curves_. Series and axes live as long as what they
  // show: Qt Charts deletes the graphics of a removed series or axis only later, from the event
  // loop, so rebuilding them would leave stale axes in a figure exported straight after a
  // change, and would delete a series inside its own clicked signal.
  struct Shown {
    QXYSeries* line = nullptr;
    QScatterSeries* points = nullptr;
    QScatterSeries* ring = nullptr;  // the best set
    std::vector<int> plotted;        // sweep index of each point of `points`
  };

  Shown makeSeries(int slot);
  void dropSeries(const Shown& s);
  void refresh();  // points, axes, ranges and titles from curves_, xAxis_ and log_
  bool plottable(const ActorCurve& c, int i) const;
  double xOf(const ActorCurve& c, int i) const;
  int indexOf(const QString& actor) const;
  // The plotted point of actor `a` nearest to `value` on screen, as a sweep index, or -1.
  int nearestPoint(int a, const QPointF& value) const;
  void onClicked(int a, const QPointF& value);
  void onHovered(int a, const QPointF& value, bool state);
  void updateSelectionRing();
  QAbstractAxis* yAxisOf(const ActorCurve& c) const;
  static void attachY(QAbstractSeries* s, QAbstractAxis* y);

  QChart* chart_ = nullptr;  // owned by view_; owns the series and axes
  QAbstractAxis* x_ = nullptr;
  // [side][log]: left shows weight MSE (or mm when every actor is a plain capture), right
  // shows mm when actors mix metrics. The unused ones are hidden, not removed (see Shown).
  QAbstractAxis* y_[2][2] = {{nullptr, nullptr}, {nullptr, nullptr}};
  QChartView* view_ = nullptr;
  QScatterSeries* selectionRing_ = nullptr;
  std::vector<ActorCurve> curves_;
  std::vector<Shown> shown_;
  std::vector<int> colourSlot_;  // per curve: palette index, fixed when first added
  int nextColourSlot_ = 0;
  bool mixed_ = false;  // actors mix weight MSE and reconstruction error
  XAxis xAxis_ = XAxis::Markers;
  bool log_ = false;
  QString selectedActor_;
  int selectedK_ = -1;
};

}  // namespace markerlab::gui
