#pragma once
// Per-expression error of the current set: for every blendshape of the basis, the RMSE of its
// weight solved with the set against the weight solved with every face marker (shape_rmse,
// docs/algorithm.md section 7), as horizontal bars, worst shape on top. A second set (e.g.
// PFA's of the same size) can stand beside it. The complete set is the reference, so its own
// bars would all be 0: it is never drawn. Click a shape's row to ask for its markers and frame.
#include <QString>
#include <QStringList>
#include <QWidget>
#include <optional>
#include <vector>

class QBarCategoryAxis;
class QBarSet;
class QChart;
class QChartView;
class QHorizontalBarSeries;
class QValueAxis;

namespace markerlab::gui {

// One set's bars: its name in the legend ("greedy, 24 markers") and per basis shape its RMSE.
struct ShapeBars {
  QString label;
  std::vector<double> rmse;
};

class ShapeErrorChart : public QWidget {
  Q_OBJECT
 public:
  explicit ShapeErrorChart(QWidget* parent = nullptr);
  ~ShapeErrorChart() override;

  // The basis' shape names and the sets to show (rmse in that order); bars of a set whose
  // size does not match the names are not drawn. No names: "no per-expression error" shown.
  void setBars(const QStringList& shapes, const ShapeBars& current,
               const std::optional<ShapeBars>& second = std::nullopt);
  void clear();

  // Rows top to bottom as basis shape indices (the worst shape of the current set first).
  const std::vector<int>& rowOrder() const { return order_; }
  int setCount() const;                   // bar sets drawn
  double value(int set, int shape) const;  // NaN when not drawn
  QString setLabel(int set) const;
  // The basis shape under a position of the view's viewport, or -1.
  int shapeAt(QPoint viewPosition) const;
  // Where a shape's row is in the view's viewport (its centre at the value axis' middle).
  QPoint viewPositionOfRow(int shape) const;
  // Marks a shape's row as the one pointed at (bold label); -1 for none.
  void setHighlightedShape(int shape);
  int highlightedShape() const { return highlighted_; }

  QChart* chart() const { return chart_; }
  QChartView* view() const { return view_; }

 signals:
  void shapeClicked(int shape);  // basis index

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild();
  QChart* chart_ = nullptr;
  QChartView* view_ = nullptr;
  QHorizontalBarSeries* series_ = nullptr;
  QBarCategoryAxis* shapesAxis_ = nullptr;
  QValueAxis* valueAxis_ = nullptr;
  QStringList shapes_;
  std::vector<ShapeBars> sets_;
  std::vector<int> order_;
  int highlighted_ = -1;
};

}  // namespace markerlab::gui
