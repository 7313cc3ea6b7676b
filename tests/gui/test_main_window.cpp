// The main window as a researcher uses it: open the demo study, run the analysis, look at the
// head and the curves, cancel a long run, export. Needs an X display (xvfb-run).
#include <gtest/gtest.h>

#include <QAction>
#include <QChartView>
#include <QCoreApplication>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
#include <limits>

#include "core/animation/shape_focus.h"
#include "demo/demo_study.h"
#include "gui/animation_view.h"
#include "gui/chart_export.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/figures.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/shape_chart.h"
#include "gui/vtk_view.h"
#include "image_compare.h"
#include "main_window_fixture.h"
#include "io/layout_io.h"
#include "io/results_io.h"
#include "io/study_io.h"
#include "plain_weight_solve.h"
#include "small_selectors.h"
#include "temp_folder.h"

extern bool markerlabHaveDisplay;

using namespace markerlab;
using namespace markerlab::gui;

namespace {

using markerlab::test::MainWindowTest;
using markerlab::test::waitFor;
using markerlab::test::waitForSet;

void expectSameSweep(const ActorAnalysis& want, const ActorAnalysis& got) {
  SCOPED_TRACE(want.name);
  EXPECT_EQ(got.best, want.best);
  ASSERT_EQ(got.sweep.size(), want.sweep.size());
  for (std::size_t s = 0; s < want.sweep.size(); ++s) {
    EXPECT_EQ(got.sweep[s].k, want.sweep[s].k);
    EXPECT_EQ(got.sweep[s].faceMarkers, want.sweep[s].faceMarkers);
    EXPECT_EQ(got.sweep[s].frequency, want.sweep[s].frequency);
    EXPECT_EQ(got.sweep[s].error, want.sweep[s].error);
  }
}

// RFC 4180 text as rows of fields, "\n" ending each row. Written here, apart from
// io/csv_writer, so that the test reads the export as a spreadsheet would.
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted && c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
      field += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (!quoted && (c == ',' || c == '\n')) {
      rows.back().push_back(field);
      field.clear();
      if (c == '\n') rows.emplace_back();
    } else {
      field += c;
    }
  }
  EXPECT_FALSE(quoted) << "a quoted field is not closed";
  EXPECT_TRUE(rows.back().empty() && field.empty()) << "the last row has no line end";
  rows.pop_back();
  return rows;
}

}  // namespace

namespace markerlab::gui {
void PrintTo(const ChartSet& s, std::ostream* os) {
  *os << s.actor.toStdString() << " " << s.selector.toStdString() << " " << s.count << " k "
      << s.k;
}
}  // namespace markerlab::gui

TEST_F(MainWindowTest, RunningTheAnalysisFillsTheChartWithOneCurvePerActor) {
  ASSERT_EQ(window_->study()->study.actors.size(), 3u);
  analyse(5);
  EXPECT_EQ(window_->chart()->seriesCount(), 3);
  for (const Actor& actor : window_->study()->study.actors) {
    const QString name = QString::fromStdString(actor.name);
    auto r = window_->result(name);
    ASSERT_TRUE(r) << actor.name;
    EXPECT_EQ(window_->chart()->pointCount(name), static_cast<int>(r->sweep.size()));
    ASSERT_GE(r->best, 0);
    const QPointF best = window_->chart()->bestPoint(name);
    EXPECT_EQ(best.x(), static_cast<double>(r->sweep[r->best].faceMarkers.size()));
    EXPECT_NEAR(best.y(), r->sweep[r->best].error, 1e-12);
  }
  // The head shows the current actor's best set.
  auto first = window_->result(window_->currentActor());
  EXPECT_EQ(window_->currentK(), first->sweep[first->best].k);
}

TEST_F(MainWindowTest, HeadViewShowsFrequencyColoursAtTheMarkersAndPicksThem) {
  analyse(20);
  const QString actorName = window_->currentActor();
  auto r = window_->result(actorName);
  ASSERT_TRUE(r);
  const QImage image = renderHead();
  ASSERT_FALSE(image.isNull());
  HeadScene* scene = window_->headScene();
  const SweepPoint& p = r->sweep[r->best];
  const double ratio = window_->headView()->devicePixelRatioF();
  int checked = 0, matched = 0, picked = 0;
  for (std::size_t i = 0; i < r->faceMarkerLayoutIndex.size(); ++i) {
    const int marker = r->faceMarkerLayoutIndex[i];
    const Eigen::Vector2d d = scene->project(marker);
    const int x = static_cast<int>(std::lround(d.x())),
              y = image.height() - 1 - static_cast<int>(std::lround(d.y()));
    if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) continue;
    ++checked;
    // At a glyph's centre it faces the headlight: the colour is the map's, little shaded.
    const QColor c = image.pixelColor(x, y);
    const Eigen::Vector3d expected = scene->colourOf(p.frequency[i]);
    const bool ring = std::find(p.faceMarkers.begin(), p.faceMarkers.end(), static_cast<int>(i)) !=
                      p.faceMarkers.end();
    const double error =
        std::max({std::abs(c.redF() - expected.x()), std::abs(c.greenF() - expected.y()),
                  std::abs(c.blueF() - expected.z())});
    if (error < 0.2 || ring) ++matched;  // a ring's wire may cross the centre
    const QString name = window_->pickAt(
        QPoint(static_cast<int>(std::lround(d.x() / ratio)),
               static_cast<int>(std::lround(window_->headView()->height() - d.y() / ratio))));
    if (name == QString::fromStdString(r->faceMarkerNames[i])) ++picked;
  }
  ASSERT_GT(checked, 40);
  // Markers hidden behind the nose or another glyph from the front: a few.
  EXPECT_GE(matched, checked * 8 / 10) << matched << " of " << checked;
  EXPECT_GE(picked, checked * 9 / 10) << picked << " of " << checked;
  QDir().mkpath(MARKERLAB_OUTPUT_DIR);
  image.save(QString(MARKERLAB_OUTPUT_DIR) + "/head_view.png");
  window_->grab().save(QString(MARKERLAB_OUTPUT_DIR) + "/main_window.png");
}

TEST_F(MainWindowTest, CancelStopsWithinASecondAndKeepsEarlierResults) {
  analyse(3, 6);
  std::map<std::string, std::size_t> before;
  for (const Actor& a : window_->study()->study.actors)
    before[a.name] = window_->result(QString::fromStdString(a.name))->sweep.size();
  AnalysisParameters slow;
  slow.pfa.restarts = 5000;  // minutes of work
  QSignalSpy progressed(window_.get(), &MainWindow::progressChanged);
  QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
  window_->runAnalysis(slow);
  // Wait until the run is well inside the k-means sweep (its own progress, not a sleep).
  QElapsedTimer waited;
  waited.start();
  while (window_->lastProgress() < 0.05 && waited.elapsed() < 60000) QTest::qWait(20);
  ASSERT_LT(window_->lastProgress(), 0.3) << "the run finished too early to be cancelled";
  QElapsedTimer timer;
  timer.start();
  window_->cancel();
  ASSERT_TRUE(waitFor(done, 5000));
  const qint64 ms = timer.elapsed();
  EXPECT_TRUE(done.takeFirst().at(0).toBool()) << "not reported as cancelled";
  EXPECT_LT(ms, 1000) << "cancel took " << ms << " ms";
  EXPECT_FALSE(window_->busy());
  for (const Actor& a : window_->study()->study.actors) {
    auto r = window_->result(QString::fromStdString(a.name));
    ASSERT_TRUE(r) << a.name;
    EXPECT_EQ(r->sweep.size(), before[a.name]) << a.name;  // the earlier results, intact
  }
  std::printf("cancel returned after %lld ms\n", static_cast<long long>(ms));
}

TEST_F(MainWindowTest, ExportsReadBack) {
  analyse(5);
  const QString dir = tempDir("exports");
  window_->exportSelectionLayout(dir + "/selection.layout.json");
  const Layout layout = readLayout((dir + "/selection.layout.json").toStdString());
  auto r = window_->result(window_->currentActor());
  const SweepPoint& p = r->sweep[r->best];
  EXPECT_EQ(layout.faceMarkers().size(), p.faceMarkers.size());
  EXPECT_EQ(layout.headMarkers().size(), r->headMarkerNames.size());
  window_->exportHeadPng(dir + "/head.png", 1600, 1200, true);
  QFile::copy(dir + "/head.png", QString(MARKERLAB_OUTPUT_DIR) + "/head_export.png");
  const QImage head(dir + "/head.png");
  EXPECT_EQ(head.width(), 1600);
  EXPECT_EQ(head.height(), 1200);
  // The same head with and without the scalar bar: the bar's colours are the difference.
  window_->exportHeadPng(dir + "/with.png", 800, 600, true);
  window_->exportHeadPng(dir + "/bare.png", 800, 600, false);
  auto colourful = [](const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        n += std::max({c.red(), c.green(), c.blue()}) - std::min({c.red(), c.green(), c.blue()}) >
             60;
      }
    return n;
  };
  const QImage with(dir + "/with.png"), bare(dir + "/bare.png");
  EXPECT_EQ(bare.size(), QSize(800, 600));
  // The bar is 40 % of the width and about 2.5 % of the height.
  EXPECT_GT(colourful(with) - colourful(bare), 800 * 600 / 200);
  window_->exportCurveCsv(dir + "/curve.csv");
  QFile csv(dir + "/curve.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  EXPECT_TRUE(csv.readLine().startsWith("actor,k,markers,mse"));
  // A table for a spreadsheet: no number carries more than 6 significant digits.
  int numbers = 0;
  while (!csv.atEnd())
    for (const QByteArray& field : csv.readLine().trimmed().split(',')) {
      bool isNumber = false;
      field.toDouble(&isNumber);
      if (!isNumber) continue;
      ++numbers;
      const QByteArray mantissa = field.split('e').front();
      int digits = 0;
      bool leading = true;
      for (char c : mantissa)
        if (c >= '0' && c <= '9' && !(leading && c == '0')) ++digits, leading = false;
      EXPECT_LE(digits, 6) << field.toStdString();
    }
  EXPECT_GT(numbers, 10);
}

TEST_F(MainWindowTest, AnimationMorphsBothHeadsAndFindsTheWorstFrame) {
  analyse(5);
  AnimationView* animation = window_->animation();
  const int k = window_->result(window_->currentActor())->sweep.front().k;  // a small set
  window_->selectK(k);
  ASSERT_TRUE(waitForSet(*animation, k));
  const int worst = animation->worstFrame();
  for (int f = 0; f < 200; f += 7) EXPECT_LE(animation->errorAt(f), animation->errorAt(worst));
  animation->goToWorstFrame();
  EXPECT_EQ(animation->frame(), worst);
  EXPECT_GT(animation->errorAt(worst), 0.0);
}

TEST_F(MainWindowTest, ALoadErrorNamesTheFileAndKeepsTheStudy) {
  QSignalSpy failed(window_.get(), &MainWindow::loadFailed);
  window_->openStudy("/nonexistent/folder/broken.study.json");
  ASSERT_TRUE(waitFor(failed, 10000));
  EXPECT_TRUE(failed.takeFirst().at(0).toString().contains("broken.study.json: no such file"));
  ASSERT_NE(window_->study(), nullptr);
  EXPECT_EQ(window_->study()->study.actors.size(), 3u);  // what was loaded before stays
  EXPECT_FALSE(window_->busy());
}

TEST_F(MainWindowTest, SavedResultsOpenAgainWithoutRerunning) {
  analyse(5);
  const QString dir = tempDir("results");
  window_->saveResults(dir);
  // A fresh window, as on the next day: the file names the study it came from.
  MainWindow other;
  other.resize(1200, 800);
  other.show();
  QSignalSpy opened(&other, &MainWindow::resultsOpened);
  QSignalSpy ran(&other, &MainWindow::analysisFinished);
  other.openFile(dir + "/results.json");
  ASSERT_TRUE(waitFor(opened, 60000)) << "the results did not open";
  EXPECT_EQ(ran.count(), 0) << "opening results must not run the analysis";
  ASSERT_NE(other.study(), nullptr);
  EXPECT_EQ(other.study()->source, "built-in demo study");
  EXPECT_EQ(other.parameters().pfa.restarts, 5);
  EXPECT_EQ(other.chart()->seriesCount(), 3);
  for (const Actor& a : window_->study()->study.actors) {
    const QString name = QString::fromStdString(a.name);
    ASSERT_TRUE(other.result(name)) << a.name;
    expectSameSweep(*window_->result(name), *other.result(name));
  }
  // The head and the animation work from it as from a run.
  auto r = other.result(other.currentActor());
  EXPECT_EQ(other.currentK(), r->sweep[r->best].k);
  other.selectK(r->sweep.front().k);
  ASSERT_TRUE(waitForSet(*other.animation(), r->sweep.front().k));
  EXPECT_GT(other.animation()->errorAt(other.animation()->worstFrame()), 0.0);
}

TEST_F(MainWindowTest, ResultsWhoseStudyIsGoneAreRefusedAndTheStudyStays) {
  analyse(3, 6);
  const QString dir = tempDir("orphan");
  StudyAnalysis analysis;
  for (const Actor& a : window_->study()->study.actors)
    analysis.actors.push_back(*window_->result(QString::fromStdString(a.name)));
  writeResults(dir.toStdString(), analysis, "test", true, "/nonexistent/gone.study.json");
  QSignalSpy failed(window_.get(), &MainWindow::loadFailed);
  window_->openFile(dir + "/results.json");
  ASSERT_TRUE(waitFor(failed, 10000));
  const QString message = failed.takeFirst().at(0).toString();
  EXPECT_TRUE(
      message.contains("results.json: study: its study /nonexistent/gone.study.json is "
                       "not there any more"))
      << message.toStdString();
  EXPECT_EQ(window_->study()->study.actors.size(), 3u);
  EXPECT_TRUE(window_->result("Ada"));  // the results shown before stay too
  EXPECT_FALSE(window_->busy());
}

TEST_F(MainWindowTest, HoveringAMarkerShowsItsNameMirrorAndFrequency) {
  analyse(5);
  auto r = window_->result(window_->currentActor());
  HeadScene* scene = window_->headScene();
  renderHead();
  const double ratio = window_->headView()->devicePixelRatioF();
  const int height = window_->headView()->height();
  // A face marker with a mirror partner that the pick finds at its own projection.
  for (std::size_t i = 0; i < r->faceMarkerLayoutIndex.size(); ++i) {
    const int marker = r->faceMarkerLayoutIndex[i];
    const LayoutMarker& m = scene->layout().markers[marker];
    const Eigen::Vector2d d = scene->project(marker);
    if (m.mirror.empty() || scene->pick(d.x(), d.y(), 2.0) != marker) continue;
    const QPointF at(d.x() / ratio, height - d.y() / ratio);
    QMouseEvent move(QEvent::MouseMove, at, window_->headView()->mapToGlobal(at), Qt::NoButton,
                     Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(window_->headView(), &move);
    EXPECT_EQ(window_->pickedMarker().toStdString(), m.name);
    const QString info = window_->markerInfo();
    EXPECT_TRUE(info.contains(QString::fromStdString(m.name)));
    EXPECT_TRUE(info.contains("mirror " + QString::fromStdString(m.mirror))) << info.toStdString();
    const SweepPoint& p = r->sweep[r->best];
    EXPECT_TRUE(info.contains(QString("selected in %1 %").arg(100 * p.frequency[i], 0, 'f', 1)))
        << info.toStdString();
    return;
  }
  FAIL() << "no mirrored face marker could be hovered";
}

TEST_F(MainWindowTest, TheAnimationSolvesWithTheRunsSolver) {
  // Unconstrained weights leave [0, 1]; a bounded solve of the set would not match them.
  analyse(5, 0, SolverMode::Unconstrained);
  AnimationView* animation = window_->animation();
  EXPECT_EQ(animation->solverMode(), SolverMode::Unconstrained);
  auto r = window_->result(window_->currentActor());
  const std::vector<int>& set = r->sweep.front().faceMarkers;
  window_->selectK(r->sweep.front().k);
  ASSERT_TRUE(waitForSet(*animation, r->sweep.front().k));
  // The set's and the complete set's weights solved in the test (plain least squares on the
  // normal equations, plain_weight_solve.h), and the view's per-frame error from them.
  const double unbounded = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd setWeights = test::plainTakeWeights(
      r->basis->shapesMm, r->displacementsMm[0], r->frameUsed[0], set, -unbounded, unbounded);
  const Eigen::MatrixXd all = test::plainTakeWeights(
      r->basis->shapesMm, r->displacementsMm[0], r->frameUsed[0],
      r->sweep.back().faceMarkers, -unbounded, unbounded);
  ASSERT_EQ(r->sweep.back().faceMarkers.size(), r->faceMarkerNames.size());
  int compared = 0, outside = 0;
  double largestDifference = 0.0;
  for (int f = 0; f < static_cast<int>(all.rows()); ++f) {
    const Eigen::RowVectorXd d = setWeights.row(f) - all.row(f);
    if (!d.allFinite()) continue;
    ++compared;
    const double error = d.array().square().mean();
    // Two solves written differently round differently: 3e-10 apart at most here.
    const double difference = std::abs(animation->errorAt(f) - error) / (1 + error);
    largestDifference = std::max(largestDifference, difference);
    EXPECT_LT(difference, 1e-8) << "frame " << f;
    // A weight outside [0, 1]: a bounded solve could not have given these weights.
    outside += (setWeights.row(f).array() < 0.0).any() || (setWeights.row(f).array() > 1.0).any();
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(outside, 0) << "no weight of the set leaves [0, 1], so the test proves nothing";
  std::printf("%d frames, %d with weights outside [0, 1], largest relative error difference %.3g\n",
              compared, outside, largestDifference);
}

TEST(ImageCompare, MeasuresTheDifferenceOfEveryChannel) {
  QImage a(10, 10, QImage::Format_RGB32);
  a.fill(qRgb(100, 100, 100));
  QImage b = a;
  b.setPixel(0, 0, qRgb(200, 100, 100));  // one pixel, one channel off by 100
  b.setPixel(1, 0, qRgb(100, 130, 100));  // one pixel off by 30: not "bad"
  const auto d = markerlab::test::imageDifference(a, b);
  EXPECT_DOUBLE_EQ(d.meanAbsolute, 130.0 / 300.0);
  EXPECT_DOUBLE_EQ(d.badFraction, 0.01);
}

// Floating a dock gives its OpenGL widgets a new context: VTK must let go of the old one and
// draw again in the new one.
TEST_F(MainWindowTest, TheHeadsStillDrawAfterTheirDockIsFloated) {
  analyse(3, 6);
  auto* dock = window_->findChild<QDockWidget*>("Animation");
  ASSERT_NE(dock, nullptr);
  VtkView* view = window_->animation()->completeView();
  auto headPixels = [](const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) n += QColor(image.pixel(x, y)).lightness() < 235;
    return n;
  };
  const int docked = headPixels(view->frame());
  EXPECT_GT(docked, 500);
  dock->setFloating(true);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(dock));
  QTest::qWait(100);
  const int floating = headPixels(view->frame());
  EXPECT_GT(floating, 500) << "nothing drawn in the floated dock";
  dock->setFloating(false);
  QTest::qWait(100);
  EXPECT_GT(headPixels(view->frame()), 500) << "nothing drawn once docked again";
}

TEST_F(MainWindowTest, TheSelectionCsvKeepsANameWithACommaAndQuotesInOneCell) {
  // One demo actor under a name a spreadsheet would split at the comma.
  Study study = makeDemoStudy();
  study.actors.resize(1);
  const std::string name = "Lovelace, \"Ada\"";
  study.actors[0].name = name;
  const QString dir = tempDir("csv");
  const std::filesystem::path file = writeStudyFiles(study, dir.toStdString(), "comma");
  QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
  window_->openStudy(QString::fromStdString(file.string()));
  ASSERT_TRUE(waitFor(loaded, 60000)) << "the study did not load";
  ASSERT_EQ(window_->currentActor().toStdString(), name);
  analyse(3, 6);

  window_->exportSelectionCsv(dir + "/selection.csv");
  QFile csv(dir + "/selection.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  const std::vector<std::vector<std::string>> rows = parseCsv(csv.readAll().toStdString());
  auto r = window_->result(window_->currentActor());
  ASSERT_TRUE(r);
  const SweepPoint* p = nullptr;
  for (const SweepPoint& point : r->sweep)
    if (point.k == window_->currentK()) p = &point;
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(rows.size(), 1 + r->faceMarkerNames.size());
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"actor", "k", "marker", "mirror", "frequency", "selected"}));
  // Three restarts: every frequency is 0, 1/3, 2/3 or 1, written with 6 significant digits.
  const Layout& layout = window_->study()->study.actors.front().layout;
  const char* const thirds[] = {"0", "0.333333", "0.666667", "1"};
  int selected = 0;
  for (std::size_t i = 0; i < r->faceMarkerNames.size(); ++i) {
    const std::vector<std::string>& row = rows[i + 1];
    ASSERT_EQ(row.size(), 6u) << "row " << i + 1;
    EXPECT_EQ(row[0], name);
    EXPECT_EQ(row[1], std::to_string(window_->currentK()));
    EXPECT_EQ(row[2], r->faceMarkerNames[i]);
    EXPECT_EQ(row[3], layout.markers[r->faceMarkerLayoutIndex[i]].mirror);
    const long third = std::lround(3 * p->frequency[i]);
    ASSERT_NEAR(3 * p->frequency[i], static_cast<double>(third), 1e-12);
    EXPECT_EQ(row[4], thirds[third]) << r->faceMarkerNames[i];
    selected += row[5] == "1";
  }
  EXPECT_EQ(selected, static_cast<int>(p->faceMarkers.size()));
  QDir(dir).removeRecursively();
}

// Issue 12: a greedy point clicked on the chart is the current set everywhere, its bars stand
// beside PFA's of its size, and a shape clicked on the bars points at its markers on the head
// and at its strongest frame in the animation.
TEST_F(MainWindowTest, AnySetOnTheChartBecomesCurrentAndItsShapesPointAtMarkersAndAFrame) {
  const AnalysisParameters p = markerlab::test::smallSelectorParameters(8);
  QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
  window_->runAnalysis(p);
  ASSERT_TRUE(waitFor(done, 120000));
  const QString actor = window_->currentActor();
  auto r = window_->result(actor);
  ASSERT_TRUE(r && r->selection("greedy") && !r->selection("greedy")->empty());
  EXPECT_EQ(window_->chart()->bandPointCount(actor), static_cast<int>(r->randomBand.size()));
  // A click on the chart makes the set under the pointer current, whichever selector's.
  const SelectedSet& last = r->selection("greedy")->back();
  const QPoint at = window_->chart()->viewPositionOf(
      {actor, "greedy", static_cast<int>(last.faceMarkers.size()), 0});
  ASSERT_GE(at.x(), 0);
  const ChartSet under = window_->chart()->setAt(at);
  ASSERT_TRUE(under.valid());
  QTest::mouseClick(window_->chart()->view()->viewport(), Qt::LeftButton, Qt::NoModifier, at);
  EXPECT_EQ(window_->currentSet(), under);
  EXPECT_EQ(window_->chart()->selected(), under);

  // A greedy set of a size PFA also has, so that the bars have a second set.
  const SelectedSet* greedy = nullptr;
  const SweepPoint* same = nullptr;
  for (const SelectedSet& s : *r->selection("greedy"))
    for (const SweepPoint& sp : r->sweep)
      if (!greedy && sp.faceMarkers.size() == s.faceMarkers.size()) greedy = &s, same = &sp;
  ASSERT_NE(greedy, nullptr) << "no greedy set with as many markers as a PFA set";
  const ChartSet set{actor, "greedy", static_cast<int>(greedy->faceMarkers.size()), 0};
  window_->selectSet(set);
  EXPECT_EQ(window_->currentSet(), set);
  EXPECT_EQ(window_->chart()->selected(), set);
  // Through the window's one current selection: the title and the tree say so too, and no
  // k of PFA's sweep is current (the selection CSV, which holds its frequencies, is off).
  EXPECT_EQ(window_->selection().selector(), "greedy");
  EXPECT_EQ(window_->currentK(), -1);
  EXPECT_TRUE(window_->windowTitle().contains(QString(", greedy: %1 markers").arg(set.count)))
      << window_->windowTitle().toStdString();
  EXPECT_EQ(window_->selectedTreeActor(), actor);
  EXPECT_FALSE(window_->action("exportSelectionCsv")->isEnabled());
  EXPECT_TRUE(window_->action("exportSelectionLayout")->isEnabled());
  // The layout export takes the current set, whichever selector chose it.
  const QString file = tempDir("export") + "/greedy.layout.json";
  window_->exportSelectionLayout(file);
  const Layout exported = readLayout(file.toStdString());
  ASSERT_EQ(exported.faceMarkers().size(), greedy->faceMarkers.size());
  for (int m : greedy->faceMarkers) {
    bool found = false;
    for (const LayoutMarker& lm : exported.markers) found = found || lm.name == r->faceMarkerNames[m];
    EXPECT_TRUE(found) << r->faceMarkerNames[m];
  }

  ShapeErrorChart* bars = window_->shapeChart();
  ASSERT_EQ(bars->setCount(), 2);
  EXPECT_EQ(bars->setLabel(0), QString("greedy, %1 markers").arg(set.count));
  EXPECT_TRUE(bars->setLabel(1).startsWith(QString("PFA, %1 markers").arg(set.count)));
  ASSERT_EQ(greedy->shapeRmse.size(), r->basis->shapeNames.size());
  for (std::size_t s = 0; s < greedy->shapeRmse.size(); ++s)
    EXPECT_EQ(bars->value(0, static_cast<int>(s)), greedy->shapeRmse[s]);

  // The worst shape of the set, clicked on its row.
  const int shape = bars->rowOrder().front();
  QTest::mouseClick(bars->view()->viewport(), Qt::LeftButton, Qt::NoModifier,
                    bars->viewPositionOfRow(shape));
  EXPECT_EQ(bars->highlightedShape(), shape);
  std::vector<int> expected;
  for (int m : markersSeeingShape(*r->basis, shape, 6, 0.5))
    expected.push_back(r->faceMarkerLayoutIndex[m]);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(window_->headScene()->highlighted(), expected);
  const int frame = strongestFrame(r->referenceWeights.front(), shape);
  ASSERT_GE(frame, 0);
  EXPECT_EQ(window_->animation()->frame(), frame);
  EXPECT_GT(r->referenceWeights.front()(frame, shape), 0.5);  // the shape is really held there

  // Back to a PFA point: the k slider's set again, bars of that set alone.
  window_->selectK(same->k);
  EXPECT_EQ(window_->currentSet().selector, "pfa");
  EXPECT_EQ(bars->setCount(), 1);
  EXPECT_TRUE(window_->headScene()->highlighted().empty());
}
