#pragma once
// A face-marker set edited by hand (issue 12, item 1; the model, not yet its view): markers
// taken in or out one at a time, a mirror pair together unless the pairs are unlocked, with
// undo and redo. Plain data, no Qt: the window shows it and asks core (SetErrorEvaluator)
// for its error.
#include <vector>

#include "core/capture/layout.h"
#include "core/study/analysis.h"

namespace markerlab::gui {

// Per face marker of the analysis (its face-marker order): the face-marker index of its mirror
// partner in `layout`, or -1 on the midline.
std::vector<int> mirrorPartners(const ActorAnalysis& analysis, const Layout& layout);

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
