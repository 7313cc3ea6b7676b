#pragma once
// Long work off the GUI thread: loading a study and running the analysis. The worker lives in
// its own QThread and talks to the window only through queued signals, carrying plain data
// (core types), never widgets or VTK objects. The runner owns that thread and the job's state.
#include <QObject>
#include <QString>
#include <QThread>
#include <atomic>
#include <memory>

#include "core/study/analysis.h"
#include "core/animation/head_model.h"
#include "core/study/study.h"

namespace markerlab::gui {

struct LoadedStudy {
  QString source;  // a path, or "built-in demo study"
  Study study;
  std::vector<HeadModel> heads;  // per actor
};

class AnalysisWorker : public QObject {
  Q_OBJECT
 public:
  AnalysisWorker();
  // Thread-safe: asks every job up to and including `job` to stop, the running one at its
  // next check (a k-means run, a set), a queued one as soon as it begins. A job's number is
  // the runner's; a later job is not touched, so a Cancel never cancels what comes after it.
  void cancelThrough(long long job);

  // Each job ends with finished(job), after what it reports.
  void loadStudy(long long job, const QString& path);  // empty path: the built-in demo study
  void analyze(long long job, std::shared_ptr<const LoadedStudy> study,
               markerlab::AnalysisParameters parameters);
  // A saved results.json: its study (the one named in the file, else `current`) is loaded,
  // every actor prepared again, then studyLoaded, actorAnalysed per actor and resultsOpened.
  void loadResults(long long job, const QString& path, std::shared_ptr<const LoadedStudy> current);

 signals:
  void progress(const QString& stage, double fraction);
  void studyLoaded(std::shared_ptr<const markerlab::gui::LoadedStudy> study);
  void actorAnalysed(std::shared_ptr<const markerlab::ActorAnalysis> actor);
  void analysisFinished(bool cancelled, double seconds);
  void resultsOpened(const QString& path, markerlab::AnalysisParameters parameters);
  void loadFailed(const QString& message);      // names the file and the fault
  void analysisFailed(const QString& message);  // the run's fault
  void finished(long long job);

 private:
  // Starts job `job`: cancelled already if a Cancel for it came while it was queued.
  void begin(long long job);
  // A study file, or the built-in demo study for an empty path, with the head of every actor.
  std::shared_ptr<LoadedStudy> readLoadedStudy(const QString& path);
  Progress progress_;
  std::atomic<long long> cancelledThrough_{0};
};

// What the runner is doing. Every control of the window follows it (MainWindow::applyState).
enum class JobState { Idle, Loading, Analysing, Cancelling };
const char* toString(JobState state);

// Owns and joins the worker thread; runs one job at a time and knows its state.
class JobRunner : public QObject {
  Q_OBJECT
 public:
  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;
  AnalysisWorker* worker() const { return worker_; }
  JobState state() const { return state_; }
  bool busy() const { return state_ != JobState::Idle; }

  // Each queues its job on the worker thread; false (nothing queued) unless idle.
  bool loadStudy(const QString& path);
  bool loadResults(const QString& path, std::shared_ptr<const LoadedStudy> current);
  bool analyze(std::shared_ptr<const LoadedStudy> study, const AnalysisParameters& parameters);
  // Cancels the running or queued job: Cancelling until the worker reports its end.
  void cancel();

 signals:
  void stateChanged(markerlab::gui::JobState state);

 private:
  // Queues `work(job)` as the next job, in state `state`.
  template <class Work>
  bool start(JobState state, Work work);
  void setState(JobState state);
  QThread thread_;
  AnalysisWorker* worker_;
  JobState state_ = JobState::Idle;
  long long lastJob_ = 0;
};

}  // namespace markerlab::gui

Q_DECLARE_METATYPE(std::shared_ptr<const markerlab::gui::LoadedStudy>)
Q_DECLARE_METATYPE(std::shared_ptr<const markerlab::ActorAnalysis>)
Q_DECLARE_METATYPE(markerlab::AnalysisParameters)
Q_DECLARE_METATYPE(markerlab::gui::JobState)
