// The menu bar, and what its entries ask (a file name, a resolution) before they act.
#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>

#include "gui/chart_export.h"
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
  buildViewMenu();
  buildHelpMenu();
}

void MainWindow::buildFileMenu() {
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
  recent_ = std::make_unique<RecentFiles>(file->addMenu("Open &recent"),
                                          [this](const QString& path) { openFile(path); });
  file->addSeparator();
  file->addAction("Save &results…", this, &MainWindow::askAndSaveResults);
  buildExportMenu(file);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
}

void MainWindow::askAndSaveResults() {
  if (results_.empty()) return showError("Save results", "There are no results to save yet.");
  const QString dir =
      QFileDialog::getExistingDirectory(this, "Folder for results.json and curve.csv");
  if (dir.isEmpty()) return;
  if (QFileInfo::exists(dir + "/results.json") &&
      !qEnvironmentVariableIsSet("MARKERLAB_NO_DIALOGS") &&
      QMessageBox::question(this, "Save results",
                            dir + "/results.json exists already. Replace it?") != QMessageBox::Yes)
    return;
  try {
    saveResults(dir);
    log("wrote " + dir + "/results.json");
  } catch (const std::exception& e) {
    showError("Save results", e.what());
  }
}

void MainWindow::buildExportMenu(QMenu* file) {
  QMenu* exportMenu = file->addMenu("&Export");
  addExportAction(exportMenu, "Chart as SVG…", "SVG (*.svg)",
                  [this](const QString& p) { exportChartSvg(chart_->chart(), p); });
  addExportAction(exportMenu, "Chart as PDF…", "PDF (*.pdf)",
                  [this](const QString& p) { exportChartPdf(chart_->chart(), p); });
  exportMenu->addAction("Chart as PNG…", this, &MainWindow::askAndExportChartPng);
  exportMenu->addAction("Head as PNG…", this, &MainWindow::askAndExportHeadPng);
  addExportAction(exportMenu, "Selection as layout JSON…", "Layout (*.layout.json)",
                  [this](const QString& p) { exportSelectionLayout(p); });
  addExportAction(exportMenu, "Selection as CSV…", "CSV (*.csv)",
                  [this](const QString& p) { exportSelectionCsv(p); });
  addExportAction(exportMenu, "Curve as CSV…", "CSV (*.csv)",
                  [this](const QString& p) { exportCurveCsv(p); });
}

// An entry that asks for the file and writes it; a failure is shown, not thrown.
void MainWindow::addExportAction(QMenu* menu, const QString& title, const QString& filter,
                                 std::function<void(const QString&)> write) {
  menu->addAction(title, this, [this, title, filter, write = std::move(write)] {
    const QString path = QFileDialog::getSaveFileName(this, title, QString(), filter);
    if (path.isEmpty()) return;
    try {
      write(path);
      log("exported " + path);
    } catch (const std::exception& e) {
      showError(title, e.what());
    }
  });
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
  const QString path = QFileDialog::getSaveFileName(this, "Chart as PNG", QString(), "PNG (*.png)");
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
  const QString path = QFileDialog::getSaveFileName(this, "Head as PNG", QString(), "PNG (*.png)");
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
  analysis->addAction("&Run…", QKeySequence("Ctrl+R"), this, [this] {
    if (!loaded_) return showError("Run analysis", "Open a study first.");
    RunDialog dialog(parameters_, this);
    if (dialog.exec() == QDialog::Accepted) runAnalysis(dialog.parameters());
  });
  analysis->addAction("&Cancel", QKeySequence("Esc"), this, &MainWindow::cancel);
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
  help->addAction("Open &demo study", this, &MainWindow::openDemoStudy);
  help->addAction("&About MarkerLab", this, [this] {
    QMessageBox::about(this, "About MarkerLab",
                       "MarkerLab " MARKERLAB_GUI_VERSION
                       "\nMarker selection for facial motion capture by "
                       "Principal Feature Analysis (Wellein, Curio & Bülthoff).");
  });
}

}  // namespace markerlab::gui
