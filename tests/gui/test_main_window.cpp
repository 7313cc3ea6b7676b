// The main window as a researcher uses it: open the demo study, run the analysis, look at the
// head and the curves, cancel a long run, export. Needs an X display (xvfb-run).
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QSignalSpy>
#include <QTest>
#include <cmath>
#include <filesystem>

#include "gui/animation_view.h"
#include "gui/curve_chart.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/vtk_view.h"
#include "io/layout_io.h"

extern bool markerlabHaveDisplay;

using namespace markerlab;
using namespace markerlab::gui;

namespace {

// Waits for `spy` to have a signal, up to `ms`, keeping the event loop running.
bool waitFor(QSignalSpy& spy, int ms) {
  return spy.count() > 0 || spy.wait(ms);
}

class MainWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!markerlabHaveDisplay) GTEST_SKIP() << "no X display: run the GUI tests under xvfb-run";
    window_ = std::make_unique<MainWindow>();
    window_->resize(1400, 900);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
    window_->openDemoStudy();
    ASSERT_TRUE(waitFor(loaded, 60000)) << "the demo study did not load";
  }
  void analyse(int restarts, int kMax = 0) {
    AnalysisParameters p;
    p.pfa.restarts = restarts;
    p.pfa.kMax = kMax;
    QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
    window_->runAnalysis(p);
    ASSERT_TRUE(waitFor(done, 120000));
    ASSERT_FALSE(done.takeFirst().at(0).toBool()) << "cancelled";
  }
  // Renders the head view now and returns its framebuffer.
  QImage renderHead() {
    window_->headView()->update();
    QTest::qWait(100);
    return window_->headView()->frame().convertToFormat(QImage::Format_RGB32);
  }
  std::unique_ptr<MainWindow> window_;
};

}  // namespace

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
  const QString dir = QDir::tempPath() + "/markerlab_gui_exports_" +
                      QString::number(QCoreApplication::applicationPid());
  QDir().mkpath(dir);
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
  window_->exportCurveCsv(dir + "/curve.csv");
  QFile csv(dir + "/curve.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  EXPECT_TRUE(csv.readLine().startsWith("actor,k,markers,mse"));
  QDir(dir).removeRecursively();
}

TEST_F(MainWindowTest, AnimationMorphsBothHeadsAndFindsTheWorstFrame) {
  analyse(5);
  AnimationView* animation = window_->animation();
  QSignalSpy ready(animation, &AnimationView::setWeightsReady);
  window_->selectK(window_->result(window_->currentActor())->sweep.front().k);  // a small set
  ASSERT_TRUE(waitFor(ready, 20000));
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
