// The per-expression bars, headless: values, the worst shape on top, the second set beside the
// first, and a click on a row naming the basis shape.
#include <gtest/gtest.h>

#include <QApplication>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QHorizontalBarSeries>
#include <QSignalSpy>
#include <QTest>
#include <cmath>

#include "gui/shape_chart.h"
#include "gui/shape_model.h"

using namespace markerlab;
using namespace markerlab::gui;

namespace {

QHorizontalBarSeries* barsOf(const ShapeErrorChart& c) {
  for (QAbstractSeries* s : c.chart()->series())
    if (auto* b = qobject_cast<QHorizontalBarSeries*>(s)) return b;
  return nullptr;
}

const QStringList kShapes{"jawOpen", "eyeBlink_L", "smile", "browUp"};

}  // namespace

TEST(ShapeErrorChart, BarsOfTheCurrentSetBesideASecondWorstOnTop) {
  ShapeErrorChart c;
  c.setBars(kShapes, {"greedy, 24 markers", {0.02, 0.31, 0.05, 0.0}},
            ShapeBars{"PFA, 24 markers (k = 12)", {0.03, 0.40, 0.02, 0.01}});
  EXPECT_EQ(c.setCount(), 2);
  EXPECT_EQ(c.rowOrder(), (std::vector<int>{1, 2, 0, 3}));  // eyeBlink_L worst, then smile
  EXPECT_EQ(c.value(0, 1), 0.31);
  EXPECT_EQ(c.value(1, 1), 0.40);
  EXPECT_TRUE(std::isnan(c.value(2, 0)));
  QHorizontalBarSeries* series = barsOf(c);
  ASSERT_NE(series, nullptr);
  ASSERT_EQ(series->count(), 2);
  EXPECT_EQ(series->barSets()[0]->label(), "greedy, 24 markers");
  EXPECT_EQ(series->barSets()[1]->label(), "PFA, 24 markers (k = 12)");
  // Bars run bottom to top: the last value is the top row, the worst shape.
  QBarSet* first = series->barSets()[0];
  ASSERT_EQ(first->count(), 4);
  EXPECT_EQ(first->at(3), 0.31);
  EXPECT_EQ(first->at(0), 0.0);

  // A second set without the first, or with the wrong number of shapes, is not drawn.
  c.setBars(kShapes, {"greedy", {0.1, 0.2}}, ShapeBars{"PFA", {0.1, 0.2, 0.3, 0.4}});
  EXPECT_EQ(c.setCount(), 0);
  c.setBars(kShapes, {"greedy", {0.1, 0.2, 0.3, 0.4}});
  EXPECT_EQ(c.setCount(), 1);
  c.clear();
  EXPECT_EQ(c.setCount(), 0);
}

TEST(ShapeErrorChart, ClickingARowNamesItsShape) {
  ShapeErrorChart c;
  c.resize(500, 400);
  c.setBars(kShapes, {"greedy, 24 markers", {0.02, 0.31, 0.05, 0.0}});
  c.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&c));
  QSignalSpy clicked(&c, &ShapeErrorChart::shapeClicked);
  for (int shape : {1, 3, 0}) {
    const QPoint row = c.viewPositionOfRow(shape);
    EXPECT_EQ(c.shapeAt(row), shape);
    QTest::mouseClick(c.view()->viewport(), Qt::LeftButton, Qt::NoModifier, row);
    ASSERT_FALSE(clicked.isEmpty());
    EXPECT_EQ(clicked.takeLast().at(0).toInt(), shape);
    EXPECT_EQ(c.highlightedShape(), shape);
  }
  EXPECT_EQ(c.shapeAt(QPoint(2, 2)), -1);  // the chart's corner: no shape
}

TEST(ShapeModel, TheBarsOfASetAndOfPfasOfItsSize) {
  ActorAnalysis a;
  a.basis = MocapBasis{};
  a.basis->shapeNames = {"jawOpen", "smile"};
  SweepPoint p;
  p.k = 3;
  p.faceMarkers = {0, 1, 2, 3};
  a.sweep = {p};
  SelectedSet pfa;
  pfa.k = 3;
  pfa.faceMarkers = p.faceMarkers;
  pfa.shapeRmse = {0.1, 0.2};
  SelectedSet greedy;
  greedy.faceMarkers = {0, 2, 4, 5};
  greedy.shapeRmse = {0.05, 0.07};
  a.selections = {{"pfa", {pfa}}, {"greedy", {greedy}}};
  EXPECT_EQ(shapeNamesOf(a), (QStringList{"jawOpen", "smile"}));
  const auto bars = barsOf(a, "greedy", 4);
  ASSERT_TRUE(bars);
  EXPECT_EQ(bars->label, "greedy, 4 markers");
  EXPECT_EQ(bars->rmse, greedy.shapeRmse);
  const auto beside = pfaBarsBeside(a, "greedy", 4);
  ASSERT_TRUE(beside);
  EXPECT_EQ(beside->label, "PFA, 4 markers (k = 3)");
  EXPECT_EQ(beside->rmse, pfa.shapeRmse);
  EXPECT_FALSE(pfaBarsBeside(a, "pfa", 4));  // PFA beside itself says nothing
  EXPECT_FALSE(barsOf(a, "greedy", 5));
}
