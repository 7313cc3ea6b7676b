// The menu bar, and what its entries ask (a file name, a resolution) before they act.
#include <QAction>
#include <QDir>
#include <QRegularExpression>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>

#include "gui/chart_export.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/figures.h"
#include "gui/head_png_dialog.h"
#include "gui/head_scene.h"
#include "gui/main_window.h"
#include "gui/recent_files.h"
#include "gui/run_dialog.h"
#include "gui/vtk_view.h"

namespace markerlab::gui {

void MainWindow::buildMenus() {
  buildFileMenu();
  buildAnalysisMenu();
  QMenu* tools = menuBar()->addMenu("&Tools");
  tools->addAction("&Design layout…", this, [this] { openDesignPanel(); })
      ->setObjectName("designLayout");
  buildViewMenu();
  buildHelpMenu();
}

namespace {

// Names the action, for applyState and tests.
QAction* named(QAction* action, const char* name) {
  action->setObjectName(name);
  return action;
}

}  // namespace

QAction* MainWindow::action(const QString& objectName) const {
  return findChild<QAction*>(objectName);
}

// One function of the job's state and of what is loaded: nothing is enabled that would only
// answer "not now".
void MainWindow::applyState() {
  const JobState state = runner_->state();
  const bool idle = state == JobState::Idle;
  // During a run, opening asks whether to stop it (mayDiscard); while a file loads or a run
  // stops, it waits.
  const bool canOpen = idle || state == JobState::Analysing;
  const bool curves = !results_.empty();
  const bool point = currentPoint() != nullptr;
  const std::pair<const char*, bool> enabled[] = {
      {"openStudy", canOpen},
      {"openResults", canOpen},
      {"openDemo", canOpen},
      {"run", idle && loaded_},
      {"cancel", state == JobState::Loading || state == JobState::Analysing},
      {"saveResults", idle && !committed_.empty()},
      {"exportChartSvg", curves},
      {"exportChartPdf", curves},
      {"exportChartPng", curves},
      {"exportCurveCsv", curves},
      {"exportHeadPng", loaded_ && !currentActor().isEmpty()},
      {"exportSelectionLayout", currentSet().valid()},  // any selector's set
      {"exportSelectionCsv", point},
      {"designLayout", loaded_ != nullptr},
      {"editSet", currentSet().valid()},
  };
  for (const auto& [name, on] : enabled)
    if (QAction* a = action(name)) a->setEnabled(on);
  cancel_->setVisible(!idle);
  cancel_->setEnabled(state == JobState::Loading || state == JobState::Analysing);
}

// A file name to start the save dialog with: the study's or the actor's, and the set's k.
QString MainWindow::suggestedName(const QString& what) const {
  QString study = loaded_ ? QFileInfo(loaded_->source).fileName() : QString("markerlab");
  if (!loaded_ || loaded_->source.startsWith("built-in")) study = "demo";
  study.remove(QRegularExpression("(\\.study)?\\.json$"));
  const QString actor = currentActor().isEmpty() ? study : currentActor();
  const QString set = currentK() >= 0 ? QString(".k%1").arg(currentK()) : QString();
  QString name = what;
  name.replace("{study}", study).replace("{actor}", actor).replace("{set}", set);
  const QString dir = QSettings().value("export/folder").toString();
  return dir.isEmpty() ? name : QDir(dir).filePath(name);
}

QString MainWindow::askSavePath(const QString& title, const QString& name, const QString& filter) {
  const QString path = QFileDialog::getSaveFileName(this, title, suggestedName(name), filter);
  if (!path.isEmpty()) QSettings().setValue("export/folder", QFileInfo(path).absolutePath());
  return path;
}

void MainWindow::buildFileMenu() {
  QMenu* file = menuBar()->addMenu("&File");
  named(file->addAction("&Open study…", QKeySequence::Open, this,
                        [this] {
                          const QString path = QFileDialog::getOpenFileName(
                              this, "Open study", QString(), "MarkerLab study (*.study.json *.json)");
                          if (!path.isEmpty()) openStudy(path);
                        }),
        "openStudy");
  named(file->addAction("Open r&esults…", QKeySequence("Ctrl+Shift+O"), this,
                        [this] {
                          const QString path = QFileDialog::getOpenFileName(
                              this, "Open results", QString(),
                              "MarkerLab results (results.json *.json)");
                          if (!path.isEmpty()) openResults(path);
                        }),
        "openResults");
  QMenu* recent = file->addMenu("Open &recent");
  named(recent->menuAction(), "openRecent");
  recent_ = std::make_unique<RecentFiles>(recent, [this](const QString& path) { openFile(path); });
  file->addSeparator();
  named(file->addAction("Save &results…", this, &MainWindow::askAndSaveResults), "saveResults");
  buildExportMenu(file);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
}

QString MainWindow::askResultsFolder() {
  const QString dir = QFileDialog::getExistingDirectory(
      this, "Folder for results.json and curve.csv", QSettings().value("export/folder").toString());
  if (dir.isEmpty()) return {};
  if (QFileInfo::exists(dir + "/results.json") &&
      !qEnvironmentVariableIsSet("MARKERLAB_NO_DIALOGS") &&
      QMessageBox::question(this, "Save results",
                            dir + "/results.json exists already. Replace it?") != QMessageBox::Yes)
    return {};
  return dir;
}

bool MainWindow::saveResultsTo(const QString& folder) {
  try {
    saveResults(folder);
    log("wrote " + folder + "/results.json");
    return true;
  } catch (const std::exception& e) {
    showError("Save results", e.what());
    return false;
  }
}

void MainWindow::askAndSaveResults() {
  if (committed_.empty()) return showError("Save results", "There are no results to save yet.");
  if (const QString dir = askResultsFolder(); !dir.isEmpty()) saveResultsTo(dir);
}

void MainWindow::buildExportMenu(QMenu* file) {
  QMenu* exportMenu = file->addMenu("&Export");
  addExportAction(exportMenu, "exportChartSvg", "Chart as SVG…", "{study}.curves.svg",
                  "SVG (*.svg)", [this](const QString& p) { exportChartSvg(chart_->chart(), p); });
  addExportAction(exportMenu, "exportChartPdf", "Chart as PDF…", "{study}.curves.pdf",
                  "PDF (*.pdf)", [this](const QString& p) { exportChartPdf(chart_->chart(), p); });
  named(exportMenu->addAction("Chart as PNG…", this, &MainWindow::askAndExportChartPng),
        "exportChartPng");
  named(exportMenu->addAction("Head as PNG…", this, &MainWindow::askAndExportHeadPng),
        "exportHeadPng");
  addExportAction(exportMenu, "exportSelectionLayout", "Selection as layout JSON…",
                  "{actor}{set}.layout.json", "Layout (*.layout.json)",
                  [this](const QString& p) { exportSelectionLayout(p); });
  addExportAction(exportMenu, "exportSelectionCsv", "Selection as CSV…",
                  "{actor}{set}.selection.csv", "CSV (*.csv)",
                  [this](const QString& p) { exportSelectionCsv(p); });
  addExportAction(exportMenu, "exportCurveCsv", "Curve as CSV…", "{study}.curve.csv",
                  "CSV (*.csv)", [this](const QString& p) { exportCurveCsv(p); });
}

// An entry that asks for the file and writes it; a failure is shown, not thrown.
void MainWindow::addExportAction(QMenu* menu, const char* name, const QString& title,
                                 const QString& suggested, const QString& filter,
                                 std::function<void(const QString&)> write) {
  QAction* entry = menu->addAction(title, this, [this, title, suggested, filter,
                                                 write = std::move(write)] {
    const QString path = askSavePath(title, suggested, filter);
    if (path.isEmpty()) return;
    try {
      write(path);
      log("exported " + path);
    } catch (const std::exception& e) {
      showError(title, e.what());
    }
  });
  named(entry, name);
}

// PNGs ask for their resolution first, remembered for the next figure.
void MainWindow::askAndExportChartPng() {
  QSettings settings;
  bool ok = false;
  const int dpi = QInputDialog::getInt(this, "Chart as PNG", "Resolution (dots per inch):",
                                       settings.value("export/chartDpi", kFigureDpi).toInt(), 72,
                                       1200, 50, &ok);
  if (!ok) return;
  settings.setValue("export/chartDpi", dpi);
  const QString path = askSavePath("Chart as PNG", "{study}.curves.png", "PNG (*.png)");
  if (path.isEmpty()) return;
  try {
    exportChartPng(chart_->chart(), path, kFigureWidthMm, kFigureHeightMm, dpi);
    log(QString("exported %1 (%2 dpi)").arg(path).arg(dpi));
  } catch (const std::exception& e) {
    showError("Chart as PNG", e.what());
  }
}

void MainWindow::askAndExportHeadPng() {
  HeadPngDialog options(this);
  if (options.exec() != QDialog::Accepted) return;
  options.remember();
  const QString path = askSavePath("Head as PNG", "{actor}{set}.head.png", "PNG (*.png)");
  if (path.isEmpty()) return;
  try {
    exportHeadPng(path, options.widthPx(), options.heightPx(), options.scalarBar());
    log(QString("exported %1 (%2 x %3)").arg(path).arg(options.widthPx()).arg(options.heightPx()));
  } catch (const std::exception& e) {
    showError("Head as PNG", e.what());
  }
}

void MainWindow::buildAnalysisMenu() {
  QMenu* analysis = menuBar()->addMenu("&Analysis");
  named(analysis->addAction("&Run…", QKeySequence("Ctrl+R"), this,
                            [this] {
                              if (!loaded_) return showError("Run analysis", "Open a study first.");
                              RunDialog dialog(parameters_, this);
                              if (dialog.exec() == QDialog::Accepted)
                                runAnalysis(dialog.parameters());
                            }),
        "run");
  named(analysis->addAction("&Cancel", QKeySequence("Esc"), this, &MainWindow::cancel), "cancel");
  named(analysis->addAction("&Edit the current set by hand", QKeySequence("Ctrl+E"), this,
                            &MainWindow::editCurrentSet),
        "editSet");
}

void MainWindow::buildViewMenu() {
  QMenu* view = menuBar()->addMenu("&View");
  auto* xk = view->addAction("Curves against k");
  xk->setCheckable(true);
  connect(xk, &QAction::toggled, this, [this](bool on) {
    chart_->setXAxis(on ? CurveChart::XAxis::K : CurveChart::XAxis::Markers);
  });
  auto* logAxis = view->addAction("Logarithmic error axis");
  logAxis->setCheckable(true);
  connect(logAxis, &QAction::toggled, chart_, &CurveChart::setLogarithmic);
  // Each selector's error on frames it never saw (--folds): what a choice is worth on new data.
  auto* heldOut = view->addAction("Held-out error");
  heldOut->setCheckable(true);
  connect(heldOut, &QAction::toggled, chart_, &CurveChart::setHeldOut);
  view->addAction("Reset camera", this, [this] {
    headScene_->resetCamera();
    headView_->requestRender();
  });
}

void MainWindow::buildHelpMenu() {
  QMenu* help = menuBar()->addMenu("&Help");
  named(help->addAction("Open &demo study", this, &MainWindow::openDemoStudy), "openDemo");
  help->addAction("&About MarkerLab", this, [this] {
    QMessageBox::about(this, "About MarkerLab",
                       "MarkerLab " MARKERLAB_GUI_VERSION
                       "\nMarker selection for facial motion capture by "
                       "Principal Feature Analysis (Wellein, Curio & Bülthoff).");
  });
}

}  // namespace markerlab::gui
