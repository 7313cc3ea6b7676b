#include "gui/current_selection.h"

#include <QFileInfo>

#include "gui/curve_model.h"

namespace markerlab::gui {

bool CurrentSelection::assign(const QString& study, const QString& actor, int k,
                              const QString& selector, int count) {
  if (study == study_ && actor == actor_ && k == k_ && selector == selector_ && count == count_)
    return false;
  const bool actorChanged = study != study_ || actor != actor_;
  study_ = study;
  actor_ = actor;
  k_ = k;
  selector_ = selector;
  count_ = count;
  emit changed(actorChanged);
  return true;
}

QString CurrentSelection::windowTitle() const {
  if (study_.isEmpty()) return "MarkerLab";
  QString title = study_;
  if (!actor_.isEmpty()) title += " — " + actor_;
  if (k_ >= 0) title += QString(", k = %1").arg(k_);
  if (!selector_.isEmpty())
    title += QString(", %1: %2 markers").arg(SelectorCurve{selector_, {}}.label()).arg(count_);
  return title + "[*] — MarkerLab";
}

QString CurrentSelection::studyName(const QString& source) {
  if (source.isEmpty()) return {};
  if (source.startsWith("built-in")) return "demo study";
  return QFileInfo(source).fileName();
}

}  // namespace markerlab::gui
