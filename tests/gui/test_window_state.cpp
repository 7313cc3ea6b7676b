// One current actor and set on every view, nothing stale after another study opens, nothing
// lost to a cancelled run or an unanswered question, and the animation's one solver thread
// (issue 12, items 4 to 7). Needs an X display (xvfb-run).
#include <gtest/gtest.h>

#include <vtkRenderer.h>
#include <QChartView>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QSemaphore>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>
#include <QTreeWidget>
#include <QXYSeries>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "demo/demo_study.h"
#include "gui/analysis_job.h"
#include "gui/animation_view.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/run_dialog.h"
#include "gui/set_solve_worker.h"
#include "gui/vtk_view.h"
#include "io/results_io.h"
#include "io/study_io.h"
#include "main_window_fixture.h"

using namespace markerlab;
using namespace markerlab::gui;
using markerlab::test::waitFor;
using markerlab::test::waitForSet;

namespace {

class WindowStateTest : public markerlab::test::MainWindowTest {
 protected:
  // Records every discard question and answers it with `answer_` (true: Discard, false:
  // Cancel), or Save while `save_` is set.
  void answerDiscard(bool answer) {
    answer_ = answer;
    window_->setDiscardQuestion([this](const QString& title, const QString& text, bool canSave) {
      questions_.push_back(title + ": " + text);
      offeredSave_.push_back(canSave);
      if (save_) return MainWindow::UnsavedAnswer::Save;
      return answer_ ? MainWindow::UnsavedAnswer::Discard : MainWindow::UnsavedAnswer::Cancel;
    });
  }
  // Starts a run of minutes and waits (on its own progress) until it is under way.
  void startLongRun() {
    AnalysisParameters slow;
    slow.pfa.restarts = 5000;
    window_->runAnalysis(slow);
    while (window_->lastProgress() < 0.01 && window_->jobState() == JobState::Analysing)
      QTest::qWait(20);
    ASSERT_EQ(window_->jobState(), JobState::Analysing);
  }
  // Cancels what runs and waits for the end.
  void cancelAndWait() {
    QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
    window_->cancel();
    ASSERT_TRUE(waitFor(done, 10000));
  }
  // Picks the current actor's first face marker where the head view shows it.
  void pickFirstFaceMarker() {
    renderHead();
    const Eigen::Vector2d d = window_->headScene()->project(
        window_->result(window_->currentActor())->faceMarkerLayoutIndex.front());
    const double ratio = window_->headView()->devicePixelRatioF();
    window_->pickAt(QPoint(static_cast<int>(d.x() / ratio),
                           static_cast<int>(window_->headView()->height() - d.y() / ratio)));
  }
  bool answer_ = true;
  bool save_ = false;
  std::vector<QString> questions_;
  std::vector<bool> offeredSave_;
};

bool enabled(const MainWindow& w, const char* action) {
  QAction* a = w.action(action);
  EXPECT_NE(a, nullptr) << action;
  return a && a->isEnabled();
}

// The threads of this process, as the kernel counts them.
int threadCount() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  return -1;
}

// The colour the chart draws an actor's points in.
QColor chartColour(const CurveChart& chart, const QString& actor) {
  for (QAbstractSeries* s : chart.chart()->series())
    if (s->name() == actor) return qobject_cast<QXYSeries*>(s)->color();
  return {};
}

}  // namespace

TEST_F(WindowStateTest, ClickingAnotherActorsPointMovesTitleTreeHeadChartAndAnimation) {
  EXPECT_EQ(window_->windowTitle(), "demo study — Ada[*] — MarkerLab");
  EXPECT_EQ(window_->selectedTreeActor(), "Ada");
  analyse(3, 6);
  auto cleo = window_->result("Cleo");
  ASSERT_TRUE(cleo);
  const int k = cleo->sweep.front().k;
  ASSERT_NE(window_->currentActor(), "Cleo");
  // Hover a marker of Ada's head, so that the line under the head speaks of Ada's set.
  pickFirstFaceMarker();
  ASSERT_TRUE(window_->markerInfo().contains("selected in")) << window_->markerInfo().toStdString();
  // What the chart reports of a click on a point of Cleo's PFA curve.
  emit window_->chart()->setClicked(
      {"Cleo", kPfa, static_cast<int>(cleo->sweep.front().faceMarkers.size()), k});
  EXPECT_EQ(window_->markerInfo(), kMarkerInfoHint) << "the hover line speaks of Ada's k";  // as a click on the chart reports it
  EXPECT_EQ(window_->windowTitle(), QString("demo study — Cleo, k = %1[*] — MarkerLab").arg(k));
  EXPECT_TRUE(window_->isWindowModified()) << "a run's results are not saved yet";
  EXPECT_EQ(window_->selectedTreeActor(), "Cleo");
  EXPECT_EQ(window_->currentK(), k);
  EXPECT_EQ(window_->chart()->selectedActor(), "Cleo");
  EXPECT_EQ(window_->chart()->selectedK(), k);
  ASSERT_NE(window_->animation()->analysis(), nullptr);
  EXPECT_EQ(window_->animation()->analysis()->name, "Cleo");
  ASSERT_TRUE(waitForSet(*window_->animation(), k));
  // The per-frame line in Cleo's colour, not Ada's.
  const QColor colour = chartColour(*window_->chart(), "Cleo");
  ASSERT_TRUE(colour.isValid());
  EXPECT_NE(colour, chartColour(*window_->chart(), "Ada"));
  EXPECT_EQ(window_->animation()->lineColour(), colour);
  // And a click on Ben's row in the tree moves everything to Ben.
  QTreeWidget* tree = window_->findChild<QTreeWidget*>();
  ASSERT_NE(tree, nullptr);
  QTreeWidgetItem* ben = tree->findItems("Ben", Qt::MatchExactly).value(0);
  ASSERT_NE(ben, nullptr);
  emit tree->itemClicked(ben, 0);
  EXPECT_EQ(window_->currentActor(), "Ben");
  EXPECT_EQ(window_->selectedTreeActor(), "Ben");
  EXPECT_EQ(window_->chart()->selectedActor(), "Ben");
  EXPECT_EQ(window_->animation()->analysis()->name, "Ben");
  EXPECT_TRUE(window_->windowTitle().startsWith("demo study — Ben, k = "));
}

TEST_F(WindowStateTest, APlainCaptureShowsNothingOfTheStudyBefore) {
  analyse(3, 6);
  const int k = window_->result("Ada")->sweep.front().k;
  window_->selectK(k);
  ASSERT_TRUE(waitForSet(*window_->animation(), k));
  ASSERT_TRUE(window_->animation()->showsHeads());
  ASSERT_GT(window_->animation()->plottedFrames(), 0);
  pickFirstFaceMarker();  // the line under the head names it
  ASSERT_NE(window_->markerInfo(), kMarkerInfoHint);

  Study study = makeDemoStudy();
  study.actors.resize(1);
  study.actors[0].name = "Plain";
  study.actors[0].scans.reset();
  study.actors[0].basis.reset();
  study.actors[0].basisTake.reset();
  const std::filesystem::path file = writeStudyFiles(study, tempDir("plain").toStdString(), "plain");
  answerDiscard(true);
  QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
  window_->openStudy(QString::fromStdString(file.string()));
  ASSERT_TRUE(waitFor(loaded, 60000));
  EXPECT_EQ(window_->currentActor(), "Plain");
  EXPECT_EQ(window_->windowTitle(), "plain.study.json — Plain[*] — MarkerLab");
  EXPECT_FALSE(window_->isWindowModified());
  AnimationView* animation = window_->animation();
  EXPECT_FALSE(animation->showsHeads()) << "the demo study's heads are still in the animation";
  EXPECT_EQ(animation->plottedFrames(), 0) << "the demo study's error plot is still there";
  EXPECT_EQ(animation->statusText(), "no scans: nothing to animate");
  EXPECT_EQ(window_->markerInfo(), kMarkerInfoHint) << "the hover line names an old marker";
  EXPECT_EQ(window_->chart()->seriesCount(), 0);
  EXPECT_EQ(window_->currentK(), -1);
  EXPECT_FALSE(window_->result("Ada"));
  EXPECT_EQ(questions_.size(), 1u) << "the unsaved run was not asked about";
}

TEST_F(WindowStateTest, UnsavedResultsAreAskedAboutBeforeOpenAndQuit) {
  answerDiscard(false);
  window_->openDemoStudy();  // nothing to lose yet: no question
  QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
  ASSERT_TRUE(waitFor(loaded, 60000));
  EXPECT_TRUE(questions_.empty());
  analyse(3, 6);
  ASSERT_TRUE(window_->unsavedResults());
  auto before = window_->result("Ada");
  window_->openDemoStudy();
  ASSERT_EQ(questions_.size(), 1u);
  EXPECT_TRUE(questions_[0].startsWith("Open study: The results of the last analysis are not saved"))
      << questions_[0].toStdString();
  EXPECT_EQ(window_->jobState(), JobState::Idle) << "said no, yet it opens";
  EXPECT_EQ(window_->result("Ada"), before);
  EXPECT_FALSE(window_->close()) << "said no, yet it quits";
  EXPECT_TRUE(window_->isVisible());
  ASSERT_EQ(questions_.size(), 2u);
  EXPECT_TRUE(questions_[1].startsWith("Quit: ")) << questions_[1].toStdString();
  // Saved, nothing is asked any more.
  window_->saveResults(tempDir("saved"));
  EXPECT_FALSE(window_->unsavedResults());
  EXPECT_FALSE(window_->isWindowModified());
  window_->openDemoStudy();
  EXPECT_EQ(questions_.size(), 2u);
  ASSERT_TRUE(waitFor(loaded, 60000));
}

TEST_F(WindowStateTest, SaveInTheUnsavedQuestionWritesTheResultsThenGoesOn) {
  analyse(3, 6);
  answerDiscard(false);
  save_ = true;
  // Save asked, but no folder chosen: nothing is written and nothing given up.
  QString folder;
  window_->setSaveFolderQuestion([&folder] { return folder; });
  auto before = window_->result("Ada");
  window_->openDemoStudy();
  ASSERT_EQ(questions_.size(), 1u);
  EXPECT_TRUE(offeredSave_[0]);
  EXPECT_EQ(window_->jobState(), JobState::Idle);
  EXPECT_EQ(window_->result("Ada"), before);
  EXPECT_TRUE(window_->unsavedResults());
  // A folder: the results are written there, then the study opens.
  folder = tempDir("saved on open");
  QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
  window_->openDemoStudy();
  ASSERT_EQ(questions_.size(), 2u);
  const std::string results = (folder + "/results.json").toStdString();
  ASSERT_TRUE(std::filesystem::exists(results));
  const ResultsFile back = readResults(results);
  ASSERT_EQ(back.analysis.actors.size(), 3u);
  EXPECT_EQ(back.analysis.actors[0].name, "Ada");
  ASSERT_EQ(back.analysis.actors[0].sweep.size(), before->sweep.size());
  EXPECT_EQ(back.analysis.actors[0].sweep.front().faceMarkers, before->sweep.front().faceMarkers);
  ASSERT_TRUE(waitFor(loaded, 60000)) << "saved, yet it does not go on";
  EXPECT_FALSE(window_->unsavedResults());
  EXPECT_FALSE(window_->result("Ada"));
  // During a run with nothing unsaved there is nothing to save: Save is not offered.
  ASSERT_NO_FATAL_FAILURE(startLongRun());
  save_ = false;
  EXPECT_FALSE(window_->close());
  ASSERT_EQ(offeredSave_.size(), 3u);
  EXPECT_FALSE(offeredSave_[2]);
  ASSERT_NO_FATAL_FAILURE(cancelAndWait());
}

TEST_F(WindowStateTest, OpeningDuringARunAsksThenStopsTheRunAndOpens) {
  answerDiscard(false);
  ASSERT_NO_FATAL_FAILURE(startLongRun());
  window_->openDemoStudy();
  ASSERT_EQ(questions_.size(), 1u);
  EXPECT_TRUE(questions_[0].contains("An analysis is running")) << questions_[0].toStdString();
  EXPECT_EQ(window_->jobState(), JobState::Analysing) << "said no, yet the run stops";
  answer_ = true;
  QSignalSpy loaded(window_.get(), &MainWindow::studyLoaded);
  QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
  window_->openDemoStudy();
  EXPECT_EQ(window_->jobState(), JobState::Cancelling);
  EXPECT_FALSE(enabled(*window_, "openStudy")) << "a second open while the run stops";
  ASSERT_TRUE(waitFor(loaded, 60000));
  ASSERT_EQ(done.count(), 1);
  EXPECT_TRUE(done.at(0).at(0).toBool());
  if (window_->jobState() != JobState::Idle) {
    QSignalSpy state(window_.get()->findChild<JobRunner*>(), &JobRunner::stateChanged);
    ASSERT_TRUE(waitFor(state, 10000));
  }
  EXPECT_EQ(window_->jobState(), JobState::Idle);
  EXPECT_FALSE(window_->result("Ada"));
}

TEST_F(WindowStateTest, QuittingDuringARunAsks) {
  answerDiscard(false);
  ASSERT_NO_FATAL_FAILURE(startLongRun());
  EXPECT_FALSE(window_->close());
  ASSERT_EQ(questions_.size(), 1u);
  EXPECT_TRUE(questions_[0].startsWith("Quit: An analysis is running"));
  EXPECT_EQ(window_->jobState(), JobState::Analysing);
  ASSERT_NO_FATAL_FAILURE(cancelAndWait());
}

TEST_F(WindowStateTest, ACancelledRunLeavesTheResultsAndParametersItFound) {
  analyse(3, 6);
  const AnalysisParameters kept = window_->parameters();
  ASSERT_EQ(kept.pfa.restarts, 3);
  std::map<std::string, std::shared_ptr<const ActorAnalysis>> before;
  for (const Actor& a : window_->study()->study.actors)
    before[a.name] = window_->result(QString::fromStdString(a.name));
  AnalysisParameters other;
  other.pfa.restarts = 5000;
  other.pfa.seed = 99;
  other.solver = SolverMode::Unconstrained;
  window_->runAnalysis(other);
  while (window_->lastProgress() < 0.01) QTest::qWait(20);
  ASSERT_NO_FATAL_FAILURE(cancelAndWait());
  EXPECT_EQ(window_->parameters().pfa.restarts, 3);
  EXPECT_EQ(window_->parameters().pfa.seed, kept.pfa.seed);
  EXPECT_EQ(window_->parameters().solver, SolverMode::Bounded);
  EXPECT_EQ(window_->animation()->solverMode(), SolverMode::Bounded)
      << "the earlier sets would be solved with the cancelled run's solver";
  for (const auto& [name, r] : before)
    EXPECT_EQ(window_->result(QString::fromStdString(name)), r) << name;
  // Saved after the cancel: the earlier results beside their own parameters.
  const QString dir = tempDir("after-cancel");
  window_->saveResults(dir);
  const ResultsFile saved = readResults((dir + "/results.json").toStdString());
  EXPECT_EQ(saved.analysis.parameters.pfa.restarts, 3);
  EXPECT_EQ(saved.analysis.parameters.solver, SolverMode::Bounded);
}

TEST_F(WindowStateTest, AFailedRunLeavesTheResultsAndParametersItFound) {
  analyse(3, 6);
  auto before = window_->result("Ada");
  AnalysisParameters broken;
  broken.pfa.restarts = 4;
  broken.pfa.kMin = 7;  // above kMax: the selection refuses the range
  broken.pfa.kMax = 6;
  QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
  window_->runAnalysis(broken);
  ASSERT_TRUE(waitFor(done, 20000));
  EXPECT_TRUE(done.at(0).at(0).toBool()) << "a failed run reported as complete";
  EXPECT_EQ(window_->jobState(), JobState::Idle);
  EXPECT_EQ(window_->result("Ada"), before);
  EXPECT_EQ(window_->parameters().pfa.restarts, 3);
  EXPECT_EQ(window_->parameters().pfa.kMin, AnalysisParameters{}.pfa.kMin);
}

TEST_F(WindowStateTest, ACancelPressedBeforeTheRunBeginsIsKept) {
  analyse(3, 6);
  auto before = window_->result("Ada");
  QSignalSpy done(window_.get(), &MainWindow::analysisFinished);
  AnalysisParameters p;
  p.pfa.restarts = 3;
  p.pfa.kMax = 6;
  window_->runAnalysis(p);
  window_->cancel();  // before the event loop ran: the worker has not begun, or just begun
  EXPECT_EQ(window_->jobState(), JobState::Cancelling);
  EXPECT_FALSE(window_->action("cancel")->isEnabled());
  ASSERT_TRUE(waitFor(done, 20000));
  EXPECT_TRUE(done.at(0).at(0).toBool()) << "the cancel was lost: the run completed";
  EXPECT_EQ(window_->result("Ada"), before);
}

// The same on the runner alone, with its thread held until the cancel is in: deterministic.
TEST(JobRunner, ACancelForAQueuedJobCancelsItWhenItBegins) {
  auto study = std::make_shared<LoadedStudy>();
  study->study = makeDemoStudy();
  study->study.actors.resize(1);
  JobRunner runner;
  QSemaphore gate;
  QMetaObject::invokeMethod(runner.worker(), [&gate] { gate.acquire(); }, Qt::QueuedConnection);
  QSignalSpy finished(runner.worker(), &AnalysisWorker::analysisFinished);
  QSignalSpy analysed(runner.worker(), &AnalysisWorker::actorAnalysed);
  QSignalSpy state(&runner, &JobRunner::stateChanged);
  AnalysisParameters p;
  p.pfa.restarts = 2;
  p.pfa.kMax = 4;
  ASSERT_TRUE(runner.analyze(study, p));
  EXPECT_EQ(runner.state(), JobState::Analysing);
  EXPECT_FALSE(runner.loadStudy({})) << "a second job while one is queued";
  runner.cancel();
  EXPECT_EQ(runner.state(), JobState::Cancelling);
  gate.release();
  ASSERT_TRUE(waitFor(finished, 20000));
  EXPECT_TRUE(finished.at(0).at(0).toBool()) << "the queued job ran as if never cancelled";
  EXPECT_EQ(analysed.count(), 0);
  while (runner.state() != JobState::Idle && state.wait(5000)) {
  }
  EXPECT_EQ(runner.state(), JobState::Idle);
  // A job after the cancel is not cancelled by it.
  finished.clear();
  ASSERT_TRUE(runner.analyze(study, p));
  ASSERT_TRUE(waitFor(finished, 60000));
  EXPECT_FALSE(finished.at(0).at(0).toBool());
}

TEST_F(WindowStateTest, AFailedLoadIsNotReportedAsARun) {
  QSignalSpy failed(window_.get(), &MainWindow::loadFailed);
  QSignalSpy finished(window_.get(), &MainWindow::analysisFinished);
  window_->openStudy("/nonexistent/broken.study.json");
  ASSERT_TRUE(waitFor(failed, 10000));
  QTest::qWait(0);  // anything queued behind the failure arrives
  EXPECT_EQ(finished.count(), 0);
  EXPECT_EQ(window_->jobState(), JobState::Idle);
}

TEST_F(WindowStateTest, ControlsFollowTheJobAndWhatIsLoaded) {
  MainWindow empty;
  EXPECT_FALSE(enabled(empty, "saveResults"));
  EXPECT_FALSE(enabled(empty, "run"));
  EXPECT_FALSE(enabled(empty, "cancel"));
  for (const char* e : {"exportChartSvg", "exportChartPdf", "exportChartPng", "exportHeadPng",
                        "exportSelectionLayout", "exportSelectionCsv", "exportCurveCsv"})
    EXPECT_FALSE(enabled(empty, e)) << e;
  EXPECT_TRUE(enabled(empty, "openStudy"));
  EXPECT_EQ(empty.windowTitle(), "MarkerLab");
  // A study, no results.
  EXPECT_TRUE(enabled(*window_, "run"));
  EXPECT_FALSE(enabled(*window_, "saveResults"));
  EXPECT_TRUE(enabled(*window_, "exportHeadPng"));
  EXPECT_FALSE(enabled(*window_, "exportSelectionLayout"));
  // Running.
  ASSERT_NO_FATAL_FAILURE(startLongRun());
  EXPECT_FALSE(enabled(*window_, "run"));
  EXPECT_TRUE(enabled(*window_, "cancel"));
  EXPECT_FALSE(enabled(*window_, "saveResults"));
  EXPECT_TRUE(enabled(*window_, "openStudy")) << "opening during a run asks, then stops it";
  ASSERT_NO_FATAL_FAILURE(cancelAndWait());
  EXPECT_FALSE(enabled(*window_, "cancel"));
  analyse(3, 6);
  EXPECT_TRUE(enabled(*window_, "saveResults"));
  EXPECT_TRUE(enabled(*window_, "exportSelectionLayout"));
  EXPECT_TRUE(enabled(*window_, "exportCurveCsv"));
}

TEST_F(WindowStateTest, TheHeadBeforeAnalysisShowsNoFrequenciesAndTheBarFollowsItsBox) {
  HeadScene* head = window_->headScene();
  EXPECT_TRUE(head->hasModel());
  EXPECT_FALSE(head->hasSelection());
  EXPECT_FALSE(head->scalarBarShown()) << "a frequency bar over a head that has none";
  analyse(3, 6);
  EXPECT_TRUE(head->hasSelection());
  EXPECT_TRUE(head->scalarBarShown());
  QCheckBox* box = nullptr;
  for (QCheckBox* b : window_->findChildren<QCheckBox*>())
    if (b->text() == "Colour bar") box = b;
  ASSERT_NE(box, nullptr);
  box->setChecked(false);
  EXPECT_FALSE(head->scalarBarShown());
  window_->selectActor("Ben");  // another actor keeps the user's choice
  EXPECT_FALSE(head->scalarBarShown());
}

TEST_F(WindowStateTest, AFastKSweepSolvesAtMostOneSetAtATimeAndShowsTheLast) {
  analyse(3);
  auto r = window_->result(window_->currentActor());
  ASSERT_GE(r->sweep.size(), 6u) << "too few k to sweep";
  AnimationView* animation = window_->animation();
  ASSERT_TRUE(waitForSet(*animation, window_->currentK()));
  const int startedBefore = animation->solvesStarted();
  // The slider dragged across every k within one turn of the event loop.
  for (const SweepPoint& p : r->sweep) window_->selectK(p.k);
  const int last = r->sweep.back().k;
  ASSERT_TRUE(waitForSet(*animation, last));
  EXPECT_EQ(animation->mostSolvesAtOnce(), 1);
  // Steps asked for while a solve ran replace each other (exactly so in the next test).
  EXPECT_LT(animation->solvesStarted() - startedBefore, static_cast<int>(r->sweep.size()));
}

// The solver's worker held inside its first delivery while twenty more sets are asked for:
// it then solves the last of them only.
TEST_F(WindowStateTest, TheSolveWorkerKeepsOnlyTheLatestRequest) {
  analyse(3, 6);
  auto r = window_->result("Ada");
  ASSERT_GE(r->sweep.size(), 2u);
  QSemaphore delivered, release;
  std::mutex mutex;
  std::vector<int> shown;
  SetSolveWorker worker([&](SetSolveResult result) {
    {
      std::lock_guard lock(mutex);
      shown.push_back(result.request.k);
    }
    delivered.release();
    if (result.request.k == 0) release.acquire();  // hold the worker in the first one
  });
  worker.submit({r, r->sweep.front().faceMarkers, 0, SolverMode::Bounded, 0});
  ASSERT_TRUE(delivered.tryAcquire(1, 20000));
  for (int k = 1; k <= 20; ++k)
    worker.submit({r, r->sweep[k % r->sweep.size()].faceMarkers, k, SolverMode::Bounded, k});
  release.release();
  ASSERT_TRUE(delivered.tryAcquire(1, 20000));
  EXPECT_EQ(worker.solvesStarted(), 2);
  EXPECT_EQ(worker.mostAtOnce(), 1);
  std::lock_guard lock(mutex);
  EXPECT_EQ(shown, (std::vector<int>{0, 20}));
}

TEST_F(WindowStateTest, AnAnimationClosedDuringASolveJoinsItsThread) {
  analyse(3, 6);
  auto r = window_->result("Ada");
  const int index = 0;
  const int before = threadCount();
  auto view = std::make_unique<AnimationView>();
  EXPECT_EQ(threadCount(), before + 1) << "one solver thread per view";
  view->setActor(&window_->study()->study.actors[index], &window_->study()->heads[index], r);
  for (const SweepPoint& p : r->sweep) view->setComparedSet(p.faceMarkers, p.k);
  EXPECT_EQ(view->statusText().toStdString(),
            "solving k = " + std::to_string(r->sweep.back().k) + " ...");
  EXPECT_LE(threadCount(), before + 1) << "a thread per set asked for";
  view.reset();  // during the solve: joined, and its result never delivered
  EXPECT_LE(threadCount(), before) << "a solve outlives its view";
  QTest::qWait(50);  // a delivery queued to the gone view would run here
}

TEST_F(WindowStateTest, TheComparisonIsLargeLinkedSeekableAndColouredByError) {
  analyse(3, 6);
  AnimationView* animation = window_->animation();
  const int k = window_->result("Ada")->sweep.front().k;
  window_->selectK(k);
  ASSERT_TRUE(waitForSet(*animation, k));
  // One camera for both heads.
  EXPECT_EQ(animation->completeView()->renderer()->GetActiveCamera(),
            animation->selectedView()->renderer()->GetActiveCamera());
  animation->setFrame(10);
  EXPECT_TRUE(animation->frameText().startsWith(QString("frame 10 / %1").arg(animation->frameCount() - 1)))
      << animation->frameText().toStdString();
  // A click on the error plot goes to that frame.
  QTest::qWait(50);  // the chart lays its plot out
  QTest::mouseClick(animation->errorChart()->viewport(), Qt::LeftButton, {},
                    animation->errorPlotPosition(40));
  EXPECT_NEAR(animation->frame(), 40, 1);
  // The selected head coloured by its distance to the complete one.
  animation->goToWorstFrame();
  EXPECT_EQ(animation->largestVertexErrorMm(), 0.0);
  animation->setErrorColouring(true);
  EXPECT_GT(animation->largestVertexErrorMm(), 0.0);
  animation->setErrorColouring(false);
}

TEST_F(WindowStateTest, TheComparedHeadsAreAtLeastAsTallAsTheMainHeadByDefault) {
  QSettings().remove("window");  // the first start's layout, whatever a test saved before
  MainWindow fresh;
  fresh.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&fresh));
  QTest::qWait(50);
  EXPECT_GE(fresh.animation()->completeView()->height(), fresh.headView()->height())
      << fresh.size().width() << " x " << fresh.size().height();
  EXPECT_GE(fresh.animation()->completeView()->height(), 250);
  std::printf("compared heads %d px high, main head %d px\n",
              fresh.animation()->completeView()->height(), fresh.headView()->height());
  QDir().mkpath(MARKERLAB_OUTPUT_DIR);
  fresh.grab().save(QString(MARKERLAB_OUTPUT_DIR) + "/fresh_window.png");
}

TEST(RunDialog, FieldsTheChoiceDoesNotReadAreGreyedOut) {
  if (!markerlabHaveDisplay) GTEST_SKIP() << "no X display";
  RunDialog dialog(AnalysisParameters{});
  dialog.choose("hold", "knee");
  EXPECT_FALSE(dialog.fieldEnabled("Fixed window ±"));
  EXPECT_TRUE(dialog.fieldEnabled("Hold tolerance"));
  EXPECT_TRUE(dialog.fieldEnabled("Knee: error weight"));
  EXPECT_FALSE(dialog.fieldEnabled("Error threshold"));
  dialog.choose("fixed window", "threshold");
  EXPECT_TRUE(dialog.fieldEnabled("Fixed window ±"));
  EXPECT_FALSE(dialog.fieldEnabled("Hold tolerance"));
  EXPECT_FALSE(dialog.fieldEnabled("Knee: error weight"));
  EXPECT_TRUE(dialog.fieldEnabled("Error threshold"));
  dialog.choose("hold", "rmse");
  EXPECT_FALSE(dialog.fieldEnabled("Knee: error weight"));
  EXPECT_FALSE(dialog.fieldEnabled("Error threshold"));
}

TEST_F(WindowStateTest, At1280x720TheHeadIsLargeAndTheWindowFits) {
  analyse(3, 6);
  window_->arrangeFor(QSize(1280, 720));
  QTest::qWait(100);  // the docks settle
  EXPECT_EQ(window_->height(), 720) << "the docks' least sizes make the window taller";
  EXPECT_EQ(window_->width(), 1280) << "the docks' least sizes make the window wider";
  EXPECT_GE(window_->headView()->height(), 400);
  EXPECT_GE(window_->headScene()->scalarBarPixels(window_->headView()->height()), 4 * 13 + 6)
      << "the colour bar's title and labels need about 3.5 lines of 13 px";
  EXPECT_TRUE(window_->headScene()->scalarBarShown());
  std::printf("1280 x 720: head %d x %d px, compared heads %d px high\n",
              window_->headView()->width(), window_->headView()->height(),
              window_->animation()->completeView()->height());
  QDir().mkpath(MARKERLAB_OUTPUT_DIR);
  window_->grab().save(QString(MARKERLAB_OUTPUT_DIR) + "/window_1280x720.png");
  renderHead().save(QString(MARKERLAB_OUTPUT_DIR) + "/head_1280x720.png");
  // The comparison one tab away, its heads side by side.
  window_->findChild<QDockWidget*>("Animation")->raise();
  QTest::qWait(100);
  EXPECT_GE(window_->animation()->completeView()->height(), 150);
  EXPECT_EQ(window_->width(), 1280);
  window_->grab().save(QString(MARKERLAB_OUTPUT_DIR) + "/window_1280x720_animation.png");
}
