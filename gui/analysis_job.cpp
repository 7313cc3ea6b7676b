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

void AnalysisWorker::cancelThrough(long long job) {
  // The number first: a job that begins after this sees it, one that began already sees the
  // flag (begin() clears the flag before it reads the number).
  long long seen = cancelledThrough_.load();
  while (seen < job && !cancelledThrough_.compare_exchange_weak(seen, job)) {
  }
  progress_.cancel();
}

void AnalysisWorker::begin(long long job) {
  progress_.resetCancel();
  if (cancelledThrough_.load() >= job) progress_.cancel();
}

void AnalysisWorker::loadStudy(long long job, const QString& path) {
  begin(job);
  try {
    progress_.throwIfCancelled();
    emit studyLoaded(readLoadedStudy(path));
  } catch (const Cancelled&) {
    emit loadFailed("opening " + (path.isEmpty() ? QString("the demo study") : path) +
                    " was cancelled");
  } catch (const std::exception& e) {
    emit loadFailed(QString::fromStdString(e.what()));
  }
  emit finished(job);
}

void AnalysisWorker::analyze(long long job, std::shared_ptr<const LoadedStudy> study,
                             AnalysisParameters parameters) {
  begin(job);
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
    emit analysisFailed(QString::fromStdString(e.what()));
  }
  emit finished(job);
}

void AnalysisWorker::loadResults(long long job, const QString& path,
                                 std::shared_ptr<const LoadedStudy> current) {
  begin(job);
  try {
    progress_.throwIfCancelled();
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
    emit loadFailed("opening " + path + " was cancelled");
  } catch (const std::exception& e) {
    emit loadFailed(QString::fromStdString(e.what()));
  }
  emit finished(job);
}

const char* toString(JobState state) {
  switch (state) {
    case JobState::Idle: return "idle";
    case JobState::Loading: return "loading";
    case JobState::Analysing: return "analysing";
    case JobState::Cancelling: return "cancelling";
  }
  return "?";
}

JobRunner::JobRunner(QObject* parent) : QObject(parent), worker_(new AnalysisWorker) {
  qRegisterMetaType<std::shared_ptr<const LoadedStudy>>();
  qRegisterMetaType<std::shared_ptr<const ActorAnalysis>>();
  qRegisterMetaType<AnalysisParameters>();
  qRegisterMetaType<JobState>();
  worker_->moveToThread(&thread_);
  // Queued: the job's own reports reach the window before its end does.
  connect(worker_, &AnalysisWorker::finished, this, [this](long long job) {
    if (job == lastJob_) setState(JobState::Idle);
  });
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_.setObjectName("markerlab worker");
  thread_.start();
}

JobRunner::~JobRunner() {
  worker_->cancelThrough(lastJob_);
  thread_.quit();
  thread_.wait();
}

template <class Work>
bool JobRunner::start(JobState state, Work work) {
  if (busy()) return false;
  const long long job = ++lastJob_;
  setState(state);
  // A functor queued to the worker's thread: type-checked, unlike a slot named by string.
  QMetaObject::invokeMethod(
      worker_, [worker = worker_, job, work = std::move(work)] { work(worker, job); },
      Qt::QueuedConnection);
  return true;
}

bool JobRunner::loadStudy(const QString& path) {
  return start(JobState::Loading,
               [path](AnalysisWorker* w, long long job) { w->loadStudy(job, path); });
}

bool JobRunner::loadResults(const QString& path, std::shared_ptr<const LoadedStudy> current) {
  return start(JobState::Loading, [path, current](AnalysisWorker* w, long long job) {
    w->loadResults(job, path, current);
  });
}

bool JobRunner::analyze(std::shared_ptr<const LoadedStudy> study,
                        const AnalysisParameters& parameters) {
  return start(JobState::Analysing, [study, parameters](AnalysisWorker* w, long long job) {
    w->analyze(job, study, parameters);
  });
}

void JobRunner::cancel() {
  if (state_ != JobState::Loading && state_ != JobState::Analysing) return;
  worker_->cancelThrough(lastJob_);
  setState(JobState::Cancelling);
}

void JobRunner::setState(JobState state) {
  if (state == state_) return;
  state_ = state;
  emit stateChanged(state);
}

}  // namespace markerlab::gui
