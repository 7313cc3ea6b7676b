#pragma once
// A face-marker set edited by hand (issue 12, item 1; its view is gui/layout_edit_panel):
// markers taken in or out one at a time, a mirror pair together unless the pairs are unlocked,
// with undo and redo; and any set as a layout file. Plain data, no Qt.
#include <vector>

#include "core/capture/layout.h"
#include "core/study/analysis.h"

namespace markerlab::gui {

// Per face marker of the analysis (its face-marker order): the face-marker index of its mirror
// partner in `layout`, or -1 on the midline.
std::vector<int> mirrorPartners(const ActorAnalysis& analysis, const Layout& layout);

// A set as a layout for the next capture session: its face markers and every head marker, in
// the actor's layout order. A marker whose partner was left out is on its own: it names no
// mirror, so the layout reads back (formats.md: both entries of a pair name each other).
Layout layoutOfSet(const ActorAnalysis& analysis, const Layout& layout,
                   const std::vector<int>& faceMarkers);

class SetEditor {
 public:
  SetEditor(std::vector<int> partners, std::vector<int> start);

  // Takes the marker in, or out if it is in; its partner too while the pairs are locked.
  void toggle(int faceMarker);
  void setPairsLocked(bool locked) { pairsLocked_ = locked; }
  bool pairsLocked() const { return pairsLocked_; }
  const std::vector<int>& set() const { return set_; }  // ascending face-marker indices
  bool contains(int faceMarker) const;

  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  bool undo();
  bool redo();
  // Starts again from another set (a selector's, a loaded layout's); the history goes.
  void reset(std::vector<int> start);

 private:
  std::vector<int> partners_;
  std::vector<int> set_;
  std::vector<std::vector<int>> undo_, redo_;
  bool pairsLocked_ = true;
};

}  // namespace markerlab::gui
