#pragma once
// Long work off the GUI thread: loading a study and running the analysis. The worker lives in
// its own QThread and talks to the window only through queued signals, carrying plain data
// (core types), never widgets or VTK objects.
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
  // Thread-safe: asks the running job to stop at its next check (a k-means run, a set).
  void cancel() { progress_.cancel(); }

 public slots:
  void loadStudy(const QString& path);  // empty path: the built-in demo study
  void analyze(std::shared_ptr<const LoadedStudy> study, markerlab::AnalysisParameters parameters);
  // A saved results.json: its study (the one named in the file, else `current`) is loaded,
  // every actor prepared again, then studyLoaded, actorAnalysed per actor and resultsOpened.
  void loadResults(const QString& path, std::shared_ptr<const LoadedStudy> current);

 signals:
  void progress(const QString& stage, double fraction);
  void studyLoaded(std::shared_ptr<const markerlab::gui::LoadedStudy> study);
  void actorAnalysed(std::shared_ptr<const markerlab::ActorAnalysis> actor);
  void analysisFinished(bool cancelled, double seconds);
  void resultsOpened(const QString& path, markerlab::AnalysisParameters parameters);
  void failed(const QString& message);  // names the file and the fault

 private:
  // A study file, or the built-in demo study for an empty path, with the head of every actor.
  std::shared_ptr<LoadedStudy> readLoadedStudy(const QString& path);
  Progress progress_;
};

// Owns the worker thread.
class JobRunner : public QObject {
  Q_OBJECT
 public:
  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;
  AnalysisWorker* worker() const { return worker_; }
  bool busy() const { return busy_; }
  void setBusy(bool busy) { busy_ = busy; }

 private:
  QThread thread_;
  AnalysisWorker* worker_;
  bool busy_ = false;
};

}  // namespace markerlab::gui

Q_DECLARE_METATYPE(std::shared_ptr<const markerlab::gui::LoadedStudy>)
Q_DECLARE_METATYPE(std::shared_ptr<const markerlab::ActorAnalysis>)
Q_DECLARE_METATYPE(markerlab::AnalysisParameters)
