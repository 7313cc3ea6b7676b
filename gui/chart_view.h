#pragma once
// The view a chart widget shows its QChart in: antialiased, filling the widget without
// margins, the mouse tracked over its viewport and reported to the widget's eventFilter (the
// widget picks points and bars itself). The view owns the chart.
class QChart;
class QChartView;
class QWidget;

namespace markerlab::gui {

QChartView* fillWithChartView(QWidget* owner, QChart* chart);

}  // namespace markerlab::gui
