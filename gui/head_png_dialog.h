#pragma once
// File › Export › Head as PNG asks for the image's size and whether the scalar bar shows;
// the answer is the default of the next export, across sessions.
#include <QDialog>

class QCheckBox;
class QSpinBox;

namespace markerlab::gui {

class HeadPngDialog : public QDialog {
  Q_OBJECT
 public:
  explicit HeadPngDialog(QWidget* parent = nullptr);

  int widthPx() const;
  int heightPx() const;
  bool scalarBar() const;
  // Keeps the choice (QSettings) for the next export.
  void remember() const;

 private:
  QSpinBox* width_;
  QSpinBox* height_;
  QCheckBox* scalarBar_;
};

}  // namespace markerlab::gui
