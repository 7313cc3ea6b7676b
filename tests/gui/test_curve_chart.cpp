// The curve chart and its figure export, headless: series, points, best rings, axes, picking,
// and SVG / PDF / PNG files that other tools read back at the right physical size.
#include <gtest/gtest.h>

#include <QAbstractSeries>
#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QLegend>
#include <QLegendMarker>
#include <QLogValueAxis>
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
  c.k = std::move(k);
  c.markers = std::move(markers);
  c.error = std::move(error);
  c.best = best;
  c.reconstruction = reconstruction;
  return c;
}

ActorCurve ada() {
  return curve("Ada", {2, 3, 4, 5}, {6, 10, 14, 20}, {0.04, 0.02, 0.005, 0.0}, 2);
}
ActorCurve ben() {
  return curve("Ben", {2, 3, 4}, {5, 9, 16}, {0.05, kNaN, 0.01}, 2);
}

QScatterSeries* pointsOf(const CurveChart& c, const QString& name) {
  for (QAbstractSeries* s : c.chart()->series())
    if (s->name().startsWith(name))
      if (auto* sc = qobject_cast<QScatterSeries*>(s)) return sc;
  return nullptr;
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

}  // namespace

TEST_F(CurveChartTest, OneSeriesPerActorWithItsPointsAndBestRing) {
  CurveChart c;
  c.setCurve(ada());
  c.setCurve(ben());
  EXPECT_EQ(c.seriesCount(), 2);
  EXPECT_EQ(c.pointCount("Ada"), 4);
  EXPECT_EQ(c.pointCount("Ben"), 2);  // the NaN is skipped
  EXPECT_EQ(c.pointCount("Nobody"), 0);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(14, 0.005));
  EXPECT_EQ(c.bestPoint("Ben"), QPointF(16, 0.01));
  ASSERT_NE(pointsOf(c, "Ben"), nullptr);
  EXPECT_EQ(pointsOf(c, "Ben")->count(), 2);
  for (const QPointF& p : pointsOf(c, "Ben")->points()) EXPECT_TRUE(std::isfinite(p.y()));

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
  EXPECT_TRUE(axisTitles(c.chart()).contains("Weight MSE"));
  EXPECT_TRUE(axisTitles(c.chart()).contains("Number of face markers"));
}

TEST_F(CurveChartTest, ReplacingAnActorKeepsOneSeriesAndClearEmpties) {
  CurveChart c;
  c.setCurve(ada());
  c.setCurve(ben());
  ActorCurve again = ada();
  again.error = {0.03, 0.01, 0.002, 0.0};
  again.best = 1;
  c.setCurve(again);
  EXPECT_EQ(c.seriesCount(), 2);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(10, 0.01));
  EXPECT_EQ(c.curves().front().actor, "Ada");  // replaced in place, legend order kept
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
  for (const QPointF& p : pointsOf(c, "Ada")->points()) xs << p.x();
  EXPECT_EQ(xs, (QList<qreal>{2, 3, 4, 5}));
  EXPECT_TRUE(axisTitles(c.chart()).join('|').contains("k ("));
  c.setXAxis(CurveChart::XAxis::Markers);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(14, 0.005));
}

TEST_F(CurveChartTest, LogAxisLeavesOutTheZeroOfTheCompleteSet) {
  CurveChart c;
  c.resize(600, 400);
  c.setCurve(ada());
  c.setLogarithmic(true);
  c.show();
  QApplication::processEvents();
  ASSERT_EQ(visibleAxes(c.chart(), Qt::Vertical).size(), 1);
  auto* y = qobject_cast<QLogValueAxis*>(visibleAxes(c.chart(), Qt::Vertical).front());
  ASSERT_NE(y, nullptr);
  EXPECT_GT(y->min(), 0.0);
  EXPECT_LE(y->min(), 0.005);
  EXPECT_GE(y->max(), 0.04);
  EXPECT_EQ(c.pointCount("Ada"), 3);
  EXPECT_EQ(c.bestPoint("Ada"), QPointF(14, 0.005));
  // Selecting the unplottable point clears the ring instead of plotting 0 on a log axis.
  c.setSelected("Ada", 5);
  c.grab();  // paints the log axis with the ring cleared
  c.setLogarithmic(false);
  EXPECT_EQ(c.pointCount("Ada"), 4);
  ASSERT_EQ(visibleAxes(c.chart(), Qt::Vertical).size(), 1);
  EXPECT_NE(qobject_cast<QValueAxis*>(visibleAxes(c.chart(), Qt::Vertical).front()), nullptr);

  // All errors 0 or NaN: an empty log axis, still no crash.
  c.setCurve(curve("Zed", {2}, {4}, {0.0}, 0));
  c.setLogarithmic(true);
  EXPECT_EQ(c.pointCount("Zed"), 0);
  EXPECT_TRUE(std::isnan(c.bestPoint("Zed").y()));
  QApplication::processEvents();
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

  CurveChart plain;
  plain.setCurve(curve("Sing", {2, 3}, {8, 12}, {2.5, 1.2}, 1, true));
  EXPECT_EQ(axisTitles(plain.chart()).filter("Reconstruction error (mm)").size(), 1);
  EXPECT_FALSE(axisTitles(plain.chart()).contains("Weight MSE"));
}

TEST_F(CurveChartTest, ClickingAPointEmitsItsActorAndK) {
  CurveChart c;
  c.resize(700, 500);
  c.setCurve(ada());
  c.setCurve(ben());
  c.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&c));
  QSignalSpy spy(&c, &CurveChart::pointClicked);

  auto clickAt = [&](const QString& actor, QPointF value) {
    QScatterSeries* s = pointsOf(c, actor);
    ASSERT_NE(s, nullptr);
    const QPointF inChart = c.chart()->mapToPosition(value, s);
    const QPoint inView = c.view()->mapFromScene(c.chart()->mapToScene(inChart));
    QTest::mouseClick(c.view()->viewport(), Qt::LeftButton, Qt::NoModifier, inView);
  };
  clickAt("Ben", QPointF(5, 0.05));  // Ben's k = 2
  ASSERT_EQ(spy.count(), 1);
  EXPECT_EQ(spy.at(0).at(0).toString(), "Ben");
  EXPECT_EQ(spy.at(0).at(1).toInt(), 2);
  EXPECT_EQ(c.selectedActor(), "Ben");
  EXPECT_EQ(c.selectedK(), 2);

  clickAt("Ada", c.bestPoint("Ada"));  // inside the best ring: still Ada's k = 4
  ASSERT_EQ(spy.count(), 2);
  EXPECT_EQ(spy.at(1).at(0).toString(), "Ada");
  EXPECT_EQ(spy.at(1).at(1).toInt(), 4);

  // setSelected from the outside moves the ring but does not echo a click.
  c.setSelected("Ada", 2);
  EXPECT_EQ(spy.count(), 2);
  EXPECT_EQ(c.selectedK(), 2);

  // A slot may replace the curves while the clicked series is still emitting.
  QObject::connect(&c, &CurveChart::pointClicked, &c, [&c] {
    c.clear();
    c.setCurve(ben());
  });
  clickAt("Ben", QPointF(16, 0.01));
  ASSERT_EQ(spy.count(), 3);
  EXPECT_EQ(spy.at(2).at(1).toInt(), 4);
  QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  EXPECT_EQ(c.seriesCount(), 1);
  EXPECT_EQ(c.pointCount("Ben"), 2);
}

TEST_F(CurveChartTest, CurveFromARealAnalysis) {
  const Study study = makeDemoStudy();
  AnalysisParameters p;
  p.pfa.restarts = 5;
  p.pfa.kMax = 6;
  CurveChart c;
  for (const Actor& actor : study.actors) {
    const ActorAnalysis a = analyzeActor(actor, p);
    const ActorCurve curve = curveFromAnalysis(a);
    ASSERT_EQ(curve.size(), static_cast<int>(a.sweep.size()));
    EXPECT_FALSE(curve.reconstruction);
    c.setCurve(curve);
    int finite = 0;
    for (const SweepPoint& s : a.sweep) finite += std::isfinite(s.error);
    EXPECT_EQ(c.pointCount(curve.actor), finite);
    ASSERT_GE(a.best, 0);
    const SweepPoint& best = a.sweep[a.best];
    EXPECT_EQ(c.bestPoint(curve.actor),
              QPointF(static_cast<double>(best.faceMarkers.size()), best.error));
    EXPECT_TRUE(describePoint(curve, a.best).contains("best set"));
  }
  EXPECT_EQ(c.seriesCount(), static_cast<int>(study.actors.size()));
}

TEST(CurveModel, DescribesAPoint) {
  const ActorCurve c = ada();
  const QString text = describePoint(c, 2);
  EXPECT_TRUE(text.contains("Ada"));
  EXPECT_TRUE(text.contains("k = 4"));
  EXPECT_TRUE(text.contains("14 markers"));
  EXPECT_TRUE(text.contains("Weight MSE = 0.005"));
  EXPECT_TRUE(text.contains("best set"));
  EXPECT_TRUE(describePoint(ben(), 1).contains("undetermined"));
  EXPECT_TRUE(describePoint(c, 9).isEmpty());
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
