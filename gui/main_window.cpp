#include "main_window.h"

#include <vtkCamera.h>
#include <vtkOutputWindow.h>
#include <vtkRenderer.h>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSaveFile>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QStatusBar>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>
#include <stdexcept>

#include "animation_view.h"
#include "chart_export.h"
#include "curve_chart.h"
#include "curve_model.h"
#include "figures.h"
#include "head_scene.h"
#include "io/layout_io.h"
#include "io/results_io.h"
#include "run_dialog.h"
#include "vtk_view.h"

namespace markerlab::gui {

namespace {

// VTK's warnings and errors land in the log panel instead of a console nobody reads.
class LogOutputWindow : public vtkOutputWindow {
 public:
  static LogOutputWindow* New() { return new LogOutputWindow; }
  std::function<void(const QString&)> sink;
  void DisplayText(const char* text) override {
    if (sink && text) sink(QString("VTK: ") + QString::fromUtf8(text).trimmed());
  }
};

void saveText(const QString& path, const QByteArray& text) {
  QSaveFile file(path);  // a temporary file renamed into place on commit
  if (!file.open(QIODevice::WriteOnly) || file.write(text) != text.size() || !file.commit())
    throw std::runtime_error(path.toStdString() +
                             ": cannot write: " + file.errorString().toStdString());
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), runner_(new JobRunner(this)) {
  setWindowTitle("MarkerLab");
  setAcceptDrops(true);
  setDockNestingEnabled(true);

  // Centre: the head of the current actor, with the k slider and camera presets.
  auto* centre = new QWidget;
  auto* centreLayout = new QVBoxLayout(centre);
  headView_ = new VtkView;
  headScene_ = std::make_unique<HeadScene>(headView_->renderer());
  centreLayout->addWidget(headView_, 1);
  auto* headControls = new QHBoxLayout;
  kLabel_ = new QLabel("k: -");
  kSlider_ = new QSlider(Qt::Horizontal);
  kSlider_->setEnabled(false);
  headControls->addWidget(kLabel_);
  headControls->addWidget(kSlider_, 1);
  for (auto [name, preset] :
       {std::pair{"Front", CameraPreset::Front}, std::pair{"Left", CameraPreset::Left},
        std::pair{"Right", CameraPreset::Right}}) {
    auto* b = new QToolButton;
    b->setText(name);
    connect(b, &QToolButton::clicked, this, [this, preset = preset] {
      headScene_->setCamera(preset);
      headView_->requestRender();
    });
    headControls->addWidget(b);
  }
  auto* scalarBar = new QCheckBox("Scale");
  scalarBar->setChecked(true);
  connect(scalarBar, &QCheckBox::toggled, this, [this](bool on) {
    headScene_->setScalarBarVisible(on);
    headView_->requestRender();
  });
  headControls->addWidget(scalarBar);
  centreLayout->addLayout(headControls);
  markerInfo_ =
      new QLabel("Hover or click a marker to see its name, mirror partner and frequency.");
  centreLayout->addWidget(markerInfo_);
  setCentralWidget(centre);
  connect(kSlider_, &QSlider::valueChanged, this, [this](int index) {
    auto r = result(currentActor_);
    if (r && index >= 0 && index < static_cast<int>(r->sweep.size())) selectK(r->sweep[index].k);
  });
  connect(headView_, &VtkView::clicked, this, [this](QPoint p) { pickAt(p); });
  // Hovering shows the marker under the mouse as clicking does; the pick is a projection of
  // the markers, cheap enough for every mouse move.
  connect(headView_, &VtkView::hovered, this, [this](QPoint p) { pickAt(p); });

  auto dock = [this](const QString& title, QWidget* widget, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title);  // for saveState
    d->setWidget(widget);
    addDockWidget(area, d);
    return d;
  };
  tree_ = new QTreeWidget;
  tree_->setHeaderLabels({"Study", "Details"});
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  connect(tree_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item) {
    while (item->parent()) item = item->parent();
    selectActor(item->data(0, Qt::UserRole).toString());
  });
  dock("Study", tree_, Qt::LeftDockWidgetArea);
  chart_ = new CurveChart;
  connect(chart_, &CurveChart::pointClicked, this, [this](const QString& actor, int k) {
    if (actor != currentActor_) selectActor(actor);
    selectK(k);
  });
  QDockWidget* curves = dock("Curves", chart_, Qt::RightDockWidgetArea);
  animation_ = new AnimationView;
  dock("Animation", animation_, Qt::BottomDockWidgetArea);
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  dock("Log", log_, Qt::BottomDockWidgetArea);

  statusText_ =
      new QLabel("Open a study (File › Open) or the demo study (Help › Open demo study).");
  progress_ = new QProgressBar;
  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(240);
  progress_->setVisible(false);
  cancel_ = new QPushButton("Cancel");
  cancel_->setVisible(false);
  connect(cancel_, &QPushButton::clicked, this, &MainWindow::cancel);
  statusBar()->addWidget(statusText_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);

  auto vtkLog = vtkSmartPointer<LogOutputWindow>::New();
  vtkLog->sink = [this](const QString& line) {
    QMetaObject::invokeMethod(
        this, [this, line] { log(line); }, Qt::QueuedConnection);
  };
  vtkOutputWindow::SetInstance(vtkLog);

  AnalysisWorker* worker = runner_->worker();
  connect(worker, &AnalysisWorker::progress, this, [this](const QString& stage, double fraction) {
    lastProgress_ = fraction;
    progress_->setValue(static_cast<int>(std::lround(fraction * 1000)));
    statusText_->setText(stage);
    emit progressChanged(fraction);
  });
  connect(
      worker, &AnalysisWorker::studyLoaded, this, [this](std::shared_ptr<const LoadedStudy> study) {
        runner_->setBusy(false);
        progress_->setVisible(false);
        cancel_->setVisible(false);
        loaded_ = std::move(study);
        results_.clear();
        chart_->clear();
        log(QString("loaded %1: %2 actors").arg(loaded_->source).arg(loaded_->study.actors.size()));
        statusText_->setText(QString("%1 — Analysis › Run to select markers").arg(loaded_->source));
        if (!loaded_->source.startsWith("built-in")) addRecent(loaded_->source);
        refreshTree();
        if (!loaded_->study.actors.empty())
          selectActor(QString::fromStdString(loaded_->study.actors.front().name));
        emit studyLoaded();
      });
  connect(worker, &AnalysisWorker::failed, this, [this](const QString& message) {
    const bool wasLoading = job_ == Job::Loading;
    job_ = Job::None;
    runner_->setBusy(false);
    progress_->setVisible(false);
    cancel_->setVisible(false);
    pending_.clear();
    log("error: " + message);
    // The window stays usable with what was loaded before.
    showError("MarkerLab", message);
    statusText_->setText("Error: " + message.left(160));
    if (wasLoading) emit loadFailed(message);
    emit analysisFinished(true);
  });
  connect(worker, &AnalysisWorker::actorAnalysed, this,
          [this](std::shared_ptr<const ActorAnalysis> a) {
            // Each actor's results show as soon as it is done.
            const QString name = QString::fromStdString(a->name);
            pending_[name] = a;
            results_[name] = a;
            chart_->setCurve(curveFromAnalysis(*a));
            log(QString("actor %1: %2 values of k, best k = %3 (%4 markers)")
                    .arg(name)
                    .arg(a->sweep.size())
                    .arg(a->best >= 0 ? a->sweep[a->best].k : -1)
                    .arg(a->best >= 0 ? a->sweep[a->best].faceMarkers.size() : 0));
            if (name == currentActor_ || currentActor_.isEmpty()) selectActor(name);
            refreshTree();
            emit actorAnalysed(name);
          });
  connect(worker, &AnalysisWorker::resultsOpened, this,
          [this](const QString& path, const AnalysisParameters& parameters) {
            runner_->setBusy(false);
            progress_->setVisible(false);
            cancel_->setVisible(false);
            parameters_ = parameters;
            animation_->setSolverMode(parameters.solver);
            pending_.clear();
            if (!currentActor_.isEmpty()) selectActor(currentActor_);
            addRecent(path);
            log(QString("opened %1: %2 actors, computed with %3 restarts, seed %4")
                    .arg(path)
                    .arg(results_.size())
                    .arg(parameters.pfa.restarts)
                    .arg(parameters.pfa.seed));
            statusText_->setText("results of " + path);
            emit resultsOpened(path);
          });
  connect(worker, &AnalysisWorker::analysisFinished, this, [this](bool cancelled, double seconds) {
    runner_->setBusy(false);
    progress_->setVisible(false);
    cancel_->setVisible(false);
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
  });

  buildMenus();
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  if (!settings.contains("window/geometry")) {
    resize(1400, 900);
    // The first time: room for the chart's axes, the head keeps the rest.
    resizeDocks({curves}, {460}, Qt::Horizontal);
  }
}

MainWindow::~MainWindow() {
  vtkOutputWindow::SetInstance(nullptr);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  runner_->worker()->cancel();
  QMainWindow::closeEvent(event);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open study…", QKeySequence::Open, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Open study", QString(),
                                                      "MarkerLab study (*.study.json *.json)");
    if (!path.isEmpty()) openStudy(path);
  });
  file->addAction("Open r&esults…", QKeySequence("Ctrl+Shift+O"), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Open results", QString(),
                                                      "MarkerLab results (results.json *.json)");
    if (!path.isEmpty()) openResults(path);
  });
  recentMenu_ = file->addMenu("Open &recent");
  rebuildRecentMenu();
  file->addSeparator();
  file->addAction("Save &results…", this, [this] {
    if (results_.empty()) return showError("Save results", "There are no results to save yet.");
    const QString dir =
        QFileDialog::getExistingDirectory(this, "Folder for results.json and curve.csv");
    if (dir.isEmpty()) return;
    if (QFileInfo::exists(dir + "/results.json") &&
        !qEnvironmentVariableIsSet("MARKERLAB_NO_DIALOGS") &&
        QMessageBox::question(this, "Save results",
                              dir + "/results.json exists already. Replace it?") !=
            QMessageBox::Yes)
      return;
    try {
      saveResults(dir);
      log("wrote " + dir + "/results.json");
    } catch (const std::exception& e) {
      showError("Save results", e.what());
    }
  });
  QMenu* exportMenu = file->addMenu("&Export");
  auto exportAction = [this, exportMenu](const QString& title, const QString& filter, auto write) {
    exportMenu->addAction(title, this, [this, title, filter, write] {
      const QString path = QFileDialog::getSaveFileName(this, title, QString(), filter);
      if (path.isEmpty()) return;
      try {
        write(path);
        log("exported " + path);
      } catch (const std::exception& e) {
        showError(title, e.what());
      }
    });
  };
  exportAction("Chart as SVG…", "SVG (*.svg)",
               [this](const QString& p) { exportChartSvg(chart_->chart(), p); });
  exportAction("Chart as PDF…", "PDF (*.pdf)",
               [this](const QString& p) { exportChartPdf(chart_->chart(), p); });
  // PNGs ask for their resolution first, remembered for the next figure.
  exportMenu->addAction("Chart as PNG…", this, [this] {
    QSettings settings;
    bool ok = false;
    const int dpi = QInputDialog::getInt(this, "Chart as PNG", "Resolution (dots per inch):",
                                         settings.value("export/chartDpi", kFigureDpi).toInt(), 72,
                                         1200, 50, &ok);
    if (!ok) return;
    settings.setValue("export/chartDpi", dpi);
    const QString path =
        QFileDialog::getSaveFileName(this, "Chart as PNG", QString(), "PNG (*.png)");
    if (path.isEmpty()) return;
    try {
      exportChartPng(chart_->chart(), path, kFigureWidthMm, kFigureHeightMm, dpi);
      log(QString("exported %1 (%2 dpi)").arg(path).arg(dpi));
    } catch (const std::exception& e) {
      showError("Chart as PNG", e.what());
    }
  });
  exportMenu->addAction("Head as PNG…", this, [this] {
    QSettings settings;
    QDialog options(this);
    options.setWindowTitle("Head as PNG");
    auto* form = new QFormLayout(&options);
    auto* width = new QSpinBox;
    auto* height = new QSpinBox;
    for (QSpinBox* box : {width, height}) {
      box->setRange(64, 8192);
      box->setSuffix(" px");
    }
    width->setValue(settings.value("export/headWidth", 2400).toInt());
    height->setValue(settings.value("export/headHeight", 1800).toInt());
    auto* bar = new QCheckBox("with the scalar bar");
    bar->setChecked(settings.value("export/headScalarBar", true).toBool());
    form->addRow("Width", width);
    form->addRow("Height", height);
    form->addRow(bar);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    connect(buttons, &QDialogButtonBox::accepted, &options, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &options, &QDialog::reject);
    form->addRow(buttons);
    if (options.exec() != QDialog::Accepted) return;
    settings.setValue("export/headWidth", width->value());
    settings.setValue("export/headHeight", height->value());
    settings.setValue("export/headScalarBar", bar->isChecked());
    const QString path =
        QFileDialog::getSaveFileName(this, "Head as PNG", QString(), "PNG (*.png)");
    if (path.isEmpty()) return;
    try {
      exportHeadPng(path, width->value(), height->value(), bar->isChecked());
      log(QString("exported %1 (%2 x %3)").arg(path).arg(width->value()).arg(height->value()));
    } catch (const std::exception& e) {
      showError("Head as PNG", e.what());
    }
  });
  exportAction("Selection as layout JSON…", "Layout (*.layout.json)",
               [this](const QString& p) { exportSelectionLayout(p); });
  exportAction("Selection as CSV…", "CSV (*.csv)",
               [this](const QString& p) { exportSelectionCsv(p); });
  exportAction("Curve as CSV…", "CSV (*.csv)", [this](const QString& p) { exportCurveCsv(p); });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* analysis = menuBar()->addMenu("&Analysis");
  analysis->addAction("&Run…", QKeySequence("Ctrl+R"), this, [this] {
    if (!loaded_) return showError("Run analysis", "Open a study first.");
    RunDialog dialog(parameters_, this);
    if (dialog.exec() == QDialog::Accepted) runAnalysis(dialog.parameters());
  });
  analysis->addAction("&Cancel", QKeySequence("Esc"), this, &MainWindow::cancel);

  QMenu* view = menuBar()->addMenu("&View");
  auto* xk = view->addAction("Curves against k");
  xk->setCheckable(true);
  connect(xk, &QAction::toggled, this, [this](bool on) {
    chart_->setXAxis(on ? CurveChart::XAxis::K : CurveChart::XAxis::Markers);
  });
  auto* logAxis = view->addAction("Logarithmic error axis");
  logAxis->setCheckable(true);
  connect(logAxis, &QAction::toggled, chart_, &CurveChart::setLogarithmic);
  view->addAction("Reset camera", this, [this] {
    headScene_->resetCamera();
    headView_->requestRender();
  });

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("Open &demo study", this, &MainWindow::openDemoStudy);
  help->addAction("&About MarkerLab", this, [this] {
    QMessageBox::about(this, "About MarkerLab",
                       "MarkerLab " MARKERLAB_GUI_VERSION
                       "\nMarker selection for facial motion capture by "
                       "Principal Feature Analysis (Wellein, Curio & Bülthoff).");
  });
}

void MainWindow::log(const QString& line) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("hh:mm:ss ") + line);
}

void MainWindow::showError(const QString& title, const QString& message) {
  log("error: " + message);
  if (qEnvironmentVariableIsSet("MARKERLAB_NO_DIALOGS")) return;  // tests: no modal loop
  QMessageBox::warning(this, title, message);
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
  // The format name sits in the first lines of every file MarkerLab writes.
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return QFileInfo(path).fileName().endsWith("results.json");
  return file.read(4096).contains("\"markerlab-results\"");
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

std::shared_ptr<const ActorAnalysis> MainWindow::result(const QString& actor) const {
  auto it = results_.find(actor);
  return it == results_.end() ? nullptr : it->second;
}

const Actor* MainWindow::actorNamed(const QString& name) const {
  const int i = actorIndex(name);
  return i < 0 ? nullptr : &loaded_->study.actors[i];
}

int MainWindow::actorIndex(const QString& name) const {
  if (!loaded_) return -1;
  for (std::size_t i = 0; i < loaded_->study.actors.size(); ++i)
    if (QString::fromStdString(loaded_->study.actors[i].name) == name) return static_cast<int>(i);
  return -1;
}

const SweepPoint* MainWindow::currentPoint() const {
  auto r = result(currentActor_);
  if (!r) return nullptr;
  for (const auto& p : r->sweep)
    if (p.k == currentK_) return &p;
  return nullptr;
}

void MainWindow::refreshTree() {
  tree_->clear();
  if (!loaded_) return;
  for (const Actor& a : loaded_->study.actors) {
    const QString name = QString::fromStdString(a.name);
    auto* item =
        new QTreeWidgetItem(tree_, {name, a.isPlainCapture() ? "plain capture" : "scans + basis"});
    item->setData(0, Qt::UserRole, name);
    new QTreeWidgetItem(item, {"layout", QString("%1 face + %2 head markers")
                                             .arg(a.layout.faceMarkers().size())
                                             .arg(a.layout.headMarkers().size())});
    if (a.scans)
      new QTreeWidgetItem(item, {"scans", QString("%1 vertices, %2 shapes")
                                              .arg(a.scans->vertexCount())
                                              .arg(a.scans->shapes.size())});
    if (a.basisTake)
      new QTreeWidgetItem(
          item,
          {"basis take", QString("%1 (%2 frames)")
                             .arg(QFileInfo(QString::fromStdString(a.basisTake->source)).fileName())
                             .arg(a.basisTake->frameCount())});
    for (const Take& t : a.takes)
      new QTreeWidgetItem(item,
                          {"take", QString("%1 (%2 frames, %3 Hz)")
                                       .arg(QFileInfo(QString::fromStdString(t.source)).fileName())
                                       .arg(t.frameCount())
                                       .arg(t.rateHz)});
    if (auto r = result(name); r && r->best >= 0)
      new QTreeWidgetItem(
          item, {"best set", QString("k = %1, %2 markers, %3 %4")
                                 .arg(r->sweep[r->best].k)
                                 .arg(r->sweep[r->best].faceMarkers.size())
                                 .arg(r->sweep[r->best].error, 0, 'g', 4)
                                 .arg(r->metric == ErrorMetric::WeightMse ? "MSE" : "mm")});
    item->setExpanded(true);
  }
}

void MainWindow::selectActor(const QString& actor) {
  const int index = actorIndex(actor);
  if (index < 0) return;
  const bool changed = actor != currentActor_ || !headScene_->hasModel();
  currentActor_ = actor;
  if (changed) {
    headScene_->setModel(loaded_->heads[index], loaded_->study.actors[index].layout);
    headScene_->setScalarBarVisible(true);
  }
  auto r = result(actor);
  kSlider_->blockSignals(true);
  if (r && !r->sweep.empty()) {
    kSlider_->setEnabled(true);
    kSlider_->setRange(0, static_cast<int>(r->sweep.size()) - 1);
    kSlider_->blockSignals(false);
    animation_->setActor(&loaded_->study.actors[index], &loaded_->heads[index], r);
    selectK(r->best >= 0 ? r->sweep[r->best].k : r->sweep.front().k);
  } else {
    kSlider_->setEnabled(false);
    kSlider_->blockSignals(false);
    currentK_ = -1;
    kLabel_->setText("k: -");
    headScene_->clearSelection();
    animation_->setActor(&loaded_->study.actors[index], &loaded_->heads[index], nullptr);
  }
  headView_->requestRender();
}

void MainWindow::selectK(int k) {
  auto r = result(currentActor_);
  if (!r) return;
  int index = -1;
  for (std::size_t i = 0; i < r->sweep.size(); ++i)
    if (r->sweep[i].k == k) index = static_cast<int>(i);
  if (index < 0) return;
  currentK_ = k;
  kSlider_->blockSignals(true);
  kSlider_->setValue(index);
  kSlider_->blockSignals(false);
  const SweepPoint& p = r->sweep[index];
  kLabel_->setText(QString("k = %1: %2 markers%3")
                       .arg(k)
                       .arg(p.faceMarkers.size())
                       .arg(index == r->best ? " (best)" : ""));
  refreshHead();
  chart_->setSelected(currentActor_, k);
  animation_->setComparedSet(p.faceMarkers, k);
}

void MainWindow::refreshHead() {
  auto r = result(currentActor_);
  const SweepPoint* p = currentPoint();
  if (!r || !p || !actorNamed(currentActor_)) return;
  headScene_->setSelection(*r, *p);
  headView_->requestRender();
}

QString MainWindow::pickAt(QPoint position) {
  if (!headScene_->hasModel()) return {};
  const double ratio = headView_->devicePixelRatioF();
  // Display coordinates have their origin bottom left.
  const int marker = headScene_->pick(position.x() * ratio,
                                      (headView_->height() - position.y()) * ratio, 14.0 * ratio);
  if (marker < 0) {
    picked_.clear();
    return {};
  }
  const LayoutMarker& m = headScene_->layout().markers[marker];
  picked_ = QString::fromStdString(m.name);
  QString text =
      QString("%1 (%2)").arg(picked_, m.role == MarkerRole::Head ? "head marker" : "face marker");
  if (!m.mirror.empty()) text += ", mirror " + QString::fromStdString(m.mirror);
  auto r = result(currentActor_);
  if (const SweepPoint* p = currentPoint(); r && p && m.role == MarkerRole::Face)
    for (std::size_t i = 0; i < r->faceMarkerLayoutIndex.size(); ++i)
      if (r->faceMarkerLayoutIndex[i] == marker)
        text += QString(", selected in %1 % of the restarts at k = %2")
                    .arg(100 * p->frequency[i], 0, 'f', 1)
                    .arg(currentK_);
  markerInfo_->setText(text);
  return picked_;
}

QString MainWindow::markerInfo() const {
  return markerInfo_->text();
}

void MainWindow::exportSelectionLayout(const QString& path) const {
  const Actor* actor = actorNamed(currentActor_);
  auto r = result(currentActor_);
  const SweepPoint* p = currentPoint();
  if (!actor || !r || !p)
    throw std::runtime_error("no selection to export: run the analysis first");
  // The chosen face markers plus every head marker: ready for the next capture session.
  Layout out;
  std::vector<char> keep(actor->layout.markers.size(), 0);
  for (int m : p->faceMarkers) keep[r->faceMarkerLayoutIndex[m]] = 1;
  for (std::size_t m = 0; m < actor->layout.markers.size(); ++m)
    if (keep[m] || actor->layout.markers[m].role == MarkerRole::Head)
      out.markers.push_back(actor->layout.markers[m]);
  saveText(path, QByteArray::fromStdString(layoutToJson(out)));
}

void MainWindow::exportSelectionCsv(const QString& path) const {
  const Actor* actor = actorNamed(currentActor_);
  auto r = result(currentActor_);
  const SweepPoint* p = currentPoint();
  if (!actor || !r || !p)
    throw std::runtime_error("no selection to export: run the analysis first");
  QByteArray csv = "actor,k,marker,mirror,frequency,selected\n";
  for (std::size_t i = 0; i < r->faceMarkerNames.size(); ++i) {
    const bool selected = std::find(p->faceMarkers.begin(), p->faceMarkers.end(),
                                    static_cast<int>(i)) != p->faceMarkers.end();
    const LayoutMarker& m = actor->layout.markers[r->faceMarkerLayoutIndex[i]];
    csv += QString("%1,%2,%3,%4,%5,%6\n")
               .arg(currentActor_)
               .arg(currentK_)
               .arg(QString::fromStdString(m.name), QString::fromStdString(m.mirror))
               .arg(p->frequency[i], 0, 'g', 17)
               .arg(selected ? 1 : 0)
               .toUtf8();
  }
  saveText(path, csv);
}

void MainWindow::exportCurveCsv(const QString& path) const {
  StudyAnalysis analysis;
  if (loaded_)
    for (const Actor& a : loaded_->study.actors)
      if (auto r = result(QString::fromStdString(a.name))) analysis.actors.push_back(*r);
  if (analysis.actors.empty())
    throw std::runtime_error("no curves to export: run the analysis first");
  saveText(path, QByteArray::fromStdString(curveToCsv(analysis)));
}

void MainWindow::saveResults(const QString& folder) const {
  if (results_.empty()) throw std::runtime_error("no results to save: run the analysis first");
  StudyAnalysis analysis;
  analysis.parameters = parameters_;
  for (const Actor& a : loaded_->study.actors)
    if (auto r = result(QString::fromStdString(a.name))) analysis.actors.push_back(*r);
  // The study is named in the file, so that File › Open results can show it again.
  const std::string study =
      loaded_->source.startsWith("built-in") ? kBuiltinDemoStudy : loaded_->source.toStdString();
  writeResults(folder.toStdString(), analysis, "markerlab " MARKERLAB_GUI_VERSION, true, study);
}

void MainWindow::exportHeadPng(const QString& path, int width, int height, bool scalarBar) {
  const int index = actorIndex(currentActor_);
  if (index < 0) throw std::runtime_error("no head to export: open a study first");
  // Offscreen at the asked size with the view's camera: what the researcher sees, larger.
  auto r = result(currentActor_);
  renderHeadPng(loaded_->heads[index], loaded_->study.actors[index].layout, r.get(), currentPoint(),
                path.toStdString(), width, height, scalarBar,
                headView_->renderer()->GetActiveCamera());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const auto urls = event->mimeData()->urls();
  if (!urls.isEmpty() && urls.front().isLocalFile()) openFile(urls.front().toLocalFile());
}

void MainWindow::addRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recent").toStringList();
  recent.removeAll(path);
  recent.prepend(QFileInfo(path).absoluteFilePath());
  while (recent.size() > 8) recent.removeLast();
  settings.setValue("recent", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings().value("recent").toStringList();
  for (const QString& path : recent)
    recentMenu_->addAction(path, this, [this, path] { openFile(path); });
  recentMenu_->setEnabled(!recent.isEmpty());
}

}  // namespace markerlab::gui
