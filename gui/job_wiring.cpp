// The window's side of the job runner: what it asks the worker to do, and what it shows when
// the worker reports progress, a loaded study, an analysed actor, an error or the end.
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <algorithm>
#include <cmath>

#include "gui/animation_view.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "gui/main_window.h"
#include "gui/recent_files.h"
#include "io/file_kind.h"

namespace markerlab::gui {

void MainWindow::connectWorker() {
  AnalysisWorker* worker = runner_->worker();
  connect(worker, &AnalysisWorker::progress, this, [this](const QString& stage, double fraction) {
    lastProgress_ = fraction;
    progress_->setValue(static_cast<int>(std::lround(fraction * 1000)));
    statusText_->setText(stage);
    emit progressChanged(fraction);
  });
  connect(worker, &AnalysisWorker::studyLoaded, this, &MainWindow::onStudyLoaded);
  connect(worker, &AnalysisWorker::failed, this, &MainWindow::onJobFailed);
  connect(worker, &AnalysisWorker::actorAnalysed, this, &MainWindow::onActorAnalysed);
  connect(worker, &AnalysisWorker::resultsOpened, this, &MainWindow::onResultsOpened);
  connect(worker, &AnalysisWorker::analysisFinished, this, &MainWindow::onAnalysisFinished);
}

void MainWindow::endJob() {
  runner_->setBusy(false);
  progress_->setVisible(false);
  cancel_->setVisible(false);
}

void MainWindow::onStudyLoaded(std::shared_ptr<const LoadedStudy> study) {
  endJob();
  loaded_ = std::move(study);
  results_.clear();
  chart_->clear();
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
  emit studyLoaded();
}

void MainWindow::onJobFailed(const QString& message) {
  const bool wasLoading = job_ == Job::Loading;
  job_ = Job::None;
  endJob();
  pending_.clear();
  log("error: " + message);
  // The window stays usable with what was loaded before.
  showError("MarkerLab", message);
  statusText_->setText("Error: " + message.left(160));
  if (wasLoading) emit loadFailed(message);
  emit analysisFinished(true);
}

void MainWindow::onActorAnalysed(std::shared_ptr<const ActorAnalysis> analysis) {
  // Each actor's results show as soon as it is done.
  const QString name = QString::fromStdString(analysis->name);
  pending_[name] = analysis;
  results_[name] = analysis;
  chart_->setCurve(curveFromAnalysis(*analysis));
  log(QString("actor %1: %2 values of k, best k = %3 (%4 markers)")
          .arg(name)
          .arg(analysis->sweep.size())
          .arg(analysis->best >= 0 ? analysis->sweep[analysis->best].k : -1)
          .arg(analysis->best >= 0 ? analysis->sweep[analysis->best].faceMarkers.size() : 0));
  if (name == currentActor_ || currentActor_.isEmpty()) selectActor(name);
  refreshTree();
  emit actorAnalysed(name);
}

void MainWindow::onResultsOpened(const QString& path, const AnalysisParameters& parameters) {
  endJob();
  parameters_ = parameters;
  animation_->setSolverMode(parameters.solver);
  pending_.clear();
  if (!currentActor_.isEmpty()) selectActor(currentActor_);
  recent_->add(path);
  log(QString("opened %1: %2 actors, computed with %3 restarts, seed %4")
          .arg(path)
          .arg(results_.size())
          .arg(parameters.pfa.restarts)
          .arg(parameters.pfa.seed));
  statusText_->setText("results of " + path);
  emit resultsOpened(path);
}

void MainWindow::onAnalysisFinished(bool cancelled, double seconds) {
  endJob();
  if (cancelled) {
    // Keep the earlier results of the actors this run had not finished.
    log(QString("analysis cancelled after %1 s; %2 actors finished")
            .arg(seconds, 0, 'f', 1)
            .arg(pending_.size()));
    statusText_->setText("Cancelled");
  } else {
    log(QString("analysis finished in %1 s").arg(seconds, 0, 'f', 1));
    statusText_->setText(QString("Analysis finished in %1 s").arg(seconds, 0, 'f', 1));
  }
  pending_.clear();
  emit analysisFinished(cancelled);
}

bool MainWindow::beginLoading(const QString& title, const QString& path) {
  if (runner_->busy()) {
    showError(title, "Wait for the running job, or cancel it.");
    return false;
  }
  runner_->setBusy(true);
  job_ = Job::Loading;
  progress_->setVisible(true);
  statusText_->setText("loading " + path);
  return true;
}

void MainWindow::openStudy(const QString& path) {
  if (!beginLoading("Open study", path)) return;
  AnalysisWorker* worker = runner_->worker();
  QMetaObject::invokeMethod(
      worker, [worker, path] { worker->loadStudy(path); }, Qt::QueuedConnection);
}

void MainWindow::openDemoStudy() {
  openStudy(QString());
}

void MainWindow::openResults(const QString& path) {
  if (!beginLoading("Open results", path)) return;
  AnalysisWorker* worker = runner_->worker();
  QMetaObject::invokeMethod(
      worker, [worker, path, current = loaded_] { worker->loadResults(path, current); },
      Qt::QueuedConnection);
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
  if (runner_->busy()) return showError("Run analysis", "An analysis is already running.");
  parameters_ = parameters;
  animation_->setSolverMode(parameters.solver);
  job_ = Job::Analysing;
  lastProgress_ = 0.0;
  runner_->setBusy(true);
  pending_.clear();
  progress_->setValue(0);
  progress_->setVisible(true);
  cancel_->setVisible(true);
  log(QString("analysis: %1 restarts, seed %2, variance %3, solver %4")
          .arg(parameters.pfa.restarts)
          .arg(parameters.pfa.seed)
          .arg(parameters.variance)
          .arg(QString::fromStdString(toString(parameters.solver))));
  // A functor, queued to the worker's thread: type-checked, unlike a slot named by string.
  AnalysisWorker* worker = runner_->worker();
  QMetaObject::invokeMethod(
      worker, [worker, study = loaded_, parameters] { worker->analyze(study, parameters); },
      Qt::QueuedConnection);
}

void MainWindow::cancel() {
  if (!runner_->busy()) return;
  runner_->worker()->cancel();
  statusText_->setText("cancelling…");
}

}  // namespace markerlab::gui
