#include "analysis_job.h"

#include <chrono>

#include "demo/demo_study.h"
#include "core/util/error.h"
#include "io/file_error.h"
#include "io/results_io.h"
#include "io/study_io.h"

namespace markerlab::gui {

AnalysisWorker::AnalysisWorker()
    : progress_([this](const ProgressStep& s) {
        emit this->progress(QString::fromStdString(s.stage), s.fraction);
      }) {}

std::shared_ptr<LoadedStudy> AnalysisWorker::readLoadedStudy(const QString& path) {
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
  return loaded;
}

void AnalysisWorker::loadStudy(const QString& path) {
  progress_.resetCancel();
  try {
    emit studyLoaded(readLoadedStudy(path));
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

void AnalysisWorker::loadResults(const QString& path, std::shared_ptr<const LoadedStudy> current) {
  progress_.resetCancel();
  try {
    emit this->progress("reading " + path, 0.0);
    const std::filesystem::path file = path.toStdString();
    const ResultsFile results = readResults(file);
    std::shared_ptr<const LoadedStudy> study = current;
    auto sameFile = [](const std::string& a, const QString& b) {
      std::error_code ec;
      return !b.isEmpty() && std::filesystem::equivalent(a, b.toStdString(), ec);
    };
    const bool reuse =
        current &&
        (results.study.empty() ||
         (results.study == kBuiltinDemoStudy && current->source.startsWith("built-in")) ||
         sameFile(results.study, current->source));
    if (!reuse) {
      if (results.study.empty())
        throw FileError(file, "study",
                        "the file names no study: open the study it was computed from first");
      const bool demo = results.study == kBuiltinDemoStudy;
      if (!demo && !std::filesystem::exists(results.study))
        throw FileError(
            file, "study",
            "its study " + results.study + " is not there any more (moved or deleted?)");
      study = readLoadedStudy(demo ? QString() : QString::fromStdString(results.study));
    }
    emit this->progress("preparing the actors of " + path, 0.5);
    StudyAnalysis joined = resultsForStudy(results, file, study->study, &progress_);
    emit studyLoaded(study);
    for (ActorAnalysis& a : joined.actors)
      emit actorAnalysed(std::make_shared<const ActorAnalysis>(std::move(a)));
    emit resultsOpened(path, joined.parameters);
  } catch (const Cancelled&) {
    emit failed("opening " + path + " was cancelled");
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
