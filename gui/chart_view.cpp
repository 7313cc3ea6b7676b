#include "gui/chart_view.h"

#include <QChartView>
#include <QVBoxLayout>

namespace markerlab::gui {

QChartView* fillWithChartView(QWidget* owner, QChart* chart) {
  auto* view = new QChartView(chart, owner);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMouseTracking(true);
  view->viewport()->setMouseTracking(true);
  view->viewport()->installEventFilter(owner);
  auto* layout = new QVBoxLayout(owner);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view);
  return view;
}

}  // namespace markerlab::gui
