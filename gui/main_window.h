#pragma once
// The researcher's daily view: the study tree, the actor's head with the selection frequency
// of every marker, the MSE curves of all actors, the side-by-side animation, a log, and a
// status bar with progress and Cancel. All science runs on the job runner's thread.
#include <QMainWindow>
#include <QPoint>
#include <functional>
#include <map>
#include <vector>
#include <memory>

#include "gui/analysis_job.h"
#include "gui/curve_chart.h"
#include "gui/shape_chart.h"

class QAction;
class QCheckBox;
class QDockWidget;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSlider;
class QTreeWidget;
class QMenu;

namespace markerlab::gui {

// What the line under the head says while no marker is hovered.
inline constexpr const char* kMarkerInfoHint =
    "Hover or click a marker to see its name, mirror partner and frequency.";

class AnimationView;
class CurrentSelection;
class LayoutEditPanel;
class CurveChart;
class DesignPanel;
class HeadScene;
class RecentFiles;
class ShapeErrorChart;
class VtkView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Loads on the worker thread; studyLoaded() or loadFailed() follows, once the window is
  // ready for the next job. Unsaved results, or a
  // run in progress, are given up only when the discard question says yes; a run is then
  // cancelled and the file opens once it has stopped.
  void openStudy(const QString& path);
  void openDemoStudy();
  // A saved results.json, shown without re-running (its study is loaded if need be);
  // resultsOpened() or loadFailed() follows.
  void openResults(const QString& path);
  // A study or a results.json, told apart by their content.
  void openFile(const QString& path);
  static bool isResultsFile(const QString& path);
  // The results and their parameters change only when the run completes: a cancelled or
  // failed run leaves the earlier ones as they were.
  void runAnalysis(const AnalysisParameters& parameters);
  void cancel();  // the running or the queued job
  void selectActor(const QString& actor);  // at its best k
  void selectK(int k);                     // of the current actor
  void select(const QString& actor, int k);
  // Any set on the chart (any selector's, a compared layout): the current selection's set, so
  // that the title, the tree, the head, the animation, the chart's ring and the
  // per-expression bars show it (set_display.cpp). PFA's sets go by their k (select()).
  void selectSet(const ChartSet& set);
  // The current selection's set as the chart names it; invalid: none.
  ChartSet currentSet() const;
  // A shape of the bars: its markers ringed on the head, the animation at its strongest frame.
  void showShape(int shape);
  // Tools > Design layout…: the design panel for the current actor (else the first with
  // scans), or nullptr with a message when no actor has scans (design_action.cpp).
  DesignPanel* openDesignPanel();

  // Choosing a layout by hand (edited_set_display.cpp): the edited set, started from the
  // current set or a layout file, becomes the current set ("edited: 31 markers") on every
  // view; a click on a head marker takes it in or out while the panel edits on the head.
  LayoutEditPanel* layoutEditor() const { return editor_; }
  void editCurrentSet();
  void editLayoutFile(const QString& path);          // errors shown and logged
  void saveEditedLayout(const QString& path) const;  // throws std::runtime_error
  // Toggles the face marker at a widget position of the head view; false: none there.
  bool toggleMarkerAt(QPoint widgetPosition);

  // Asked before unsaved results or a run are given up (open, quit): the question's title,
  // its text, and whether Save is offered (there are unsaved results); the answer. Save writes
  // the results to the folder the save question gives, then goes on. The defaults are a
  // message box and a folder dialog; tests set their own.
  enum class UnsavedAnswer { Save, Discard, Cancel };
  using DiscardQuestion =
      std::function<UnsavedAnswer(const QString& title, const QString& text, bool canSave)>;
  void setDiscardQuestion(DiscardQuestion question) { askDiscard_ = std::move(question); }
  // The folder Save writes to; empty: not saved, so nothing is given up.
  using SaveFolderQuestion = std::function<QString()>;
  void setSaveFolderQuestion(SaveFolderQuestion question) { askSaveFolder_ = std::move(question); }
  bool unsavedResults() const { return unsaved_; }

  // The first start's arrangement for a window of `size`: the docks' shares that leave the
  // head and the comparison room (a 1280 x 720 screen included).
  void arrangeFor(QSize size, QDockWidget* curves = nullptr);

  // State, for tests and exports.
  bool busy() const { return runner_->busy(); }
  JobState jobState() const { return runner_->state(); }
  const CurrentSelection& selection() const { return *selection_; }
  const LoadedStudy* study() const { return loaded_.get(); }
  std::shared_ptr<const ActorAnalysis> result(const QString& actor) const;
  QString currentActor() const;
  int currentK() const;
  QString selectedTreeActor() const;  // the actor of the tree's current row
  // The menu entries and buttons whose enabled state follows the job and what is loaded.
  QAction* action(const QString& objectName) const;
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
  int markerAt(QPoint widgetPosition) const;  // the layout marker there, or -1

  // Exports (each to a temporary file renamed into place; errors as std::runtime_error).
  void exportSelectionLayout(const QString& path) const;
  void exportSelectionCsv(const QString& path) const;
  void exportCurveCsv(const QString& path) const;
  // results.json and curve.csv into `folder`, naming the study so they can be opened again.
  // Marks the results saved.
  void saveResults(const QString& folder);
  void exportHeadPng(const QString& path, int width, int height, bool scalarBar);

 signals:
  void studyLoaded();
  void loadFailed(const QString& message);
  void actorAnalysed(const QString& actor);
  // The run ended; `cancelled`: without its results (cancelled or failed).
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
  void onLoadFailed(const QString& message);
  void onAnalysisFailed(const QString& message);
  void onActorAnalysed(std::shared_ptr<const ActorAnalysis> analysis);
  void onResultsOpened(const QString& path, const AnalysisParameters& parameters);
  void onAnalysisFinished(bool cancelled, double seconds);
  void onJobStateChanged(JobState state);
  // Emits a signal of the job's end once the runner is idle, so that whoever waits for it
  // can start the next job straight away.
  void announce(std::function<void()> tell);
  // The results as they were before the run (cancelled or failed), on every view.
  void restoreCommittedResults();
  // Starts a load now, or once a running analysis has stopped; asks first (mayDiscard).
  void startLoading(const QString& title, const QString& path, std::function<bool()> start);
  // Whether unsaved results and a running analysis may be given up for `title`.
  bool mayDiscard(const QString& title);
  void setUnsaved(bool unsaved);
  // Every action and button enabled from the job's state and what is loaded (main_menus.cpp).
  void applyState();

  // The menus and what their entries ask before they act (main_menus.cpp).
  void buildFileMenu();
  void buildExportMenu(QMenu* file);
  // `suggested`: the file name the dialog starts with; {study}, {actor} and {set} filled in.
  void addExportAction(QMenu* menu, const char* name, const QString& title,
                       const QString& suggested, const QString& filter,
                       std::function<void(const QString&)> write);
  QString suggestedName(const QString& what) const;
  QString askSavePath(const QString& title, const QString& name, const QString& filter);
  void buildAnalysisMenu();
  void buildViewMenu();
  void buildHelpMenu();
  void askAndSaveResults();
  QString askResultsFolder();                 // empty: none chosen, or not to be replaced
  bool saveResultsTo(const QString& folder);  // a failure shown
  void askAndExportChartPng();
  void askAndExportHeadPng();

  void log(const QString& line);
  void showError(const QString& title, const QString& message);

  // The current selection on every view (actor_display.cpp).
  void showSelection(bool actorChanged);
  void refreshTree();
  void markTreeRow();
  void rebuildChart();
  QString studyName() const;
  int bestK(const QString& actor) const;
  SolverMode solverOf(const QString& actor) const;  // the mode its result was solved in
  const Actor* actorNamed(const QString& name) const;
  int actorIndex(const QString& name) const;
  const SweepPoint* currentPoint() const;
  void refreshShapeBars();  // the current set's bars beside PFA's of its size (set_display.cpp)
  // The set a chart key names, the edited set included (edited_set_display.cpp).
  std::optional<ResolvedSet> resolveShown(const ActorAnalysis& analysis, const ChartSet& set) const;
  std::optional<ShapeBars> barsShown(const ActorAnalysis& analysis, const ChartSet& set) const;
  ActorCurve chartCurveOf(const ActorAnalysis& analysis) const;  // with the edited set's point
  void buildEditDock(QDockWidget* study);                        // behind the study tree's tab
  void onEditedSetChanged();
  void onEditedSetScored();
  void endEditingIfGone();  // the edited set's study or results were replaced

  JobRunner* runner_;
  CurrentSelection* selection_;
  std::shared_ptr<const LoadedStudy> loaded_;
  // What the views show: the committed results, and those of the running job as they come.
  std::map<QString, std::shared_ptr<const ActorAnalysis>> results_;
  // The results and parameters of the last completed run or opened file: what a cancelled
  // or failed run goes back to, and what Save writes.
  std::map<QString, std::shared_ptr<const ActorAnalysis>> committed_;
  AnalysisParameters parameters_;
  std::map<QString, std::shared_ptr<const ActorAnalysis>> pending_;  // of the running job
  AnalysisParameters runParameters_;                                 // of the running job
  bool unsaved_ = false;
  std::function<void()> afterIdle_;  // a load asked for while a run was stopping
  std::vector<std::function<void()>> announcements_;
  DiscardQuestion askDiscard_;
  SaveFolderQuestion askSaveFolder_;
  double lastProgress_ = 0.0;
  QString picked_;

  QTreeWidget* tree_;
  VtkView* headView_;
  std::unique_ptr<HeadScene> headScene_;
  QSlider* kSlider_;
  QLabel *kLabel_, *markerInfo_, *legend_, *statusText_;
  QCheckBox* scalarBarBox_;
  CurveChart* chart_;
  ShapeErrorChart* shapes_;
  LayoutEditPanel* editor_ = nullptr;
  AnimationView* animation_;
  QPlainTextEdit* log_;
  QProgressBar* progress_;
  QPushButton* cancel_;
  std::unique_ptr<RecentFiles> recent_;  // File › Open recent
};

}  // namespace markerlab::gui
