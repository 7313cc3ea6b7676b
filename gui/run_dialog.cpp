#include "run_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QPushButton>
#include <QSpinBox>
#include <QThread>

namespace markerlab::gui {

RunDialog::RunDialog(const AnalysisParameters& p, QWidget* parent) : QDialog(parent) {
  setWindowTitle("Run analysis");
  auto* form = new QFormLayout(this);
  auto spin = [&](int lo, int hi, int value, const QString& tip) {
    auto* s = new QSpinBox;
    s->setRange(lo, hi);
    s->setValue(value);
    s->setToolTip(tip);
    return s;
  };
  restarts_ = spin(1, 100000, p.pfa.restarts, "k-means runs per k (the poster: 1000)");
  seed_ = spin(0, 1 << 30, static_cast<int>(p.pfa.seed), "the same seed gives the same result");
  kMin_ = spin(1, 10000, p.pfa.kMin, "smallest number of clusters");
  kMax_ = spin(0, 10000, p.pfa.kMax, "largest k; 0 = up to the number of face features");
  kMax_->setSpecialValueText("all features");
  threads_ = spin(0, 256, p.pfa.threads, "worker threads; never changes the result");
  threads_->setSpecialValueText(QString("all cores (%1)").arg(QThread::idealThreadCount()));
  maxGap_ = spin(0, 100000, p.maxGapFrames, "gaps up to this many frames are interpolated for PCA");
  variance_ = new QDoubleSpinBox;
  variance_->setRange(0.5, 1.0);
  variance_->setDecimals(3);
  variance_->setSingleStep(0.005);
  variance_->setValue(p.variance);
  solver_ = new QComboBox;
  solver_->addItems({"bounded", "nonneg", "none"});
  solver_->setCurrentText(QString::fromStdString(toString(p.solver)));
  basis_ = new QComboBox;
  basis_->addItems({"hold", "fixed window"});
  basis_->setCurrentIndex(p.basisWindow.fixed ? 1 : 0);
  window_ = spin(0, 1000, p.basisWindow.fixedHalfWidth, "half width of the fixed window, frames");
  holdTolerance_ = new QDoubleSpinBox;
  holdTolerance_->setRange(0.05, 100.0);
  holdTolerance_->setSuffix(" mm");
  holdTolerance_->setValue(p.basisWindow.holdToleranceMm);
  rule_ = new QComboBox;
  rule_->addItems({"knee", "threshold", "rmse"});
  rule_->setCurrentText(QString::fromStdString(toString(p.bestRule.kind)));
  threshold_ = new QDoubleSpinBox;
  threshold_->setRange(0.0, 1e6);
  threshold_->setDecimals(6);
  threshold_->setValue(p.bestRule.threshold);
  kneeWeight_ = new QDoubleSpinBox;
  kneeWeight_->setRange(0.01, 100.0);
  kneeWeight_->setValue(p.bestRule.errorWeight);
  absolute_ = new QCheckBox("cluster |eigenvector rows|");
  absolute_->setChecked(p.pfa.absoluteRows);
  form->addRow("Restarts per k", restarts_);
  form->addRow("Seed", seed_);
  form->addRow("PCA variance kept", variance_);
  form->addRow("k from", kMin_);
  form->addRow("k up to", kMax_);
  form->addRow("Weights", solver_);
  form->addRow("Basis frames", basis_);
  form->addRow("Fixed window ±", window_);
  form->addRow("Hold tolerance", holdTolerance_);
  form->addRow("Longest gap filled", maxGap_);
  form->addRow("Best set rule", rule_);
  form->addRow("Error threshold", threshold_);
  form->addRow("Knee: error weight", kneeWeight_);
  form->addRow("", absolute_);
  form->addRow("Threads", threads_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel |
                                       QDialogButtonBox::RestoreDefaults);
  buttons->button(QDialogButtonBox::Ok)->setText("Run");
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this, [this] {
    const AnalysisParameters d;
    restarts_->setValue(d.pfa.restarts);
    seed_->setValue(static_cast<int>(d.pfa.seed));
    variance_->setValue(d.variance);
    kMin_->setValue(d.pfa.kMin);
    kMax_->setValue(d.pfa.kMax);
    solver_->setCurrentText("bounded");
    basis_->setCurrentIndex(0);
    holdTolerance_->setValue(d.basisWindow.holdToleranceMm);
    maxGap_->setValue(d.maxGapFrames);
    rule_->setCurrentText("knee");
    absolute_->setChecked(false);
    threads_->setValue(0);
  });
  form->addRow(buttons);
  // A field that the chosen basis or rule does not read is greyed out, not silently ignored.
  auto applicable = [this] {
    const bool fixed = basis_->currentIndex() == 1;
    window_->setEnabled(fixed);
    holdTolerance_->setEnabled(!fixed);
    threshold_->setEnabled(rule_->currentText() == "threshold");
    kneeWeight_->setEnabled(rule_->currentText() == "knee");
  };
  connect(basis_, &QComboBox::currentIndexChanged, this, applicable);
  connect(rule_, &QComboBox::currentIndexChanged, this, applicable);
  applicable();
}

bool RunDialog::fieldEnabled(const QString& label) const {
  const QWidget* fields[] = {window_, holdTolerance_, threshold_, kneeWeight_};
  const char* labels[] = {"Fixed window ±", "Hold tolerance", "Error threshold",
                          "Knee: error weight"};
  for (std::size_t i = 0; i < std::size(fields); ++i)
    if (label == labels[i]) return fields[i]->isEnabled();
  return true;
}

void RunDialog::choose(const QString& basis, const QString& rule) {
  basis_->setCurrentText(basis);
  rule_->setCurrentText(rule);
}

AnalysisParameters RunDialog::parameters() const {
  AnalysisParameters p;
  p.pfa.restarts = restarts_->value();
  p.pfa.seed = static_cast<std::uint64_t>(seed_->value());
  p.pfa.kMin = kMin_->value();
  p.pfa.kMax = kMax_->value();
  p.pfa.threads = threads_->value();
  p.pfa.absoluteRows = absolute_->isChecked();
  p.variance = variance_->value();
  p.solver = parseSolverMode(solver_->currentText().toStdString());
  p.basisWindow.fixed = basis_->currentIndex() == 1;
  p.basisWindow.fixedHalfWidth = window_->value();
  p.basisWindow.holdToleranceMm = holdTolerance_->value();
  p.maxGapFrames = maxGap_->value();
  p.bestRule.kind = parseBestSetRule(rule_->currentText().toStdString());
  p.bestRule.threshold = threshold_->value();
  p.bestRule.errorWeight = kneeWeight_->value();
  return p;
}

}  // namespace markerlab::gui
