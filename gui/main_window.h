#pragma once
// The researcher's daily view: the study tree, the actor's head with the selection frequency
// of every marker, the MSE curves of all actors, the side-by-side animation, a log, and a
// status bar with progress and Cancel. All science runs on the job runner's thread.
#include <QMainWindow>
#include <QPoint>
#include <functional>
#include <map>
#include <memory>

#include "gui/analysis_job.h"
#include "gui/curve_chart.h"

class QDockWidget;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSlider;
class QTreeWidget;
class QMenu;

namespace markerlab::gui {

class AnimationView;
class CurveChart;
class HeadScene;
class RecentFiles;
class ShapeErrorChart;
class VtkView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Loads on the worker thread; studyLoaded() or loadFailed() follows.
  void openStudy(const QString& path);
  void openDemoStudy();
  // A saved results.json, shown without re-running (its study is loaded if need be);
  // resultsOpened() or loadFailed() follows.
  void openResults(const QString& path);
  // A study or a results.json, told apart by their content.
  void openFile(const QString& path);
  static bool isResultsFile(const QString& path);
  void runAnalysis(const AnalysisParameters& parameters);
  void cancel();
  void selectActor(const QString& actor);
  void selectK(int k);  // of the current actor
  // Any set on the chart (any selector's, a compared layout): current on the head, the
  // animation, the chart's ring and the per-expression bars (set_display.cpp).
  void selectSet(const ChartSet& set);
  ChartSet currentSet() const { return currentSet_; }
  // A shape of the bars: its markers ringed on the head, the animation at its strongest frame.
  void showShape(int shape);

  // State, for tests and exports.
  bool busy() const { return runner_->busy(); }
  const LoadedStudy* study() const { return loaded_.get(); }
  std::shared_ptr<const ActorAnalysis> result(const QString& actor) const;
  QString currentActor() const { return currentActor_; }
  int currentK() const { return currentK_; }
  CurveChart* chart() const { return chart_; }
  ShapeErrorChart* shapeChart() const { return shapes_; }
  VtkView* headView() const { return headView_; }
  HeadScene* headScene() const { return headScene_.get(); }
  AnimationView* animation() const { return animation_; }
  double lastProgress() const { return lastProgress_; }
  const AnalysisParameters& parameters() const { return parameters_; }
  QString markerInfo() const;
  QString pickedMarker() const { return picked_; }
  // Picks at a widget position of the head view; returns and shows the marker's name.
  QString pickAt(QPoint widgetPosition);

  // Exports (each to a temporary file renamed into place; errors as std::runtime_error).
  void exportSelectionLayout(const QString& path) const;
  void exportSelectionCsv(const QString& path) const;
  void exportCurveCsv(const QString& path) const;
  // results.json and curve.csv into `folder`, naming the study so they can be opened again.
  void saveResults(const QString& folder) const;
  void exportHeadPng(const QString& path, int width, int height, bool scalarBar);

 signals:
  void studyLoaded();
  void loadFailed(const QString& message);
  void actorAnalysed(const QString& actor);
  void analysisFinished(bool cancelled);
  void resultsOpened(const QString& path);
  void progressChanged(double fraction);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  // The constructor's steps (main_window.cpp, job_wiring.cpp, main_menus.cpp).
  void buildHeadPanel();
  QDockWidget* buildDocks();  // returns the curves' dock, for its first width
  void buildStatusBar();
  void sendVtkMessagesToLog();
  void connectWorker();
  void buildMenus();
  void restoreWindowLayout(QDockWidget* curves);

  // What the worker reports (job_wiring.cpp).
  void onStudyLoaded(std::shared_ptr<const LoadedStudy> study);
  void onJobFailed(const QString& message);
  void onActorAnalysed(std::shared_ptr<const ActorAnalysis> analysis);
  void onResultsOpened(const QString& path, const AnalysisParameters& parameters);
  void onAnalysisFinished(bool cancelled, double seconds);
  void endJob();  // the runner free again, progress and Cancel hidden
  // Marks the runner busy with a load; false (and an error shown) while another job runs.
  bool beginLoading(const QString& title, const QString& path);

  // The menus and what their entries ask before they act (main_menus.cpp).
  void buildFileMenu();
  void buildExportMenu(QMenu* file);
  void addExportAction(QMenu* menu, const QString& title, const QString& filter,
                       std::function<void(const QString&)> write);
  void buildAnalysisMenu();
  void buildViewMenu();
  void buildHelpMenu();
  void askAndSaveResults();
  void askAndExportChartPng();
  void askAndExportHeadPng();

  void log(const QString& line);
  void showError(const QString& title, const QString& message);

  // The current actor on the head, the slider and the tree (actor_display.cpp).
  void refreshTree();
  void refreshHead();
  const Actor* actorNamed(const QString& name) const;
  int actorIndex(const QString& name) const;
  const SweepPoint* currentPoint() const;
  void refreshShapeBars();  // the current set's bars beside PFA's of its size (set_display.cpp)

  JobRunner* runner_;
  std::shared_ptr<const LoadedStudy> loaded_;
  std::map<QString, std::shared_ptr<const ActorAnalysis>> results_;
  std::map<QString, std::shared_ptr<const ActorAnalysis>> pending_;  // of the running job
  AnalysisParameters parameters_;
  enum class Job { None, Loading, Analysing } job_ = Job::None;  // what a failure interrupted
  QString currentActor_;
  int currentK_ = -1;
  ChartSet currentSet_;  // what the chart, the head and the bars show
  double lastProgress_ = 0.0;
  QString picked_;

  QTreeWidget* tree_;
  VtkView* headView_;
  std::unique_ptr<HeadScene> headScene_;
  QSlider* kSlider_;
  QLabel *kLabel_, *markerInfo_, *statusText_;
  CurveChart* chart_;
  ShapeErrorChart* shapes_;
  AnimationView* animation_;
  QPlainTextEdit* log_;
  QProgressBar* progress_;
  QPushButton* cancel_;
  std::unique_ptr<RecentFiles> recent_;  // File › Open recent
};

}  // namespace markerlab::gui
