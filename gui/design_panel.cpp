#include "design_panel.h"

#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <stdexcept>

#include "core/util/error.h"
#include "gui/analysis_job.h"
#include "gui/design_scene.h"
#include "gui/vtk_view.h"
#include "io/atomic_file.h"
#include "io/design_io.h"
#include "io/layout_io.h"

namespace markerlab::gui {

namespace {

QString rmse(double mse) {
  return QString::number(std::sqrt(mse), 'g', 3);
}

}  // namespace

DesignPanel::DesignPanel(std::shared_ptr<const LoadedStudy> study, int actor, QWidget* parent)
    : QDialog(parent), study_(std::move(study)), actor_(actor) {
  const Actor& a = study_->study.actors.at(static_cast<std::size_t>(actor_));
  if (!a.scans) throw InputError("actor '" + a.name + "' has no scans to design a layout on");
  setWindowTitle(QString("Design a layout — actor %1").arg(QString::fromStdString(a.name)));
  options_.everyCount = true;

  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel("Face markers at most:"));
  markers_ = new QSpinBox;
  markers_->setObjectName("designMarkers");
  markers_->setRange(2, 200);
  markers_->setValue(options_.maxFaceMarkers);
  top->addWidget(markers_);
  top->addWidget(new QLabel("spacing ≥"));
  spacing_ = new QDoubleSpinBox;
  spacing_->setObjectName("designSpacing");
  spacing_->setRange(1.0, 50.0);
  spacing_->setDecimals(1);
  spacing_->setSuffix(" mm");
  spacing_->setValue(options_.candidates.minSpacingMm);
  spacing_->setToolTip("The least distance between two face markers (design --min-spacing)");
  top->addWidget(spacing_);
  top->addWidget(new QLabel("noise"));
  noise_ = new QDoubleSpinBox;
  noise_->setObjectName("designNoise");
  noise_->setRange(0.0, 5.0);
  noise_->setDecimals(2);
  noise_->setSingleStep(0.05);
  noise_->setSuffix(" mm");
  noise_->setValue(options_.noiseMm);
  noise_->setToolTip("Gaussian noise of every simulated marker coordinate (design --noise)");
  top->addWidget(noise_);
  run_ = new QPushButton("Design");
  run_->setObjectName("designRun");
  cancel_ = new QPushButton("Cancel");
  cancel_->setObjectName("designCancel");
  save_ = new QPushButton("Save layout…");
  save_->setObjectName("designSave");
  top->addWidget(run_);
  top->addWidget(cancel_);
  top->addStretch(1);
  top->addWidget(save_);
  layout->addLayout(top);
  auto* inputs = new QHBoxLayout;
  weightsButton_ = new QPushButton("Performance weights…");
  weightsButton_->setObjectName("designWeights");
  weightsButton_->setToolTip(
      "A *.weights.csv the choice is made on (as design --weights)");
  heldOutButton_ = new QPushButton("Held-out weights…");
  heldOutButton_->setObjectName("designHeldOutWeights");
  heldOutButton_->setToolTip(
      "A *.weights.csv the chosen layout is judged on and the choice never sees (as design "
      "--held-out-weights)");
  inputs->addWidget(weightsButton_);
  inputs->addWidget(heldOutButton_);
  builtinButton_ = new QPushButton("Built-in mix");
  builtinButton_->setObjectName("designBuiltinMix");
  builtinButton_->setToolTip("Design and judge on the built-in mix of every shape again");
  inputs->addWidget(builtinButton_);
  keepButton_ = new QPushButton("Extend a layout…");
  keepButton_->setObjectName("designKeep");
  keepButton_->setToolTip(
      "A layout whose face markers (with their vertices) stay: the design adds the best ones "
      "to them (design --keep)");
  inputs->addWidget(keepButton_);
  inputs->addStretch(1);
  layout->addLayout(inputs);
  inputs_ = new QLabel;
  inputs_->setObjectName("designInputs");
  inputs_->setWordWrap(true);
  layout->addWidget(inputs_);
  progressBar_ = new QProgressBar;
  progressBar_->setRange(0, 1000);
  status_ = new QLabel;
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addWidget(progressBar_);
  view_ = new VtkView;
  view_->setMinimumSize(480, 400);
  layout->addWidget(view_, 1);
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setObjectName("designCount");
  slider_->setEnabled(false);
  layout->addWidget(slider_);
  error_ = new QLabel(
      "Press Design: the grey points are the candidate sites, the coloured ones "
      "the chosen sites.");
  error_->setObjectName("designError");
  error_->setWordWrap(true);
  layout->addWidget(error_);
  selectors_ = new QLabel;
  selectors_->setWordWrap(true);
  layout->addWidget(selectors_);
  scene_ = std::make_unique<DesignScene>(view_->renderer());
  scene_->show(*a.scans, Layout{}, true);

  connect(run_, &QPushButton::clicked, this, &DesignPanel::startDesign);
  connect(cancel_, &QPushButton::clicked, this, &DesignPanel::cancelDesign);
  connect(save_, &QPushButton::clicked, this, &DesignPanel::askAndSave);
  connect(weightsButton_, &QPushButton::clicked, this, [this] { askForWeights(false); });
  connect(heldOutButton_, &QPushButton::clicked, this, [this] { askForWeights(true); });
  connect(keepButton_, &QPushButton::clicked, this, [this] {
    if (kept_) {  // the button then says "Extend nothing"
      setKeptLayout(QString());
      return;
    }
    const QString path = QFileDialog::getOpenFileName(
        this, "Layout to extend", QSettings().value("design/weightsFolder").toString(),
        "MarkerLab layout (*.layout.json *.json)");
    if (path.isEmpty()) return;
    try {
      setKeptLayout(path);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "Layout to extend", QString::fromStdString(e.what()));
    }
  });
  connect(noise_, &QDoubleSpinBox::valueChanged, this,
          [this] { inputs_->setText(weightsSummary()); });
  connect(builtinButton_, &QPushButton::clicked, this, [this] {
    setPerformanceWeights(QString());
    setHeldOutWeights(QString());
  });
  inputs_->setText(weightsSummary());
  connect(slider_, &QSlider::valueChanged, this, [this](int step) { showStep(step, false); });
  applyState();
  resize(720, 760);
}

DesignPanel::~DesignPanel() {
  if (progress_) progress_->cancel();
  if (thread_.joinable()) thread_.join();
}

void DesignPanel::setOptions(const DesignOptions& options) {
  options_ = options;
  options_.everyCount = true;  // the slider needs every count
  markers_->setValue(options.maxFaceMarkers);
  spacing_->setValue(options.candidates.minSpacingMm);
  noise_->setValue(options.noiseMm);
}

DesignOptions DesignPanel::options() const {
  DesignOptions o = options_;
  o.maxFaceMarkers = markers_->value();
  o.candidates.minSpacingMm = spacing_->value();
  o.noiseMm = noise_->value();
  return o;
}

void DesignPanel::startDesign() {
  if (running()) return;
  const DesignOptions options = this->options();
  const Actor& a = study_->study.actors.at(static_cast<std::size_t>(actor_));
  progress_ = std::make_unique<Progress>([this](const ProgressStep& step) {
    // On the design's thread: only the fraction and the stage cross, as a queued call.
    const QString stage = QString::fromStdString(step.stage);
    const double fraction = step.fraction;
    QMetaObject::invokeMethod(
        this,
        [this, stage, fraction] {
          progressBar_->setValue(static_cast<int>(std::lround(1000 * fraction)));
          progressBar_->setFormat(stage + "  %p%");
        },
        Qt::QueuedConnection);
  });
  progressBar_->setValue(0);
  const Progress* progress = progress_.get();
  DesignInput input;
  input.scans = &*a.scans;
  input.actorLayout = &a.layout;
  input.weights = weights_;
  input.heldOutWeights = heldOutWeights_;
  input.keep = kept_ ? &*kept_ : nullptr;
  thread_ = std::thread([this, input, options, progress] {
    std::optional<LayoutDesign> result;
    QString message;
    try {
      result = designLayout(input, options, progress);
    } catch (const Cancelled&) {
      message = "cancelled";
    } catch (const std::exception& e) {
      message = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(
        this, [this, r = std::move(result), message]() mutable { finish(std::move(r), message); },
        Qt::QueuedConnection);
  });
  applyState();
}

void DesignPanel::cancelDesign() {
  if (progress_) progress_->cancel();
}

void DesignPanel::finish(std::optional<LayoutDesign> result, const QString& message) {
  if (thread_.joinable()) thread_.join();  // it has handed over its result: it ends now
  progress_.reset();
  const bool completed = result.has_value();
  if (completed) {
    design_ = std::move(result);
    scene_->setCandidates(design_->candidates.faceVertices);
    const int steps = static_cast<int>(design_->greedySequence.size());
    {
      const QSignalBlocker block(slider_);
      slider_->setRange(0, std::max(0, steps - 1));
      slider_->setValue(steps - 1);
    }
    QString others;
    for (const SelectorDesign& s : design_->selectors)
      others += QString("%1%2: %3 face markers, weight RMSE %4 in sample, %5 held out%6\n")
                    .arg(s.selector == design_->selector ? "▸ " : "  ")
                    .arg(QString::fromStdString(s.selector))
                    .arg(s.set.vertices.size())
                    .arg(rmse(s.set.mse))
                    .arg(rmse(s.set.mseHeldout))
                    .arg(s.selector == "pfa" ? QString(" (k = %1)").arg(s.k) : QString());
    selectors_->setText(others.trimmed() + "\nThe slider follows greedy's sequence.");
    status_->setText(QString("%1 candidate sites (%2 pairs and midline sites), %3 frames "
                             "chosen on, %4 held out.")
                         .arg(design_->candidateSites)
                         .arg(design_->candidateUnits)
                         .arg(design_->framesChosenOn)
                         .arg(design_->framesHeldOut));
    showStep(steps - 1, true);
  } else {
    status_->setText("The design did not finish (" + message + "); what was shown stays.");
  }
  applyState();
  emit designFinished(completed, message);
}

const DesignedSet* DesignPanel::currentSet() const {
  if (!design_ || design_->greedySequence.empty()) return nullptr;
  const int step =
      std::clamp(slider_->value(), 0, static_cast<int>(design_->greedySequence.size()) - 1);
  return &design_->greedySequence[static_cast<std::size_t>(step)];
}

int DesignPanel::faceMarkerCount() const {
  const DesignedSet* set = currentSet();
  return set ? static_cast<int>(set->vertices.size()) : 0;
}

QString DesignPanel::errorText() const {
  return error_->text();
}

void DesignPanel::showStep(int, bool resetCamera) {
  const DesignedSet* set = currentSet();
  if (!set) return;
  const Actor& a = study_->study.actors.at(static_cast<std::size_t>(actor_));
  scene_->show(*a.scans, currentLayout(), resetCamera);
  error_->setText(QString("%1 face markers: expected weight RMSE %2 in sample, %3 held out")
                      .arg(set->vertices.size())
                      .arg(rmse(set->mse))
                      .arg(rmse(set->mseHeldout)));
  view_->requestRender();
}

Layout DesignPanel::currentLayout() const {
  const DesignedSet* set = currentSet();
  if (!set) return Layout{};
  LayoutDesign step = *design_;
  step.markers = set->markers;
  return toLayout(step);
}

void DesignPanel::saveLayout(const QString& path) const {
  const DesignedSet* set = currentSet();
  if (!set) throw std::runtime_error(path.toStdString() + ": no design to save yet");
  LayoutDesign step = *design_;
  step.markers = set->markers;
  writeFileAtomically(path.toStdString(), designedLayoutJson(step));
}

QString DesignPanel::suggestedFileName() const {
  const Actor& a = study_->study.actors.at(static_cast<std::size_t>(actor_));
  return QString("%1.design%2.layout.json")
      .arg(QString::fromStdString(a.name))
      .arg(faceMarkerCount(), 2, 10, QChar('0'));
}

void DesignPanel::setPerformanceWeights(const QString& path) {
  setWeights(path, weights_, weightsFile_);
}

void DesignPanel::setHeldOutWeights(const QString& path) {
  setWeights(path, heldOutWeights_, heldOutFile_);
}

void DesignPanel::setWeights(const QString& path, std::optional<Eigen::MatrixXd>& weights,
                             QString& file) {
  const Actor& a = study_->study.actors.at(static_cast<std::size_t>(actor_));
  if (path.isEmpty()) {
    weights.reset();
    file.clear();
  } else {
    weights = readWeightsForShapes(path.toStdString(), a.scans->shapeNames);
    file = path;
  }
  inputs_->setText(weightsSummary());
  applyState();
}

void DesignPanel::setKeptLayout(const QString& path) {
  if (running()) throw std::runtime_error("the layout to extend cannot change during a design run");
  if (path.isEmpty()) {
    kept_.reset();
    keptFile_.clear();
  } else {
    kept_ = readLayout(path.toStdString());
    keptFile_ = path;
  }
  keepButton_->setText(kept_ ? "Extend nothing" : "Extend a layout…");
  inputs_->setText(weightsSummary());
}

QString DesignPanel::weightsSummary() const {
  const Actor& a = study_->study.actors.at(static_cast<std::size_t>(actor_));
  const auto source = [](const std::optional<Eigen::MatrixXd>& w, const QString& file) {
    return w ? QString("%1 (%2 frames)").arg(QFileInfo(file).fileName()).arg(w->rows())
             : QString("the built-in mix of every shape");
  };
  const QString heldOut = heldOutWeights_ ? source(heldOutWeights_, heldOutFile_)
                          : weights_      ? QString("the built-in mix of every shape")
                                          : QString("the built-in mix, another draw");
  QString extends;
  if (kept_) {
    int face = 0;
    for (const LayoutMarker& m : kept_->markers) face += m.role == MarkerRole::Face;
    extends = QString(" Extends %1 (%2 face markers kept).")
                  .arg(QFileInfo(keptFile_).fileName())
                  .arg(face);
  }
  return QString("On the scans of %1, noise %2 mm. Chosen on: %3. Judged held out on: %4.%5")
      .arg(QString::fromStdString(a.name))
      .arg(noise_->value())
      .arg(source(weights_, weightsFile_))
      .arg(heldOut)
      .arg(extends);
}

void DesignPanel::askForWeights(bool heldOut) {
  const QString folder = QSettings().value("design/weightsFolder").toString();
  const QString path = QFileDialog::getOpenFileName(
      this, heldOut ? "Weights to judge the layout on, held out" : "Performance to design on",
      folder, "Blendshape weights (*.weights.csv *.csv)");
  if (path.isEmpty()) return;  // cancelled: what was set stays
  try {
    heldOut ? setHeldOutWeights(path) : setPerformanceWeights(path);
    QSettings().setValue("design/weightsFolder", QFileInfo(path).path());
  } catch (const std::exception& e) {
    QMessageBox::warning(this, "Blendshape weights", QString::fromStdString(e.what()));
  }
}

void DesignPanel::askAndSave() {
  const QString folder = QSettings().value("export/folder").toString();
  const QString name =
      folder.isEmpty() ? suggestedFileName() : QDir(folder).filePath(suggestedFileName());
  const QString path = QFileDialog::getSaveFileName(this, "Save the designed layout", name,
                                                    "MarkerLab layout (*.layout.json *.json)");
  if (path.isEmpty()) return;
  try {
    saveLayout(path);
    status_->setText("Saved " + path);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, "Save the designed layout", QString::fromStdString(e.what()));
  }
}

void DesignPanel::applyState() {
  const bool busy = running();
  run_->setEnabled(!busy);
  markers_->setEnabled(!busy);
  weightsButton_->setEnabled(!busy);
  heldOutButton_->setEnabled(!busy);
  builtinButton_->setEnabled(!busy && (weights_ || heldOutWeights_));
  keepButton_->setEnabled(!busy);
  spacing_->setEnabled(!busy);
  noise_->setEnabled(!busy);
  cancel_->setEnabled(busy);
  progressBar_->setVisible(busy);
  slider_->setEnabled(!busy && design_ && design_->greedySequence.size() > 1);
  save_->setEnabled(!busy && currentSet() != nullptr);
}

}  // namespace markerlab::gui
