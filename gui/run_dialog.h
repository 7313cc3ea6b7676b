#pragma once
// Analysis > Run: the engine's parameters, with the poster's defaults.
#include <QDialog>

#include "core/study/analysis.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QSpinBox;

namespace markerlab::gui {

class RunDialog : public QDialog {
  Q_OBJECT
 public:
  explicit RunDialog(const AnalysisParameters& initial, QWidget* parent = nullptr);
  AnalysisParameters parameters() const;
  // For tests: whether the field of that form label can be edited, and choosing the basis
  // ("hold", "fixed window") and the best-set rule ("knee", "threshold", "rmse").
  bool fieldEnabled(const QString& label) const;
  void choose(const QString& basis, const QString& rule);

 private:
  QSpinBox *restarts_, *seed_, *kMin_, *kMax_, *threads_, *maxGap_, *window_;
  QDoubleSpinBox *variance_, *holdTolerance_, *threshold_, *kneeWeight_;
  QComboBox *solver_, *rule_, *basis_;
  QCheckBox* absolute_;
};

}  // namespace markerlab::gui
