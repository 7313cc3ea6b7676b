#include "gui/main_window.h"

#include <vtkOutputWindow.h>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <functional>

#include "gui/animation_view.h"
#include "gui/current_selection.h"
#include "gui/curve_chart.h"
#include "gui/glyph_legend.h"
#include "gui/head_scene.h"
#include "gui/recent_files.h"
#include "gui/shape_chart.h"
#include "gui/vtk_view.h"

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

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), runner_(new JobRunner(this)), selection_(new CurrentSelection(this)) {
  setWindowTitle(selection_->windowTitle());
  askDiscard_ = [this](const QString& title, const QString& text, bool canSave) {
    if (qEnvironmentVariableIsSet("MARKERLAB_NO_DIALOGS")) return UnsavedAnswer::Discard;
    const auto buttons = (canSave ? QMessageBox::Save : QMessageBox::NoButton) |
                         QMessageBox::Discard | QMessageBox::Cancel;
    switch (QMessageBox::question(this, title, text, buttons,
                                  canSave ? QMessageBox::Save : QMessageBox::Cancel)) {
      case QMessageBox::Save:
        return UnsavedAnswer::Save;
      case QMessageBox::Discard:
        return UnsavedAnswer::Discard;
      default:
        return UnsavedAnswer::Cancel;
    }
  };
  askSaveFolder_ = [this] { return askResultsFolder(); };
  setAcceptDrops(true);
  setDockNestingEnabled(true);
  buildHeadPanel();
  QDockWidget* curves = buildDocks();
  buildStatusBar();
  sendVtkMessagesToLog();
  connectWorker();
  buildMenus();
  // Every view draws the current study, actor and k from one place.
  connect(selection_, &CurrentSelection::changed, this, &MainWindow::showSelection);
  applyState();
  restoreWindowLayout(curves);
}

MainWindow::~MainWindow() {
  // The worker stops and its thread is joined while every widget it reports to still exists.
  delete runner_;
  vtkOutputWindow::SetInstance(nullptr);
}

// Centre: the head of the current actor, with the k slider and camera presets.
void MainWindow::buildHeadPanel() {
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
  // The bar explains the marker colours; it shows only once there are frequencies.
  scalarBarBox_ = new QCheckBox("Colour bar");
  scalarBarBox_->setToolTip("Show the selection-frequency colour bar under the head");
  scalarBarBox_->setChecked(true);
  connect(scalarBarBox_, &QCheckBox::toggled, this, [this](bool on) {
    headScene_->setScalarBarVisible(on);
    headView_->requestRender();
  });
  headControls->addWidget(scalarBarBox_);
  centreLayout->addLayout(headControls);
  legend_ = new QLabel(glyphLegendHtml(GlyphLegend::BeforeAnalysis));
  legend_->setWordWrap(true);
  centreLayout->addWidget(legend_);
  markerInfo_ = new QLabel(kMarkerInfoHint);
  centreLayout->addWidget(markerInfo_);
  setCentralWidget(centre);
  connect(kSlider_, &QSlider::valueChanged, this, [this](int index) {
    auto r = result(currentActor());
    if (r && index >= 0 && index < static_cast<int>(r->sweep.size())) selectK(r->sweep[index].k);
  });
  connect(headView_, &VtkView::clicked, this, [this](QPoint p) { pickAt(p); });
  // Title, labels and bar of the colour bar need about 3.5 lines of its 13 px text.
  connect(headView_, &VtkView::resized, this, [this](int, int height) {
    headScene_->fitScalarBar(4 * 13 + 6, height);
  });
  // Hovering shows the marker under the mouse as clicking does; the pick is a projection of
  // the markers, cheap enough for every mouse move.
  connect(headView_, &VtkView::hovered, this, [this](QPoint p) { pickAt(p); });
}

QDockWidget* MainWindow::buildDocks() {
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
    const QString actor = item->data(0, Qt::UserRole).toString();
    if (actor != currentActor()) selectActor(actor);
  });
  QDockWidget* study = dock("Study", tree_, Qt::LeftDockWidgetArea);
  chart_ = new CurveChart;
  connect(chart_, &CurveChart::setClicked, this, &MainWindow::selectSet);
  QDockWidget* curves = dock("Curves", chart_, Qt::RightDockWidgetArea);
  shapes_ = new ShapeErrorChart;
  connect(shapes_, &ShapeErrorChart::shapeClicked, this, &MainWindow::showShape);
  splitDockWidget(curves, dock("Expressions", shapes_, Qt::RightDockWidgetArea), Qt::Vertical);
  animation_ = new AnimationView;
  QDockWidget* animation = dock("Animation", animation_, Qt::BottomDockWidgetArea);
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  // The log behind the animation's tab: the comparison gets the whole width of the window.
  QDockWidget* logDock = dock("Log", log_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(animation, logDock);
  animation->raise();
  buildEditDock(study);
  return curves;
}

void MainWindow::buildStatusBar() {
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
}

void MainWindow::sendVtkMessagesToLog() {
  auto vtkLog = vtkSmartPointer<LogOutputWindow>::New();
  vtkLog->sink = [this](const QString& line) {
    QMetaObject::invokeMethod(
        this, [this, line] { log(line); }, Qt::QueuedConnection);
  };
  vtkOutputWindow::SetInstance(vtkLog);
}

void MainWindow::restoreWindowLayout(QDockWidget* curves) {
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  if (!settings.contains("window/geometry")) {
    // The first time: 1400 x 900, or the screen where it is smaller.
    QSize size(1400, 900);
    if (const QScreen* s = screen()) size = size.boundedTo(s->availableGeometry().size());
    arrangeFor(size, curves);
  }
}

void MainWindow::arrangeFor(QSize size, QDockWidget* curves) {
  if (!curves) curves = findChild<QDockWidget*>("Curves");
  auto* animation = findChild<QDockWidget*>("Animation");
  auto* expressions = findChild<QDockWidget*>("Expressions");
  auto* logDock = findChild<QDockWidget*>("Log");
  // Under the head, the comparison's heads at least as tall as the main one where the screen
  // has room. On a short screen (1280 x 720) the two cannot both be large one above the other:
  // the comparison and the log go behind the bars' tab at the right, and the head keeps the
  // window's height, its colour bar's title whole.
  const bool shortScreen = size.height() < 860;
  // Otherwise the right column (curves, bars) runs down to the status bar: the chart and the
  // bars get the window's height and keep their axis labels whole; the comparison sits under
  // the head.
  setCorner(Qt::BottomRightCorner,
            shortScreen ? Qt::BottomDockWidgetArea : Qt::RightDockWidgetArea);
  if (animation && expressions && logDock) {
    if (shortScreen) {
      tabifyDockWidget(expressions, animation);
      tabifyDockWidget(expressions, logDock);
      expressions->raise();
    } else if (dockWidgetArea(animation) != Qt::BottomDockWidgetArea) {
      addDockWidget(Qt::BottomDockWidgetArea, animation);
      addDockWidget(Qt::BottomDockWidgetArea, logDock);
      tabifyDockWidget(animation, logDock);
      animation->raise();
    }
  }
  // The least size of the docks as they are arranged now, not as the layout last saw them:
  // resize clamps to the window's minimum size, and the layout would otherwise recompute it
  // only later, from the event loop, after the window was made too wide.
  if (QLayout* l = layout()) l->activate();
  resize(size);
  // Room for the chart's axes, the head keeps the rest.
  resizeDocks({curves}, {std::min(460, size.width() * 36 / 100)}, Qt::Horizontal);
  if (animation && !shortScreen) resizeDocks({animation}, {size.height() * 56 / 100}, Qt::Vertical);
  if (shortScreen) resizeDocks({curves}, {size.height() * 42 / 100}, Qt::Vertical);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!mayDiscard("Quit")) return event->ignore();
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  runner_->cancel();  // the runner joins its thread when the window goes
  QMainWindow::closeEvent(event);
}

void MainWindow::log(const QString& line) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("hh:mm:ss ") + line);
}

void MainWindow::showError(const QString& title, const QString& message) {
  log("error: " + message);
  if (qEnvironmentVariableIsSet("MARKERLAB_NO_DIALOGS")) return;  // tests: no modal loop
  QMessageBox::warning(this, title, message);
}

}  // namespace markerlab::gui
