#pragma once
// The main window with the demo study loaded, shown on the X display (xvfb-run), for every
// test of the window; and waiting for a signal without a fixed sleep.
#include <gtest/gtest.h>

#include <QImage>
#include <QSignalSpy>
#include <QTest>
#include <filesystem>
#include <memory>

#include "gui/animation_view.h"
#include "gui/main_window.h"
#include "gui/vtk_view.h"
#include "temp_folder.h"

extern bool markerlabHaveDisplay;

namespace markerlab::test {

using gui::MainWindow;

// Waits for `spy` to have a signal, up to `ms`, keeping the event loop running.
inline bool waitFor(QSignalSpy& spy, int ms) {
  return spy.count() > 0 || spy.wait(ms);
}

// Waits until the animation shows the set of `k` (solved now, or shown already: asking again
// for the set on view solves nothing).
inline bool waitForSet(gui::AnimationView& animation, int k, int ms = 20000) {
  QSignalSpy ready(&animation, &gui::AnimationView::setWeightsReady);
  while (animation.shownK() != k)
    if (!ready.wait(ms)) return false;
  return true;
}

class MainWindowTest : public markerlab::test::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!markerlabHaveDisplay) GTEST_SKIP() << "no X display: run the GUI tests under xvfb-run";
    window_ = std::make_unique<MainWindow>();
    window_->resize(1400, 900);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
    window_->openDemoStudy();
    ASSERT_TRUE(waitFor(loaded, 60000)) << "the demo study did not load";
  }
  void analyse(int restarts, int kMax = 0, SolverMode solver = SolverMode::Bounded) {
    AnalysisParameters p;
    p.pfa.restarts = restarts;
    p.pfa.kMax = kMax;
    p.solver = solver;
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
  // A fresh folder in the test's own.
  QString tempDir(const QString& what) {
    const std::filesystem::path dir = dir_ / what.toStdString();
    std::filesystem::create_directories(dir);
    return QString::fromStdString(dir.string());
  }
  std::unique_ptr<MainWindow> window_;
};

}  // namespace markerlab::test
