// Tools > Design layout…: the design panel (design_panel.h) for an actor with scans.
#include <QMessageBox>

#include "gui/analysis_job.h"
#include "gui/design_panel.h"
#include "gui/main_window.h"

namespace markerlab::gui {

DesignPanel* MainWindow::openDesignPanel() {
  if (!loaded_) return nullptr;
  const std::vector<Actor>& actors = loaded_->study.actors;
  int actor = actorIndex(currentActor());
  if (actor < 0 || !actors[static_cast<std::size_t>(actor)].scans) {
    actor = -1;
    for (std::size_t a = 0; a < actors.size() && actor < 0; ++a)
      if (actors[a].scans && !actors[a].scans->shapes.empty()) actor = static_cast<int>(a);
  }
  if (actor < 0) {
    showError("Design layout",
              "No actor of this study has scans: a layout is designed on the "
              "actor's neutral scan and its blendshapes.");
    return nullptr;
  }
  auto* panel = new DesignPanel(loaded_, actor, this);
  panel->setAttribute(Qt::WA_DeleteOnClose);
  panel->show();
  log("design mode for actor " +
      QString::fromStdString(actors[static_cast<std::size_t>(actor)].name));
  return panel;
}

}  // namespace markerlab::gui
