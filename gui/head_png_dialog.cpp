#include "gui/head_png_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QSettings>
#include <QSpinBox>

namespace markerlab::gui {

HeadPngDialog::HeadPngDialog(QWidget* parent)
    : QDialog(parent),
      width_(new QSpinBox),
      height_(new QSpinBox),
      scalarBar_(new QCheckBox("with the scalar bar")) {
  setWindowTitle("Head as PNG");
  QSettings settings;
  auto* form = new QFormLayout(this);
  for (QSpinBox* box : {width_, height_}) {
    box->setRange(64, 8192);
    box->setSuffix(" px");
  }
  width_->setValue(settings.value("export/headWidth", 2400).toInt());
  height_->setValue(settings.value("export/headHeight", 1800).toInt());
  scalarBar_->setChecked(settings.value("export/headScalarBar", true).toBool());
  form->addRow("Width", width_);
  form->addRow("Height", height_);
  form->addRow(scalarBar_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
}

int HeadPngDialog::widthPx() const {
  return width_->value();
}

int HeadPngDialog::heightPx() const {
  return height_->value();
}

bool HeadPngDialog::scalarBar() const {
  return scalarBar_->isChecked();
}

void HeadPngDialog::remember() const {
  QSettings settings;
  settings.setValue("export/headWidth", widthPx());
  settings.setValue("export/headHeight", heightPx());
  settings.setValue("export/headScalarBar", scalarBar());
}

}  // namespace markerlab::gui
