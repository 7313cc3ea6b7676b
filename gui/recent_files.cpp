#include "gui/recent_files.h"

#include <QFileInfo>
#include <QMenu>
#include <QSettings>
#include <QStringList>
#include <utility>

namespace markerlab::gui {

RecentFiles::RecentFiles(QMenu* menu, std::function<void(const QString&)> open)
    : menu_(menu), open_(std::move(open)) {
  rebuildMenu();
}

void RecentFiles::add(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recent").toStringList();
  recent.removeAll(path);
  recent.prepend(QFileInfo(path).absoluteFilePath());
  while (recent.size() > 8) recent.removeLast();
  settings.setValue("recent", recent);
  rebuildMenu();
}

void RecentFiles::rebuildMenu() {
  menu_->clear();
  const QStringList recent = QSettings().value("recent").toStringList();
  for (const QString& path : recent) menu_->addAction(path, menu_, [this, path] { open_(path); });
  menu_->setEnabled(!recent.isEmpty());
}

}  // namespace markerlab::gui
