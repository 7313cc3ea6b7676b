// The window's side of the job runner: what it asks the worker to do, and what it shows when
// the worker reports progress, a loaded study, an analysed actor, an error or the end. The
// results change only with a completed run or an opened file; the runner's state drives the
// controls (applyState).
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <algorithm>
#include <cmath>

#include "gui/animation_view.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/recent_files.h"
#include "io/file_kind.h"

namespace markerlab::gui {

void MainWindow::connectWorker() {
  AnalysisWorker* worker = runner_->worker();
  connect(worker, &AnalysisWorker::progress, this, [this](const QString& stage, double fraction) {
    lastProgress_ = fraction;
    progress_->setValue(static_cast<int>(std::lround(fraction * 1000)));
    if (runner_->state() != JobState::Cancelling) statusText_->setText(stage);
    emit progressChanged(fraction);
  });
  connect(worker, &AnalysisWorker::studyLoaded, this, &MainWindow::onStudyLoaded);
  connect(worker, &AnalysisWorker::loadFailed, this, &MainWindow::onLoadFailed);
  connect(worker, &AnalysisWorker::analysisFailed, this, &MainWindow::onAnalysisFailed);
  connect(worker, &AnalysisWorker::actorAnalysed, this, &MainWindow::onActorAnalysed);
  connect(worker, &AnalysisWorker::resultsOpened, this, &MainWindow::onResultsOpened);
  connect(worker, &AnalysisWorker::analysisFinished, this, &MainWindow::onAnalysisFinished);
  connect(runner_, &JobRunner::stateChanged, this, &MainWindow::onJobStateChanged);
}

void MainWindow::onJobStateChanged(JobState state) {
  const bool working = state != JobState::Idle;
  progress_->setVisible(working);
  if (state == JobState::Cancelling) statusText_->setText("cancelling…");
  applyState();
  if (state != JobState::Idle) return;
  // What the job ended with, told once the window can start the next job.
  auto told = std::move(announcements_);
  announcements_.clear();
  for (auto& tell : told) tell();
  if (afterIdle_) {
    // A load asked for while the run was stopping: the run is over now.
    auto start = std::move(afterIdle_);
    afterIdle_ = nullptr;
    start();
  }
}

void MainWindow::setUnsaved(bool unsaved) {
  unsaved_ = unsaved;
  setWindowModified(unsaved);
  applyState();
}

// Every view of the old study goes, before the new one is shown.
void MainWindow::onStudyLoaded(std::shared_ptr<const LoadedStudy> study) {
  loaded_ = std::move(study);
  results_.clear();
  committed_.clear();
  pending_.clear();
  parameters_ = AnalysisParameters{};
  setUnsaved(false);
  chart_->clear();
  selection_->clear();
  // Before any run the error axis already names the study's metric.
  chart_->setEmptyMetric(!loaded_->study.actors.empty() &&
                         std::all_of(loaded_->study.actors.begin(), loaded_->study.actors.end(),
                                     [](const Actor& a) { return a.isPlainCapture(); }));
  log(QString("loaded %1: %2 actors").arg(loaded_->source).arg(loaded_->study.actors.size()));
  statusText_->setText(QString("%1 — Analysis › Run to select markers").arg(loaded_->source));
  if (!loaded_->source.startsWith("built-in")) recent_->add(loaded_->source);
  refreshTree();
  if (!loaded_->study.actors.empty())
    selectActor(QString::fromStdString(loaded_->study.actors.front().name));
  applyState();
  announce([this] { emit studyLoaded(); });
}

void MainWindow::onLoadFailed(const QString& message) {
  // The window stays usable with what was loaded before.
  showError("MarkerLab", message);
  statusText_->setText("Error: " + message.left(160));
  announce([this, message] { emit loadFailed(message); });
}

void MainWindow::onAnalysisFailed(const QString& message) {
  restoreCommittedResults();
  showError("Run analysis", message + "\nThe earlier results are kept.");
  statusText_->setText("Error: " + message.left(160));
  announce([this] { emit analysisFinished(true); });
}

void MainWindow::onActorAnalysed(std::shared_ptr<const ActorAnalysis> analysis) {
  // Each actor's results show as soon as it is done; a run's stay pending until it completes.
  const QString name = QString::fromStdString(analysis->name);
  if (runner_->state() != JobState::Loading) pending_[name] = analysis;
  results_[name] = analysis;
  chart_->setCurve(curveFromAnalysis(*analysis));
  log(QString("actor %1: %2 values of k, best k = %3 (%4 markers)")
          .arg(name)
          .arg(analysis->sweep.size())
          .arg(analysis->best >= 0 ? analysis->sweep[analysis->best].k : -1)
          .arg(analysis->best >= 0 ? analysis->sweep[analysis->best].faceMarkers.size() : 0));
  refreshTree();
  if (name == currentActor() || currentActor().isEmpty()) selectActor(name);
  emit actorAnalysed(name);  // the job goes on: told now
}

void MainWindow::onResultsOpened(const QString& path, const AnalysisParameters& parameters) {
  parameters_ = parameters;
  committed_ = results_;
  pending_.clear();
  setUnsaved(false);  // they are on disk
  if (!currentActor().isEmpty()) selectActor(currentActor());
  recent_->add(path);
  log(QString("opened %1: %2 actors, computed with %3 restarts, seed %4")
          .arg(path)
          .arg(results_.size())
          .arg(parameters.pfa.restarts)
          .arg(parameters.pfa.seed));
  statusText_->setText("results of " + path);
  announce([this, path] { emit resultsOpened(path); });
}

void MainWindow::onAnalysisFinished(bool cancelled, double seconds) {
  if (cancelled) {
    log(QString("analysis cancelled after %1 s; the earlier results are kept")
            .arg(seconds, 0, 'f', 1));
    restoreCommittedResults();
    statusText_->setText("Cancelled: the earlier results are kept");
  } else {
    committed_ = results_;
    parameters_ = runParameters_;
    pending_.clear();
    setUnsaved(!committed_.empty());
    log(QString("analysis finished in %1 s").arg(seconds, 0, 'f', 1));
    statusText_->setText(QString("Analysis finished in %1 s").arg(seconds, 0, 'f', 1));
    if (!currentActor().isEmpty()) selectActor(currentActor());
  }
  announce([this, cancelled] { emit analysisFinished(cancelled); });
}

void MainWindow::announce(std::function<void()> tell) {
  if (runner_->busy())
    announcements_.push_back(std::move(tell));
  else
    tell();
}

void MainWindow::restoreCommittedResults() {
  results_ = committed_;
  pending_.clear();
  rebuildChart();
  refreshTree();
  // The current actor's earlier result, on the head, the slider and the animation.
  const QString actor = currentActor();
  selection_->clear();
  if (!actor.isEmpty()) selectActor(actor);
  applyState();
}

bool MainWindow::mayDiscard(const QString& title) {
  const bool running = runner_->state() == JobState::Analysing;
  if (!running && !unsaved_) return true;
  QString text;
  if (running && unsaved_)
    text =
        "An analysis is running, and the results of the last one are not saved. Stop the "
        "run and discard both, or save the last results first?";
  else if (running)
    text = "An analysis is running. Stop it and discard what it has found so far?";
  else
    text = "The results of the last analysis are not saved. Save them first, or discard them?";
  // Save writes the last completed run's results; a running one has none to save yet.
  const UnsavedAnswer answer = askDiscard_(title, text, unsaved_);
  const char* said = answer == UnsavedAnswer::Save      ? "Save."
                     : answer == UnsavedAnswer::Discard ? "Discarded."
                                                        : "Kept.";
  log(QString("%1: %2 %3").arg(title, text, said));
  if (answer == UnsavedAnswer::Cancel) return false;
  if (answer == UnsavedAnswer::Discard || !unsaved_) return true;
  // Saved, or nothing is given up: no folder chosen or the write failed keeps everything.
  const QString folder = askSaveFolder_ ? askSaveFolder_() : QString();
  return !folder.isEmpty() && saveResultsTo(folder);
}

void MainWindow::startLoading(const QString& title, const QString& path,
                              std::function<bool()> start) {
  if (runner_->state() == JobState::Loading)
    return showError(title, "Wait for the file being opened, or cancel it.");
  if (!mayDiscard(title)) return;
  auto begin = [this, path, start = std::move(start)] {
    lastProgress_ = 0.0;
    progress_->setValue(0);
    if (start()) statusText_->setText("loading " + path);
  };
  if (runner_->busy()) {
    // Stop the run first; the load follows once the worker reports the run's end.
    runner_->cancel();
    afterIdle_ = std::move(begin);
    return;
  }
  begin();
}

void MainWindow::openStudy(const QString& path) {
  startLoading("Open study", path.isEmpty() ? "the demo study" : path,
               [this, path] { return runner_->loadStudy(path); });
}

void MainWindow::openDemoStudy() {
  openStudy(QString());
}

void MainWindow::openResults(const QString& path) {
  startLoading("Open results", path,
               [this, path] { return runner_->loadResults(path, loaded_); });
}

bool MainWindow::isResultsFile(const QString& path) {
  // By content, as the CLI's `info` decides (io/file_kind); a file that cannot be read is
  // judged by its name, and opening it then reports why it cannot be read.
  if (!QFileInfo(path).isReadable()) return QFileInfo(path).fileName().endsWith("results.json");
  return fileKindOf(path.toStdString()) == FileKind::Results;
}

void MainWindow::openFile(const QString& path) {
  if (isResultsFile(path))
    openResults(path);
  else
    openStudy(path);
}

void MainWindow::runAnalysis(const AnalysisParameters& parameters) {
  if (!loaded_) return showError("Run analysis", "Open a study first.");
  if (runner_->busy()) return showError("Run analysis", "Wait for the running job, or cancel it.");
  // The window's parameters stay those of the results shown until this run completes.
  runParameters_ = parameters;
  lastProgress_ = 0.0;
  pending_.clear();
  progress_->setValue(0);
  log(QString("analysis: %1 restarts, seed %2, variance %3, solver %4")
          .arg(parameters.pfa.restarts)
          .arg(parameters.pfa.seed)
          .arg(parameters.variance)
          .arg(QString::fromStdString(toString(parameters.solver))));
  runner_->analyze(loaded_, parameters);
}

void MainWindow::cancel() {
  runner_->cancel();
}

}  // namespace markerlab::gui
