// The curve chart and its figure export, headless: series, points, best rings, axes, picking,
// and SVG / PDF / PNG files that other tools read back at the right physical size.
#include <gtest/gtest.h>

#include <QAbstractSeries>
#include <QAreaSeries>
#include <QLineSeries>
#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QLegend>
#include <QLegendMarker>
#include <QLogValueAxis>
#include <QMouseEvent>
#include <QProcess>
#include <QRegularExpression>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTest>
#include <QValueAxis>
#include <QXmlStreamReader>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/study/analysis.h"
#include "demo/demo_study.h"
#include "gui/chart_export.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "small_selectors.h"
#include "temp_folder.h"

using namespace markerlab;
using namespace markerlab::gui;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whatever main() the test executable has: a QApplication is made once, here, unless one
// exists. Headless by default; a display (xvfb-run) or QT_QPA_PLATFORM set by the caller wins.
class CurveChartTest : public markerlab::test::TempFolderTest {
 protected:
  static void SetUpTestSuite() {
    if (QApplication::instance()) return;
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
        qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
      qputenv("QT_QPA_PLATFORM", "offscreen");
    static int argc = 1;
    static char name[] = "markerlab_gui_tests";
    static char* argv[] = {name, nullptr};
    new QApplication(argc, argv);  // lives until the process ends, as Qt expects
  }
};

ActorCurve curve(const QString& actor, std::vector<int> k, std::vector<int> markers,
                 std::vector<double> error, int best, bool reconstruction = false) {
  ActorCurve c;
  c.actor = actor;
  c.reconstruction = reconstruction;
  SelectorCurve pfa{kPfa, {}};
  for (std::size_t i = 0; i < k.size(); ++i) {
    ChartPoint p;
    p.k = k[i];
    p.count = markers[i];
    p.error = error[i];
    pfa.points.push_back(p);
  }
  if (best >= 0) {
    c.bestSelector = kPfa;
    c.bestCount = markers[best];
    c.bestK = k[best];
  }
  c.selectors.push_back(pfa);
  return c;
}

ActorCurve ada() {
  return curve("Ada", {2, 3, 4, 5}, {6, 10, 14, 20}, {0.04, 0.02, 0.005, 0.0}, 2);
}
ActorCurve ben() {
  return curve("Ben", {2, 3, 4}, {5, 9, 16}, {0.05, kNaN, 0.01}, 2);
}

ChartPoint at(int count, double error, double heldOut = kNaN) {
  ChartPoint p;
  p.count = count;
  p.error = error;
  p.errorHeldout = heldOut;
  return p;
}

// Ada with every kind of thing the chart draws: PFA (held out where its folds measured it),
// greedy, consensus, a compared layout, the random band, and the best set from greedy.
ActorCurve adaWithSelectors() {
  ActorCurve c = ada();
  c.selectors[0].points[0].errorHeldout = 0.05;
  c.selectors[0].points[1].errorHeldout = 0.03;  // k 4 and 5: no held-out error
  c.selectors.push_back({"greedy", {at(6, 0.01, 0.012), at(10, 0.004, 0.005), at(14, 0.001)}});
  c.selectors.push_back({"consensus", {at(10, 0.008, 0.009)}});
  c.selectors.push_back({kComparedPrefix + "labs/lab40.layout.json", {at(12, 0.006, 0.007)}});
  c.band = {{6, 0.015, 0.03, 0.05}, {10, 0.008, 0.018, 0.03}, {14, 0.002, 0.006, 0.012}};
  c.bestSelector = "greedy";
  c.bestCount = 10;
  c.bestK = 0;
  return c;
}

QList<QPointF> plotted(const CurveChart& c, const QString& actor, const QString& selector = kPfa) {
  QList<QPointF> out;
  for (int i = 0; i < 10; ++i)
    if (const QPointF p = c.pointValue(actor, i, selector); std::isfinite(p.x())) out << p;
  return out;
}

template <class Series>
QList<Series*> seriesOfType(const QChart* chart) {
  QList<Series*> out;
  for (QAbstractSeries* s : chart->series())
    if (auto* t = qobject_cast<Series*>(s)) out << t;
  return out;
}

// The legend's entries as shown (a legend marker is visible only once its chart is shown).
QStringList legendNames(CurveChart& c) {
  c.show();
  QApplication::processEvents();
  const QChart* chart = c.chart();
  QStringList names;
  for (QLegendMarker* m : chart->legend()->markers())
    if (m->isVisible()) names << m->label();
  names.sort();  // the legend's order is the order the series were made in
  return names;
}

// The chart keeps a linear and a log axis per side and hides the unused ones.
QList<QAbstractAxis*> visibleAxes(const QChart* chart,
                                  Qt::Orientations o = Qt::Horizontal | Qt::Vertical) {
  QList<QAbstractAxis*> shown;
  for (QAbstractAxis* a : chart->axes(o))
    if (a->isVisible()) shown << a;
  return shown;
}

QStringList axisTitles(const QChart* chart) {
  QStringList t;
  for (const QAbstractAxis* a : visibleAxes(chart)) t << a->titleText();
  return t;
}

QValueAxis* linearY(const QChart* chart) {
  const QList<QAbstractAxis*> y = visibleAxes(chart, Qt::Vertical);
  return y.size() == 1 ? qobject_cast<QValueAxis*>(y.front()) : nullptr;
}

// Counts Qt's warnings while it lives (Qt Charts prints them on stderr).
class WarningCounter {
 public:
  WarningCounter() { previous_ = qInstallMessageHandler(&WarningCounter::handle); }
  ~WarningCounter() { qInstallMessageHandler(previous_); }
  static int count;
  static QStringList messages;

 private:
  static void handle(QtMsgType type, const QMessageLogContext&, const QString& message) {
    if (type == QtWarningMsg || type == QtCriticalMsg) ++count, messages << message;
  }
  QtMessageHandler previous_;
};
int WarningCounter::count = 0;
QStringList WarningCounter::messages;

// A mouse move to a viewport position, delivered at once (QTest::mouseMove moves the cursor
// and leaves the event to the window system).
void moveTo(CurveChart& c, QPoint at) {
  QMouseEvent move(QEvent::MouseMove, QPointF(at), c.view()->viewport()->mapToGlobal(QPointF(at)),
                   Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QCoreApplication::sendEvent(c.view()->viewport(), &move);
}

// Where a chart value is in the view's viewport, on the left error axis.
QPoint viewAt(const CurveChart& c, QPointF value) {
  const QPointF inChart = c.chart()->mapToPosition(value, c.chart()->series().front());
  return c.view()->mapFromScene(c.chart()->mapToScene(inChart));
}

void showAndWait(CurveChart& c) {
  c.resize(700, 500);
  c.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&c));
}

}  // namespace

TEST_F(CurveChartTest, OneCurvePerActorWithItsPointsAndBestRing) {
  CurveChart c;
  c.setCurve(ada());
  c.setCurve(ben());
  EXPECT_EQ(c.seriesCount(), 2);
  EXPECT_EQ(c.pointCount("Ada"), 4);
  EXPECT_EQ(c.pointCount("Ben"), 2);  // the NaN is skipped
  EXPECT_EQ(c.pointCount("Nobody"), 0);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(14, 0.005));
  EXPECT_EQ(c.bestPoint("Ben"), QPointF(16, 0.01));
  EXPECT_EQ(plotted(c, "Ben"), (QList<QPointF>{{5, 0.05}, {16, 0.01}}));

  // One hollow ring per actor, each on its best point; one "Best set" legend entry.
  int rings = 0;
  for (QAbstractSeries* s : c.chart()->series())
    if (s->name() == "Best set") {
      auto* ring = qobject_cast<QScatterSeries*>(s);
      ASSERT_NE(ring, nullptr);
      ASSERT_EQ(ring->count(), 1);
      EXPECT_EQ(ring->brush().style(), Qt::NoBrush);
      EXPECT_EQ(ring->pen().color(), QColor(Qt::black));
      ++rings;
    }
  EXPECT_EQ(rings, 2);
  EXPECT_EQ(legendNames(c), (QStringList{"Ada", "Ben", "Best set"}));
  EXPECT_TRUE(axisTitles(c.chart()).contains("Weight MSE"));
  EXPECT_TRUE(axisTitles(c.chart()).contains("Number of face markers"));
}

TEST_F(CurveChartTest, EverySelectorTheBandAndTheComparedLayoutsAreDrawn) {
  CurveChart c;
  c.setCurve(adaWithSelectors());
  EXPECT_EQ(c.pointCount("Ada", kPfa), 4);
  EXPECT_EQ(c.pointCount("Ada", "greedy"), 3);
  EXPECT_EQ(c.pointCount("Ada", "consensus"), 1);
  EXPECT_EQ(c.pointCount("Ada", kComparedPrefix + "labs/lab40.layout.json"), 1);
  EXPECT_EQ(plotted(c, "Ada", "greedy"), (QList<QPointF>{{6, 0.01}, {10, 0.004}, {14, 0.001}}));
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(10, 0.004));  // greedy's, the best over all selectors

  // The band: one shaded area from the 10th to the 90th percentile, and its median.
  EXPECT_EQ(c.bandPointCount("Ada"), 3);
  const QList<QAreaSeries*> areas = seriesOfType<QAreaSeries>(c.chart());
  ASSERT_EQ(areas.size(), 1);
  EXPECT_EQ(areas[0]->upperSeries()->points(),
            (QList<QPointF>{{6, 0.05}, {10, 0.03}, {14, 0.012}}));
  EXPECT_EQ(areas[0]->lowerSeries()->points(),
            (QList<QPointF>{{6, 0.015}, {10, 0.008}, {14, 0.002}}));
  EXPECT_GT(areas[0]->brush().color().alphaF(), 0.05);  // shaded, not opaque:
  EXPECT_LT(areas[0]->brush().color().alphaF(), 0.5);   // the points show through
  bool median = false;
  for (QLineSeries* l : seriesOfType<QLineSeries>(c.chart()))
    if (l->name() == "random median")
      median = l->points() == QList<QPointF>{{6, 0.03}, {10, 0.018}, {14, 0.006}};
  EXPECT_TRUE(median);

  // The compared layout is labelled with its file name on the chart.
  bool labelled = false;
  for (QScatterSeries* s : seriesOfType<QScatterSeries>(c.chart()))
    if (s->pointLabelsVisible()) labelled = s->pointLabelsFormat() == "lab40.layout.json";
  EXPECT_TRUE(labelled);
  EXPECT_EQ(legendNames(c),
            (QStringList{"Ada", "Best set", "PFA", "compared layout", "consensus", "greedy",
                         "random"}));

  // Against k only PFA has a place.
  c.setXAxis(CurveChart::XAxis::K);
  EXPECT_EQ(c.pointCount("Ada", "greedy"), 0);
  EXPECT_EQ(c.bandPointCount("Ada"), 0);
  EXPECT_EQ(c.pointCount("Ada", kPfa), 4);
}

// Consensus is one more entry of `selections`: it reaches the chart by its name alone.
TEST_F(CurveChartTest, ASelectorOfAnyNameFromTheAnalysisIsOnTheChart) {
  ActorAnalysis a;
  a.name = "Ada";
  SelectedSet s;
  s.faceMarkers = {0, 1, 2, 3};
  s.error = 0.02;
  s.errorHeldout = 0.025;
  a.selections.emplace_back("consensus", std::vector<SelectedSet>{s});
  a.selections.emplace_back("newfangled", std::vector<SelectedSet>{s});
  a.randomBand = {{4, 100, 0.03, 0.01, 0.06}};
  ComparedLayout lab;
  lab.source = "/data/lab.layout.json";
  lab.set = s;
  a.compared.push_back(lab);
  const ActorCurve curve = curveFromAnalysis(a);
  ASSERT_EQ(curve.selectors.size(), 3u);
  EXPECT_EQ(curve.selectors[0].selector, "consensus");
  EXPECT_EQ(curve.selectors[1].selector, "newfangled");
  EXPECT_EQ(curve.selectors[2].selector, kComparedPrefix + "/data/lab.layout.json");
  EXPECT_EQ(curve.selectors[2].label(), "lab.layout.json");
  ASSERT_EQ(curve.band.size(), 1u);
  EXPECT_EQ(curve.band[0].median, 0.03);
  EXPECT_EQ(curve.band[0].p10, 0.01);
  EXPECT_EQ(curve.band[0].p90, 0.06);
  CurveChart c;
  c.setCurve(curve);
  EXPECT_EQ(c.pointCount("Ada", "newfangled"), 1);
  EXPECT_TRUE(legendNames(c).contains("newfangled"));
  const auto resolved = resolveSet(a, "newfangled", 4);
  ASSERT_TRUE(resolved);
  EXPECT_EQ(resolved->faceMarkers, s.faceMarkers);
}

TEST_F(CurveChartTest, HeldOutShowsEachSelectorsErrorOnFramesItNeverSaw) {
  CurveChart c;
  c.setCurve(adaWithSelectors());
  c.setHeldOut(true);
  EXPECT_EQ(plotted(c, "Ada", kPfa), (QList<QPointF>{{6, 0.05}, {10, 0.03}}));
  EXPECT_EQ(plotted(c, "Ada", "greedy"), (QList<QPointF>{{6, 0.012}, {10, 0.005}}));
  EXPECT_EQ(c.bandPointCount("Ada"), 3);  // random layouts saw no frames: the band stays
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(10, 0.005));
  EXPECT_TRUE(axisTitles(c.chart()).contains("Weight MSE, held out"));
  c.setHeldOut(false);
  EXPECT_EQ(c.pointCount("Ada", kPfa), 4);
  EXPECT_TRUE(axisTitles(c.chart()).contains("Weight MSE"));
}

TEST_F(CurveChartTest, ReplacingAnActorKeepsOneCurveAndClearEmpties) {
  CurveChart c;
  c.setCurve(ada());
  c.setCurve(ben());
  ActorCurve again = ada();
  again.selectors[0].points[1].error = 0.01;
  again.bestCount = 10;
  again.bestK = 3;
  c.setCurve(again);
  EXPECT_EQ(c.seriesCount(), 2);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(10, 0.01));
  EXPECT_EQ(c.curves().front().actor, "Ada");  // replaced in place, legend order kept
  c.setCurve(adaWithSelectors());               // gains selectors
  EXPECT_EQ(c.pointCount("Ada", "greedy"), 3);
  c.setCurve(ada());                            // and loses them again
  EXPECT_EQ(c.pointCount("Ada", "greedy"), 0);
  EXPECT_EQ(legendNames(c), (QStringList{"Ada", "Ben", "Best set"}));
  c.clear();
  EXPECT_EQ(c.seriesCount(), 0);
  EXPECT_TRUE(std::isnan(c.bestPoint("Ada").x()));
}

TEST_F(CurveChartTest, XAxisSwitchesToK) {
  CurveChart c;
  c.setCurve(ada());
  c.setXAxis(CurveChart::XAxis::K);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(4, 0.005));
  QList<qreal> xs;
  for (const QPointF& p : plotted(c, "Ada")) xs << p.x();
  EXPECT_EQ(xs, (QList<qreal>{2, 3, 4, 5}));
  EXPECT_TRUE(axisTitles(c.chart()).join('|').contains("k ("));
  c.setXAxis(CurveChart::XAxis::Markers);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(14, 0.005));
}

TEST_F(CurveChartTest, LogAxisLeavesOutZerosWithoutAWarningAndGivesTheRangeBack) {
  CurveChart c;
  c.setCurve(adaWithSelectors());
  showAndWait(c);
  ASSERT_NE(linearY(c.chart()), nullptr);
  const double linearMax = linearY(c.chart())->max();
  WarningCounter::count = 0;
  WarningCounter::messages.clear();
  {
    WarningCounter warnings;
    c.setLogarithmic(true);
    c.grab();  // paints the log axis
    ASSERT_EQ(visibleAxes(c.chart(), Qt::Vertical).size(), 1);
    auto* y = qobject_cast<QLogValueAxis*>(visibleAxes(c.chart(), Qt::Vertical).front());
    ASSERT_NE(y, nullptr);
    EXPECT_DOUBLE_EQ(y->min(), 1e-3);  // whole decades around 0.001 .. 0.05
    EXPECT_DOUBLE_EQ(y->max(), 0.1);
    EXPECT_EQ(c.pointCount("Ada"), 3);  // the complete set's 0 is left out
    EXPECT_EQ(c.bestPoint("Ada"), QPointF(10, 0.004));
    // Selecting the unplottable point clears the ring instead of plotting 0 on a log axis.
    c.setSelected("Ada", 5);
    c.grab();
    c.setLogarithmic(false);
    c.grab();
    c.setCurve(curve("Zed", {2}, {4}, {0.0}, 0));  // all zero: an empty log axis
    c.setLogarithmic(true);
    c.grab();
    EXPECT_EQ(c.pointCount("Zed"), 0);
    c.setLogarithmic(false);
    c.removeCurve("Zed");
    QApplication::processEvents();
  }
  EXPECT_EQ(WarningCounter::count, 0) << WarningCounter::messages.join('\n').toStdString();
  EXPECT_EQ(c.pointCount("Ada"), 4);
  ASSERT_NE(linearY(c.chart()), nullptr);
  EXPECT_EQ(linearY(c.chart())->max(), linearMax);  // the same range as before the toggle
}

TEST_F(CurveChartTest, APlainCaptureSaysMmBeforeItsRunAndEndsNearItsLargestError) {
  CurveChart c;
  c.setEmptyMetric(true);
  EXPECT_TRUE(axisTitles(c.chart()).contains("Reconstruction error (mm)"));
  EXPECT_FALSE(axisTitles(c.chart()).contains("Weight MSE"));
  c.setCurve(curve("Sing", {2, 3, 4}, {8, 12, 16}, {4.8, 2.5, 1.2}, 1, true));
  ASSERT_NE(linearY(c.chart()), nullptr);
  EXPECT_EQ(linearY(c.chart())->min(), 0.0);
  EXPECT_GE(linearY(c.chart())->max(), 4.8);
  EXPECT_LE(linearY(c.chart())->max(), 6.0);  // not 10 mm for data that peaks at 4.8
}

TEST_F(CurveChartTest, MixedMetricsGetTwoTitledAxes) {
  CurveChart c;
  c.setCurve(ada());
  c.setCurve(curve("Sing", {2, 3}, {8, 12}, {2.5, 1.2}, 1, true));
  const QStringList titles = axisTitles(c.chart());
  EXPECT_TRUE(titles.contains("Weight MSE"));
  EXPECT_TRUE(titles.contains("Reconstruction error (mm)"));
  EXPECT_EQ(visibleAxes(c.chart(), Qt::Vertical).size(), 2);
  EXPECT_EQ(c.bestPoint("Sing"), QPointF(12, 1.2));
  EXPECT_TRUE(legendNames(c).contains("Sing (mm, right axis)"));

  CurveChart plain;
  plain.setCurve(curve("Sing", {2, 3}, {8, 12}, {2.5, 1.2}, 1, true));
  EXPECT_EQ(axisTitles(plain.chart()).filter("Reconstruction error (mm)").size(), 1);
  EXPECT_FALSE(axisTitles(plain.chart()).contains("Weight MSE"));
}

TEST_F(CurveChartTest, HoverShowsCountErrorAndSelector) {
  CurveChart c;
  c.setCurve(adaWithSelectors());
  showAndWait(c);
  const QPoint greedy = c.viewPositionOf({"Ada", "greedy", 10, 0});
  ASSERT_GE(greedy.x(), 0);
  moveTo(c, greedy);
  EXPECT_EQ(c.hoverText().toStdString(),
            "Ada, greedy\n10 markers\nWeight MSE = 0.004\n(held out: 0.005)\nbest set");
  const QPoint pfa = c.viewPositionOf({"Ada", kPfa, 6, 2});
  moveTo(c, pfa);
  EXPECT_EQ(c.hoverText().toStdString(),
            "Ada, PFA\nk = 2, 6 markers\nWeight MSE = 0.04\n(held out: 0.05)");
  const QPoint lab = c.viewPositionOf({"Ada", kComparedPrefix + "labs/lab40.layout.json", 12, 0});
  EXPECT_TRUE(c.hoverTextAt(lab).startsWith("Ada, layout lab40.layout.json\n12 markers"));
  // Inside the band at 10 markers, between its median and its 90th percentile, away from any
  // point: the band's numbers there.
  EXPECT_EQ(c.hoverTextAt(viewAt(c, {10, 0.028})).toStdString(),
            "Ada, random layouts\n10 markers\nWeight MSE: median 0.018, 10-90 %: 0.008-0.03");
  EXPECT_TRUE(c.hoverTextAt(viewAt(c, {8, 0.04})).isEmpty());  // between counts: nothing
  c.setHeldOut(true);
  moveTo(c, c.viewPositionOf({"Ada", "greedy", 10, 0}));
  EXPECT_EQ(c.hoverText().toStdString(),
            "Ada, greedy\n10 markers\nWeight MSE, held out = 0.005\n(every frame: 0.004)\n"
            "best set");
}

TEST_F(CurveChartTest, ClickingAnyPointMakesThatSetCurrentWhereCurvesOverlap) {
  CurveChart c;
  ActorCurve one = adaWithSelectors();
  // Ben's PFA line passes right over Ada's greedy point at 10 markers, drawn on top of it.
  ActorCurve two = curve("Ben", {2, 3}, {6, 14}, {0.004, 0.004}, 1);
  c.setCurve(one);
  c.setCurve(two);
  showAndWait(c);
  QSignalSpy sets(&c, &CurveChart::setClicked);
  QSignalSpy pfa(&c, &CurveChart::pointClicked);
  QTest::mouseClick(c.view()->viewport(), Qt::LeftButton, Qt::NoModifier,
                    c.viewPositionOf({"Ada", "greedy", 10, 0}));
  ASSERT_EQ(sets.count(), 1);
  const auto set = sets.at(0).at(0).value<ChartSet>();
  EXPECT_EQ(set, (ChartSet{"Ada", "greedy", 10, 0}));
  EXPECT_EQ(pfa.count(), 0);  // not a PFA point
  EXPECT_EQ(c.selected(), set);

  QTest::mouseClick(c.view()->viewport(), Qt::LeftButton, Qt::NoModifier,
                    c.viewPositionOf({"Ben", kPfa, 6, 2}));
  ASSERT_EQ(sets.count(), 2);
  EXPECT_EQ(sets.at(1).at(0).value<ChartSet>(), (ChartSet{"Ben", kPfa, 6, 2}));
  ASSERT_EQ(pfa.count(), 1);
  EXPECT_EQ(pfa.at(0).at(1).toInt(), 2);
  EXPECT_EQ(c.selectedK(), 2);

  // setSelected from the outside moves the ring but does not echo a click.
  c.setSelected(ChartSet{"Ada", "consensus", 10, 0});
  EXPECT_EQ(sets.count(), 2);

  // A slot may replace the curves while the click is being handled.
  QObject::connect(&c, &CurveChart::setClicked, &c, [&c] {
    c.clear();
    c.setCurve(ben());
  });
  QTest::mouseClick(c.view()->viewport(), Qt::LeftButton, Qt::NoModifier,
                    c.viewPositionOf({"Ada", "consensus", 10, 0}));
  ASSERT_EQ(sets.count(), 3);
  QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  EXPECT_EQ(c.seriesCount(), 1);
  EXPECT_EQ(c.pointCount("Ben"), 2);
}

TEST_F(CurveChartTest, CurvesFromARealAnalysisWithEverySelector) {
  const Study study = makeDemoStudy();
  const ActorAnalysis a =
      analyzeActor(study.actors.front(), markerlab::test::smallSelectorParameters(6));
  const ActorCurve curve = curveFromAnalysis(a);
  ASSERT_NE(curve.selector(kPfa), nullptr);
  ASSERT_NE(curve.selector("greedy"), nullptr);
  EXPECT_EQ(curve.selector(kPfa)->points.size(), a.sweep.size());
  EXPECT_EQ(curve.selector("greedy")->points.size(), a.selection("greedy")->size());
  EXPECT_EQ(curve.band.size(), a.randomBand.size());
  ASSERT_TRUE(a.recommended);
  EXPECT_EQ(curve.bestSelector.toStdString(), a.recommended->selector);
  CurveChart c;
  c.setCurve(curve);
  int finite = 0;
  for (const SweepPoint& s : a.sweep) finite += std::isfinite(s.error);
  EXPECT_EQ(c.pointCount(curve.actor), finite);
  EXPECT_EQ(c.bandPointCount(curve.actor), static_cast<int>(a.randomBand.size()));
  EXPECT_EQ(c.bestPoint(curve.actor).x(),
            static_cast<double>(a.recommended->set.faceMarkers.size()));
  EXPECT_NEAR(c.bestPoint(curve.actor).y(), a.recommended->set.error, 1e-15);
  // PFA's held-out errors come from selections.pfa, at the k each set was first found.
  for (const SelectedSet& s : *a.selection("pfa"))
    for (const ChartPoint& point : curve.selector(kPfa)->points)
      if (point.k == s.k) {
        EXPECT_EQ(point.errorHeldout, s.errorHeldout.value_or(kNaN));
      }
}

TEST(CurveModel, DescribesAPoint) {
  const ActorCurve c = ada();
  const QString text = describePoint(c, c.selectors[0], c.selectors[0].points[2], false);
  EXPECT_EQ(text.toStdString(), "Ada, PFA\nk = 4, 14 markers\nWeight MSE = 0.005\nbest set");
  const ActorCurve b = ben();
  EXPECT_TRUE(describePoint(b, b.selectors[0], b.selectors[0].points[1], false)
                  .contains("undetermined"));
  EXPECT_EQ(describeBand(c, {10, 0.008, 0.018, 0.03}).toStdString(),
            "Ada, random layouts\n10 markers\nWeight MSE: median 0.018, 10-90 %: 0.008-0.03");
}

// ---- export ----

class ChartExportTest : public CurveChartTest {
 protected:
  void SetUp() override {
    CurveChartTest::SetUp();
    chart.resize(640, 480);
    chart.setCurve(ada());
    chart.setCurve(ben());
    chart.setSelected("Ada", 3);
    chart.show();  // so that the chart has the widget's size, which an export must restore
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&chart));
  }
  QDir folder() const { return QDir(QString::fromStdString(dir_.string())); }
  QString path(const QString& name) const { return folder().filePath(name); }
  CurveChart chart;
};

TEST_F(ChartExportTest, SvgParsesAndHoldsTheSeriesAndTitles) {
  const QSizeF before = chart.chart()->size();
  exportChartSvg(chart.chart(), path("curve.svg"), 85, 65, "Figure 2");
  EXPECT_EQ(chart.chart()->size(), before);  // the widget's chart is put back
  EXPECT_TRUE(chart.chart()->title().isEmpty());
  // The selection ring left out of the figure is back, its legend entry still hidden.
  for (QAbstractSeries* s : chart.chart()->series())
    if (s->name() == "Selected") {
      EXPECT_TRUE(s->isVisible());
      for (QLegendMarker* m : chart.chart()->legend()->markers(s)) EXPECT_FALSE(m->isVisible());
    }

  QFile f(path("curve.svg"));
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  QXmlStreamReader xml(&f);
  int paths = 0;
  QString text, width;
  while (!xml.atEnd()) {
    if (xml.readNext() != QXmlStreamReader::StartElement) continue;
    if (xml.name() == u"svg") width = xml.attributes().value("width").toString();
    if (xml.name() == u"path" || xml.name() == u"polyline") ++paths;
    if (xml.name() == u"text")
      text += xml.readElementText(QXmlStreamReader::IncludeChildElements) + '|';
  }
  ASSERT_FALSE(xml.hasError()) << xml.errorString().toStdString();
  EXPECT_GE(paths, 2);  // at least one per series line
  f.seek(0);
  const QByteArray svg = f.readAll().toLower();
  EXPECT_TRUE(svg.contains("#0072b2"));  // Ada's blue
  EXPECT_TRUE(svg.contains("#d55e00"));  // Ben's vermillion
  EXPECT_EQ(width, "85mm");
  for (const char* t :
       {"Weight MSE", "Number of face markers", "Ada", "Ben", "Best set", "Figure 2"})
    EXPECT_TRUE(text.contains(t)) << t << " not in " << text.toStdString();
  EXPECT_FALSE(text.contains("Selected"));
  // No temporary file is left next to the figure.
  EXPECT_EQ(folder().entryList(QDir::Files), QStringList{"curve.svg"});
}

// Qt Charts deletes the graphics of removed series and axes from the event loop; an export
// straight after a change (as the CLI makes them) must still show only what is there now.
TEST_F(ChartExportTest, ExportStraightAfterChangesShowsOnlyTheCurrentState) {
  chart.removeCurve("Ada");  // Ada's colour is Okabe-Ito blue, #0072b2
  chart.setCurve(curve("Cleo", {2, 3}, {4, 8}, {0.2, 0.1}, 1));
  chart.setLogarithmic(true);
  chart.setXAxis(CurveChart::XAxis::K);
  EXPECT_EQ(chart.seriesCount(), 2);
  exportChartSvg(chart.chart(), path("after.svg"));
  QFile f(path("after.svg"));
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QByteArray svg = f.readAll();
  QXmlStreamReader xml(svg);
  QString text;
  while (!xml.atEnd())
    if (xml.readNext() == QXmlStreamReader::StartElement && xml.name() == u"text")
      text += xml.readElementText(QXmlStreamReader::IncludeChildElements) + '|';
  EXPECT_TRUE(text.contains("Cleo"));
  EXPECT_TRUE(text.contains("Ben"));
  EXPECT_TRUE(text.contains("k ("));
  EXPECT_FALSE(text.contains("Ada")) << text.toStdString();
  EXPECT_FALSE(text.contains("Number of face markers")) << text.toStdString();
  EXPECT_FALSE(svg.toLower().contains("#0072b2"));  // no stale graphics of the removed curve
  EXPECT_TRUE(svg.toLower().contains("#009e73"));   // Cleo's green
}

TEST_F(ChartExportTest, PdfIsAJournalColumnWithTextAsText) {
  exportChartPdf(chart.chart(), path("curve.pdf"));
  QFile f(path("curve.pdf"));
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  EXPECT_TRUE(f.read(4) == "%PDF");
  f.close();

  const QString pdfinfo = QStandardPaths::findExecutable("pdfinfo");
  if (pdfinfo.isEmpty()) GTEST_SKIP() << "pdfinfo (poppler-utils) is not installed";
  QProcess info;
  info.start(pdfinfo, {path("curve.pdf")});
  ASSERT_TRUE(info.waitForFinished(20000));
  const QString out = QString::fromUtf8(info.readAllStandardOutput());
  const QRegularExpressionMatch m =
      QRegularExpression(R"(Page size:\s+([0-9.]+) x ([0-9.]+) pts)").match(out);
  ASSERT_TRUE(m.hasMatch()) << out.toStdString();
  EXPECT_NEAR(m.captured(1).toDouble(), 85 / 25.4 * 72, 1.0);  // 241 pt
  EXPECT_NEAR(m.captured(2).toDouble(), 65 / 25.4 * 72, 1.0);  // 184 pt

  // Text as text: pdftotext gets the axis titles back, when it is there.
  const QString pdftotext = QStandardPaths::findExecutable("pdftotext");
  if (pdftotext.isEmpty()) return;
  QProcess toText;
  toText.start(pdftotext, {path("curve.pdf"), "-"});
  ASSERT_TRUE(toText.waitForFinished(20000));
  const QString text = QString::fromUtf8(toText.readAllStandardOutput());
  EXPECT_TRUE(text.contains("Weight MSE")) << text.toStdString();
}

TEST_F(ChartExportTest, PngHasThePixelsOfItsDpi) {
  exportChartPng(chart.chart(), path("curve.png"), 85, 65, 300);
  QImage image(path("curve.png"));
  ASSERT_FALSE(image.isNull());
  EXPECT_NEAR(image.width(), 1004, 1);
  EXPECT_NEAR(image.height(), 768, 1);
  EXPECT_NEAR(image.dotsPerMeterX() * 0.0254, 300, 0.5);
  // Something besides the white background is drawn: the chart is there.
  int dark = 0;
  for (int y = 0; y < image.height(); y += 4)
    for (int x = 0; x < image.width(); x += 4) dark += qGray(image.pixel(x, y)) < 128;
  EXPECT_GT(dark, 50);
}

TEST_F(ChartExportTest, AChartInNoSceneExportsToo) {
  QChart bare;
  exportChartPng(&bare, path("bare.png"), 40, 30, 96);
  EXPECT_EQ(QImage(path("bare.png")).width(), 151);
  EXPECT_EQ(bare.scene(), nullptr);
}

TEST_F(ChartExportTest, FailureNamesTheFileAndLeavesNothing) {
  const QString bad = path("missing-folder/curve.svg");
  for (int format = 0; format < 3; ++format) {
    try {
      if (format == 0) exportChartSvg(chart.chart(), bad);
      if (format == 1) exportChartPdf(chart.chart(), bad);
      if (format == 2) exportChartPng(chart.chart(), bad);
      ADD_FAILURE() << "no error for format " << format;
    } catch (const std::runtime_error& e) {
      EXPECT_TRUE(QString(e.what()).contains(bad)) << e.what();
    }
  }
  EXPECT_THROW(exportChartPdf(chart.chart(), path("zero.pdf"), 0, 65), std::runtime_error);
  EXPECT_THROW(exportChartPng(chart.chart(), path("zero.png"), 85, 65, 0), std::runtime_error);
  EXPECT_THROW(exportChartSvg(nullptr, path("none.svg")), std::runtime_error);
  EXPECT_TRUE(folder().entryList(QDir::Files).isEmpty());
}
