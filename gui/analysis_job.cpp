#include "analysis_job.h"

#include <chrono>

#include "core/demo_study.h"
#include "core/error.h"
#include "io/study_io.h"

namespace markerlab::gui {

AnalysisWorker::AnalysisWorker()
    : progress_([this](const ProgressStep& s) {
        emit this->progress(QString::fromStdString(s.stage), s.fraction);
      }) {}

void AnalysisWorker::loadStudy(const QString& path) {
  progress_.resetCancel();
  try {
    auto loaded = std::make_shared<LoadedStudy>();
    if (path.isEmpty()) {
      emit this->progress("building the demo study", 0.0);
      loaded->source = "built-in demo study";
      loaded->study = makeDemoStudy();
    } else {
      loaded->source = path;
      loaded->study = readStudy(path.toStdString(), &progress_);
    }
    for (const Actor& actor : loaded->study.actors) loaded->heads.push_back(makeHeadModel(actor));
    emit studyLoaded(loaded);
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
  }
}

void AnalysisWorker::analyze(std::shared_ptr<const LoadedStudy> study,
                             AnalysisParameters parameters) {
  progress_.resetCancel();
  const auto started = std::chrono::steady_clock::now();
  try {
    const auto& actors = study->study.actors;
    const double span = actors.empty() ? 1.0 : 1.0 / actors.size();
    for (std::size_t a = 0; a < actors.size(); ++a) {
      progress_.throwIfCancelled();
      auto result = std::make_shared<ActorAnalysis>(
          analyzeActor(actors[a], parameters, &progress_, a * span, span));
      emit actorAnalysed(result);
    }
    emit analysisFinished(
        false, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  } catch (const Cancelled&) {
    emit analysisFinished(
        true, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
  }
}

JobRunner::JobRunner(QObject* parent) : QObject(parent), worker_(new AnalysisWorker) {
  qRegisterMetaType<std::shared_ptr<const LoadedStudy>>();
  qRegisterMetaType<std::shared_ptr<const ActorAnalysis>>();
  qRegisterMetaType<AnalysisParameters>();
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_.setObjectName("markerlab worker");
  thread_.start();
}

JobRunner::~JobRunner() {
  worker_->cancel();
  thread_.quit();
  thread_.wait();
}

}  // namespace markerlab::gui
