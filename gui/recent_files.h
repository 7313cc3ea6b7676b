#pragma once
// File › Open recent: the last eight studies and results opened, newest first, kept in
// QSettings ("recent") across sessions.
#include <QString>
#include <functional>

class QMenu;

namespace markerlab::gui {

class RecentFiles {
 public:
  // Fills `menu` now and after every add(); choosing an entry calls open(path).
  RecentFiles(QMenu* menu, std::function<void(const QString&)> open);

  void add(const QString& path);

 private:
  void rebuildMenu();

  QMenu* menu_;
  std::function<void(const QString&)> open_;
};

}  // namespace markerlab::gui
