// Choosing a layout by hand on screen (issue 12, item 1): clicks on the head and ticks in the
// list take markers in and out, pairs together unless unlocked, with undo and redo; the edited
// set is the current set of every view, and the error it shows is what core computes for the
// same set, recomputed here from the evaluator itself; it saves as a layout that reads back,
// and starts from a layout file. Needs an X display (xvfb-run).
#include <gtest/gtest.h>

#include <QDir>
#include <QListWidget>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/evaluation/set_error.h"
#include "core/selection/random_layouts.h"
#include "core/study/detail/selector_runs.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "gui/head_scene.h"
#include "gui/layout_edit_panel.h"
#include "gui/main_window.h"
#include "gui/set_editor.h"
#include "gui/shape_chart.h"
#include "gui/vtk_view.h"
#include "io/layout_io.h"
#include "main_window_fixture.h"

using namespace markerlab;
using namespace markerlab::gui;
using markerlab::test::waitFor;

namespace {

// What the panel should show for a set, computed from core's evaluator directly: the error on
// every frame, the mean over the folds' held-out frames, the shapes' RMSE and the percentile
// among the random layouts of its size.
struct Expected {
  double error = 0.0, heldOut = 0.0, percentile = 0.0;
  std::vector<double> shapeRmse;
};

class LayoutEditorTest : public markerlab::test::MainWindowTest {
 protected:
  // Folds and random layouts, for the held-out error and the rank; `compare`: layouts to
  // score beside the selectors.
  void analyseForEditing(std::vector<LayoutToCompare> compare = {}) {
    AnalysisParameters p;
    p.pfa.restarts = 3;
    p.pfa.kMax = 6;
    p.folds = 2;
    p.randomDraws = 12;
    p.compare = std::move(compare);
    QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
    window_->runAnalysis(p);
    ASSERT_TRUE(waitFor(done, 180000));
    ASSERT_FALSE(done.takeFirst().at(0).toBool()) << "cancelled";
  }
  LayoutEditPanel& panel() { return *window_->layoutEditor(); }
  // Waits until the panel shows the score of the set it edits now.
  bool waitForScore(int ms = 30000) {
    QSignalSpy scored(&panel(), &LayoutEditPanel::scored);
    while (!panel().scoreIsCurrent())
      if (!scored.wait(ms)) return false;
    return true;
  }
  Expected expected(const std::vector<int>& set) {
    auto r = window_->result(window_->currentActor());
    const AnalysisParameters& p = window_->parameters();
    const WeightSolver solver(r->basis->shapesMm, p.solver);
    const SetErrorEvaluator evaluator(solver, r->displacementsMm, r->frameUsed,
                                      r->referenceWeights);
    Expected e;
    const SetError all = evaluator.evaluate(set);
    e.error = all.mse();
    e.shapeRmse = all.shapeRmse();
    for (int fold = 0; fold < p.folds; ++fold) {
      const FrameSelection held = detail::heldOutFrames(r->frameUsed, fold, p.folds);
      e.heldOut += evaluator.evaluate(set, &held).mse() / p.folds;
    }
    const FrameSelection frames =
        everyNthFrame(r->frameUsed, strideForFrames(r->frameUsed, p.randomFrames));
    const double mine = evaluator.evaluate(set, &frames).mse();
    const detail::SelectionUnits units =
        detail::selectionUnits(window_->study()->study.actors[0].layout);
    int below = 0, draws = 0;
    for (const auto& layout :
         randomUnitLayouts(units.sizes, static_cast<int>(set.size()), p.randomDraws, p.pfa.seed)) {
      below += evaluator.evaluate(units.faceMarkersOf(layout), &frames).mse() < mine;
      ++draws;
    }
    e.percentile = 100.0 * below / draws;
    return e;
  }
  void expectShows(const std::vector<int>& set) {
    ASSERT_TRUE(panel().scoreIsCurrent());
    const Expected e = expected(set);
    const LayoutScore& s = *panel().score();
    EXPECT_EQ(s.set.faceMarkers, set);
    EXPECT_DOUBLE_EQ(s.set.error, e.error);
    ASSERT_TRUE(s.set.errorHeldout);
    EXPECT_NEAR(*s.set.errorHeldout, e.heldOut, 1e-12 * e.heldOut);
    EXPECT_DOUBLE_EQ(s.randomPercentile, e.percentile);
    EXPECT_EQ(s.randomDraws, 12);
    const QString text = panel().scoreText();
    EXPECT_TRUE(text.contains(QString::number(e.error, 'g', 4))) << text.toStdString();
    EXPECT_TRUE(text.contains(QString::number(e.heldOut, 'g', 4))) << text.toStdString();
    EXPECT_TRUE(text.contains(QString("%1 % of 12 random layouts").arg(e.percentile, 0, 'f', 0)))
        << text.toStdString();
    // The bars are the set's own per-shape errors.
    ASSERT_EQ(window_->shapeChart()->setCount() >= 1, true);
    EXPECT_EQ(window_->shapeChart()->setLabel(0), QString("edited: %1 markers").arg(set.size()));
    for (std::size_t shape = 0; shape < e.shapeRmse.size(); ++shape)
      EXPECT_DOUBLE_EQ(window_->shapeChart()->value(0, static_cast<int>(shape)),
                       e.shapeRmse[shape]);
    // The chart's point of the edited set is ringed as the current set.
    EXPECT_EQ(window_->chart()->pointCount(window_->currentActor(), kEdited), 1);
    EXPECT_EQ(window_->chart()->selected(), window_->currentSet());
  }
  // Where the head view shows a face marker (widget pixels), rendered now.
  QPoint whereShown(int faceMarker) {
    renderHead();
    auto r = window_->result(window_->currentActor());
    const Eigen::Vector2d d = window_->headScene()->project(r->faceMarkerLayoutIndex[faceMarker]);
    const double ratio = window_->headView()->devicePixelRatioF();
    return QPoint(static_cast<int>(d.x() / ratio),
                  static_cast<int>(window_->headView()->height() - d.y() / ratio));
  }
  bool reachable(int faceMarker) {
    auto r = window_->result(window_->currentActor());
    return window_->markerAt(whereShown(faceMarker)) == r->faceMarkerLayoutIndex[faceMarker];
  }
  // Clicks a face marker where the head view shows it; false when it is hidden there.
  bool clickFaceMarker(int faceMarker) {
    if (!reachable(faceMarker)) return false;
    QTest::mouseClick(window_->headView(), Qt::LeftButton, {}, whereShown(faceMarker));
    return true;
  }
  // A face marker outside the set with a mirror partner that a click reaches.
  int pairedMarkerOutside(const std::vector<int>& partners) {
    for (int m = 0; m < static_cast<int>(partners.size()); ++m)
      if (partners[m] >= 0 && !std::binary_search(panel().set().begin(), panel().set().end(), m) &&
          reachable(m))
        return m;
    return -1;
  }
};

}  // namespace

TEST_F(LayoutEditorTest, ClickingMarkersOnTheHeadEditsTheSetAndShowsCoresError) {
  ASSERT_NO_FATAL_FAILURE(analyseForEditing());
  auto r = window_->result("Ada");
  window_->selectK(r->sweep.front().k);
  window_->editCurrentSet();
  ASSERT_TRUE(panel().active());
  EXPECT_EQ(panel().set(), r->sweep.front().faceMarkers);
  // The edited set is the current set of the title, the head and the chart.
  const int count = static_cast<int>(r->sweep.front().faceMarkers.size());
  EXPECT_EQ(window_->selection().selector(), kEdited);
  EXPECT_TRUE(window_->windowTitle().contains(QString("edited: %1 markers").arg(count)))
      << window_->windowTitle().toStdString();
  EXPECT_TRUE(window_->headScene()->showsMembership());
  ASSERT_TRUE(waitForScore());
  ASSERT_NO_FATAL_FAILURE(expectShows(panel().set()));
  // Started from PFA's set: its error as the analysis computed it.
  EXPECT_EQ(panel().score()->set.error, r->sweep.front().error);

  // A click on a paired marker outside the set takes it in with its partner.
  const Layout& layout = window_->study()->study.actors[0].layout;
  const std::vector<int> partners = mirrorPartners(*r, layout);
  const int marker = pairedMarkerOutside(partners);
  ASSERT_GE(marker, 0) << "no paired marker outside the set to click";
  ASSERT_TRUE(clickFaceMarker(marker));
  EXPECT_TRUE(std::binary_search(panel().set().begin(), panel().set().end(), marker));
  EXPECT_TRUE(std::binary_search(panel().set().begin(), panel().set().end(), partners[marker]));
  EXPECT_EQ(static_cast<int>(panel().set().size()), count + 2);
  EXPECT_TRUE(panel().listChecked(marker));
  EXPECT_TRUE(panel().listChecked(partners[marker]));
  EXPECT_TRUE(window_->windowTitle().contains(QString("edited: %1 markers").arg(count + 2)));
  ASSERT_TRUE(waitForScore());
  ASSERT_NO_FATAL_FAILURE(expectShows(panel().set()));
  std::printf("click to scores shown: %.1f ms (demo study; not asserted)\n",
              panel().lastLatencyMs());

  // Unlocked, a tick in the list moves the partner alone.
  panel().setPairsLocked(false);
  QListWidgetItem* item = panel().list()->item(partners[marker]);
  item->setCheckState(Qt::Unchecked);
  EXPECT_TRUE(std::binary_search(panel().set().begin(), panel().set().end(), marker));
  EXPECT_FALSE(std::binary_search(panel().set().begin(), panel().set().end(), partners[marker]));
  ASSERT_TRUE(waitForScore());
  ASSERT_NO_FATAL_FAILURE(expectShows(panel().set()));

  // Undo brings the partner back, redo takes it out again.
  const std::vector<int> alone = panel().set();
  ASSERT_TRUE(panel().undo());
  EXPECT_TRUE(std::binary_search(panel().set().begin(), panel().set().end(), partners[marker]));
  EXPECT_TRUE(panel().listChecked(partners[marker]));
  ASSERT_TRUE(panel().undo());
  EXPECT_EQ(panel().set(), r->sweep.front().faceMarkers);
  ASSERT_TRUE(panel().redo());
  ASSERT_TRUE(panel().redo());
  EXPECT_EQ(panel().set(), alone);
  ASSERT_TRUE(waitForScore());
  ASSERT_NO_FATAL_FAILURE(expectShows(alone));

  // The picture of the user guide's "Choosing a layout by hand".
  QDir().mkpath(MARKERLAB_OUTPUT_DIR);
  window_->grab().save(QString(MARKERLAB_OUTPUT_DIR) + "/layout_editor.png");
}

TEST_F(LayoutEditorTest, AFastRunOfClicksScoresAtMostOneSetAtATimeAndShowsTheLast) {
  ASSERT_NO_FATAL_FAILURE(analyseForEditing());
  auto r = window_->result("Ada");
  window_->selectK(r->sweep.back().k);
  window_->editCurrentSet();
  const int before = panel().scoresStarted();
  for (int i = 0; i < 20; ++i) panel().toggle(i % static_cast<int>(r->faceMarkerNames.size()));
  ASSERT_TRUE(waitForScore());
  EXPECT_EQ(panel().mostScoresAtOnce(), 1);
  EXPECT_LT(panel().scoresStarted() - before, 21) << "every change scored: no request dropped";
  ASSERT_NO_FATAL_FAILURE(expectShows(panel().set()));
}

TEST_F(LayoutEditorTest, TheEditedSetSavesAsALayoutThatReadsBackAndStartsAnEdit) {
  ASSERT_NO_FATAL_FAILURE(analyseForEditing());
  auto r = window_->result("Ada");
  const Layout& layout = window_->study()->study.actors[0].layout;
  const std::vector<int> partners = mirrorPartners(*r, layout);
  window_->selectK(r->sweep.front().k);
  window_->editCurrentSet();
  // One marker of a pair alone: the saved layout must not name its missing mirror.
  panel().setPairsLocked(false);
  int lone = -1;
  for (int m : panel().set())
    if (partners[m] >= 0 && lone < 0) lone = m;
  ASSERT_GE(lone, 0);
  panel().toggle(partners[lone]);
  const std::vector<int> edited = panel().set();
  const QString path = tempDir("layouts") + "/Ada.edited.layout.json";
  window_->saveEditedLayout(path);
  const Layout back = readLayout(path.toStdString());  // validates the mirrors
  std::vector<std::string> faceNames, headNames;
  for (int m : back.faceMarkers()) faceNames.push_back(back.markers[m].name);
  for (int m : back.headMarkers()) headNames.push_back(back.markers[m].name);
  std::vector<std::string> expectedNames;
  for (int m : edited) expectedNames.push_back(r->faceMarkerNames[m]);
  EXPECT_EQ(faceNames, expectedNames);
  EXPECT_EQ(headNames.size(), layout.headMarkers().size());
  EXPECT_TRUE(back.markers[back.indexOf(r->faceMarkerNames[lone])].mirror.empty());

  // Another set current, then an edit started from the saved file: the same set.
  window_->selectK(r->sweep.back().k);
  window_->editLayoutFile(path);
  EXPECT_EQ(panel().set(), edited);
  ASSERT_TRUE(waitForScore());
  ASSERT_NO_FATAL_FAILURE(expectShows(edited));

  // A layout naming a marker the actor does not have: said, and the edit is unchanged.
  Layout foreign = back;
  foreign.markers[static_cast<std::size_t>(back.faceMarkers().front())].name = "NotOnAda";
  foreign.markers[static_cast<std::size_t>(back.faceMarkers().front())].mirror.clear();
  const QString foreignPath = tempDir("layouts") + "/foreign.layout.json";
  writeLayout(foreignPath.toStdString(), foreign);
  window_->editLayoutFile(foreignPath);
  EXPECT_EQ(panel().set(), edited);
}

TEST_F(LayoutEditorTest, SetsWithoutFrequenciesShowKeptAndDroppedNotAFrequencyBar) {
  // A lab's layout of every third face marker: a set without restarts, like greedy's.
  const Layout& layout = window_->study()->study.actors[0].layout;
  LayoutToCompare lab{"lab.layout.json", {}};
  for (std::size_t i = 0; i < layout.faceMarkers().size(); i += 3)
    lab.faceMarkers.push_back(layout.markers[layout.faceMarkers()[i]].name);
  ASSERT_NO_FATAL_FAILURE(analyseForEditing({lab}));
  auto r = window_->result("Ada");
  ASSERT_EQ(r->compared.size(), 1u);
  const SelectedSet& g = r->compared.front().set;
  window_->selectSet(
      {"Ada", kComparedPrefix + "lab.layout.json", static_cast<int>(g.faceMarkers.size()), 0});
  EXPECT_EQ(window_->selection().selector(), kComparedPrefix + "lab.layout.json");
  EXPECT_TRUE(window_->headScene()->showsMembership());
  EXPECT_FALSE(window_->headScene()->scalarBarShown());
  // A kept marker in the kept colour where the view draws it (around its centre: the cage's
  // black wires cross it). Lit and shaded: the colour's channel order, not its exact value.
  const QImage image = renderHead();
  const Eigen::Vector2d d =
      window_->headScene()->project(r->faceMarkerLayoutIndex[g.faceMarkers.front()]);
  const Eigen::Vector3d kept = HeadScene::membershipColour(true);
  ASSERT_GT(kept.z(), kept.x() + 0.5);
  int blue = 0;
  for (int dy = -6; dy <= 6; ++dy)
    for (int dx = -6; dx <= 6; ++dx) {
      const QColor c = image.pixelColor(static_cast<int>(d.x()) + dx,
                                        image.height() - 1 - static_cast<int>(d.y()) + dy);
      blue += c.blueF() > c.redF() + 0.3;
    }
  EXPECT_GE(blue, 10) << "no kept colour around the kept marker";
  // PFA's set: frequencies again, with their bar.
  window_->selectK(r->sweep.front().k);
  EXPECT_FALSE(window_->headScene()->showsMembership());
  EXPECT_TRUE(window_->headScene()->scalarBarShown());
}

// A measurement, not a test: the time from a change of the edited set to its scores shown, on
// the virtual actors with the tool's defaults (2 folds, 100 random layouts per size), changes
// half a second apart as a person clicks. Run with MARKERLAB_MEASURE_EDIT_LATENCY=1; the
// figures go to stdout (docs/performance.md).
TEST(LayoutEditorLatency, OnTheVirtualActors) {
  if (!markerlabHaveDisplay || !qEnvironmentVariableIsSet("MARKERLAB_MEASURE_EDIT_LATENCY"))
    GTEST_SKIP() << "a measurement: set MARKERLAB_MEASURE_EDIT_LATENCY=1 (and MARKERLAB_DATA)";
  const QString data = qEnvironmentVariable("MARKERLAB_DATA", "/work/shared/data");
  MainWindow window;
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  QSignalSpy loaded(&window, &MainWindow::studyLoaded);
  window.openStudy(data + "/virtual-actors/virtual.study.json");
  ASSERT_TRUE(waitFor(loaded, 300000));
  AnalysisParameters p = AnalysisParameters::toolDefaults();
  p.greedy = false;  // not what is measured, and minutes of the run
  p.pfa.restarts = 3;
  p.pfa.kMax = 12;
  QSignalSpy done(&window, &MainWindow::analysisFinished);
  window.runAnalysis(p);
  ASSERT_TRUE(waitFor(done, 900000));
  window.selectActor("A");
  auto r = window.result("A");
  window.selectK(r->sweep.back().k);
  window.editCurrentSet();
  LayoutEditPanel& panel = *window.layoutEditor();
  QSignalSpy scored(&panel, &LayoutEditPanel::scored);
  QObject::connect(&panel, &LayoutEditPanel::measured,
                   [](const QString& line) { std::printf("  %s\n", qPrintable(line)); });
  auto settle = [&] {
    while (!panel.scoreIsCurrent()) ASSERT_TRUE(scored.wait(30000));
  };
  settle();
  std::printf(
      "start: %zu markers, first score %.1f ms (the scorer built, its size's random "
      "layouts judged)\n",
      panel.set().size(), panel.lastLatencyMs());
  std::vector<double> latencies;
  for (int marker = 0; marker < 24; marker += 2) {
    QTest::qWait(500);  // a person's pace: the worker warms the sizes around meanwhile
    panel.toggle(marker);
    settle();
    latencies.push_back(panel.lastLatencyMs());
    std::printf("%zu markers: %.1f ms\n", panel.set().size(), latencies.back());
  }
  std::sort(latencies.begin(), latencies.end());
  std::printf("change to scores shown over %zu changes: median %.1f ms, largest %.1f ms\n",
              latencies.size(), latencies[latencies.size() / 2], latencies.back());
}
