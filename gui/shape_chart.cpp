#include "shape_chart.h"

#include <QBarCategoryAxis>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QHorizontalBarSeries>
#include <QLegend>
#include <QMouseEvent>
#include <QToolTip>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gui/chart_view.h"
#include "nice_axis.h"

namespace markerlab::gui {

namespace {

// The current set in the chart's blue, the second in grey: the eye compares against it.
const QColor kCurrent(0x00, 0x72, 0xB2);
const QColor kSecond(0x99, 0x99, 0x99);

bool fits(const ShapeBars& b, const QStringList& shapes) {
  return !shapes.isEmpty() && static_cast<qsizetype>(b.rmse.size()) == shapes.size();
}

}  // namespace

ShapeErrorChart::ShapeErrorChart(QWidget* parent) : QWidget(parent) {
  chart_ = new QChart;
  chart_->setAnimationOptions(QChart::NoAnimation);
  chart_->setBackgroundRoundness(0);
  chart_->setMargins(QMargins(4, 4, 4, 4));
  chart_->legend()->setAlignment(Qt::AlignTop);
  series_ = new QHorizontalBarSeries;
  chart_->addSeries(series_);
  shapesAxis_ = new QBarCategoryAxis;
  QFont names = shapesAxis_->labelsFont();
  names.setPointSizeF(std::max(6.0, names.pointSizeF() * 0.85));
  shapesAxis_->setLabelsFont(names);
  shapesAxis_->setTruncateLabels(false);  // a shape's name is what the row is for
  valueAxis_ = new QValueAxis;
  // The weight of a shape is 0..1 (a full expression is 1): its RMSE has no unit. Against the
  // weights with every face marker, which is what "error" means everywhere in the tool.
  valueAxis_->setTitleText(QStringLiteral("Weight RMSE vs. all markers"));
  valueAxis_->setLabelFormat(QStringLiteral("%g"));
  valueAxis_->setTickType(QValueAxis::TicksDynamic);
  valueAxis_->setTickAnchor(0.0);
  chart_->addAxis(shapesAxis_, Qt::AlignLeft);
  chart_->addAxis(valueAxis_, Qt::AlignBottom);
  series_->attachAxis(shapesAxis_);
  series_->attachAxis(valueAxis_);
  view_ = fillWithChartView(this, chart_);
  rebuild();
}

ShapeErrorChart::~ShapeErrorChart() {
  view_->viewport()->removeEventFilter(this);
}

void ShapeErrorChart::setBars(const QStringList& shapes, const ShapeBars& current,
                              const std::optional<ShapeBars>& second) {
  shapes_ = shapes;
  sets_.clear();
  if (fits(current, shapes)) sets_.push_back(current);
  if (second && fits(*second, shapes) && !sets_.empty()) sets_.push_back(*second);
  rebuild();
}

void ShapeErrorChart::clear() {
  shapes_.clear();
  sets_.clear();
  rebuild();
}

int ShapeErrorChart::setCount() const {
  return static_cast<int>(sets_.size());
}

double ShapeErrorChart::value(int set, int shape) const {
  if (set < 0 || set >= setCount() || shape < 0 || shape >= static_cast<int>(shapes_.size()))
    return std::numeric_limits<double>::quiet_NaN();
  return sets_[set].rmse[shape];
}

QString ShapeErrorChart::setLabel(int set) const {
  return set >= 0 && set < setCount() ? sets_[set].label : QString();
}

void ShapeErrorChart::setHighlightedShape(int shape) {
  highlighted_ = shape;
  rebuild();
}

void ShapeErrorChart::rebuild() {
  series_->clear();  // deletes the old bar sets
  order_.clear();
  QStringList categories;
  double largest = 0.0;
  if (!sets_.empty()) {
    order_.resize(shapes_.size());
    std::iota(order_.begin(), order_.end(), 0);
    // Worst of the current set first; a horizontal bar axis runs bottom to top, so the
    // categories go in reversed and the worst ends up on top.
    const std::vector<double>& e = sets_.front().rmse;
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
      const double x = std::isfinite(e[a]) ? e[a] : -1.0, y = std::isfinite(e[b]) ? e[b] : -1.0;
      return x > y;
    });
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
      const QString name = shapes_[*it];
      categories << (*it == highlighted_ ? QStringLiteral("▶ ") + name : name);
    }
    for (std::size_t s = 0; s < sets_.size(); ++s) {
      auto* set = new QBarSet(sets_[s].label);
      set->setColor(s == 0 ? kCurrent : kSecond);
      set->setBorderColor(s == 0 ? kCurrent : kSecond);
      for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
        const double v = sets_[s].rmse[*it];
        set->append(std::isfinite(v) ? v : 0.0);
        if (std::isfinite(v)) largest = std::max(largest, v);
      }
      series_->append(set);
    }
  }
  shapesAxis_->setCategories(categories);
  // No title when there are names: they say what the rows are, and a title would take the
  // width the names need (Qt elides a label that does not fit to "...").
  shapesAxis_->setTitleText(sets_.empty() ? QStringLiteral("no per-expression error") : QString());
  const NiceRange r = niceRangeFromZero(largest);
  valueAxis_->setRange(0.0, r.max);
  valueAxis_->setTickInterval(r.step);
}

int ShapeErrorChart::shapeAt(QPoint viewPosition) const {
  if (order_.empty()) return -1;
  const QPointF inChart = chart_->mapFromScene(view_->mapToScene(viewPosition));
  if (!chart_->plotArea().contains(inChart) &&
      !(inChart.x() < chart_->plotArea().left() && inChart.y() >= chart_->plotArea().top() &&
        inChart.y() <= chart_->plotArea().bottom()))
    return -1;  // the plot or the row's label left of it
  const QPointF value = chart_->mapToValue(inChart, series_);
  const int row = static_cast<int>(std::lround(value.y()));
  const int rows = static_cast<int>(order_.size());
  if (row < 0 || row >= rows) return -1;
  return order_[rows - 1 - row];
}

QPoint ShapeErrorChart::viewPositionOfRow(int shape) const {
  const auto it = std::find(order_.begin(), order_.end(), shape);
  if (it == order_.end()) return {-1, -1};
  const int rows = static_cast<int>(order_.size());
  const double row = rows - 1 - static_cast<int>(it - order_.begin());
  const QPointF inChart =
      chart_->mapToPosition(QPointF((valueAxis_->min() + valueAxis_->max()) / 2, row), series_);
  return view_->mapFromScene(chart_->mapToScene(inChart));
}

bool ShapeErrorChart::eventFilter(QObject* watched, QEvent* event) {
  if (watched != view_->viewport()) return QWidget::eventFilter(watched, event);
  if (event->type() == QEvent::MouseMove) {
    const auto* e = static_cast<QMouseEvent*>(event);
    const int shape = shapeAt(e->position().toPoint());
    if (shape < 0) {
      QToolTip::hideText();
      return false;
    }
    QString text = shapes_[shape];
    for (const ShapeBars& s : sets_)
      text += QStringLiteral("\n%1: %2").arg(s.label, QString::number(s.rmse[shape], 'g', 3));
    text += QStringLiteral("\nclick: its markers on the head, its strongest frame");
    QToolTip::showText(e->globalPosition().toPoint(), text, view_);
  } else if (event->type() == QEvent::MouseButtonRelease) {
    const auto* e = static_cast<QMouseEvent*>(event);
    const int shape = e->button() == Qt::LeftButton ? shapeAt(e->position().toPoint()) : -1;
    if (shape >= 0) {
      setHighlightedShape(shape);
      emit shapeClicked(shape);
    }
  }
  return false;
}

}  // namespace markerlab::gui
