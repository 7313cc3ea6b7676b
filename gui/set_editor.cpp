#include "gui/set_editor.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

namespace markerlab::gui {

std::vector<int> mirrorPartners(const ActorAnalysis& analysis, const Layout& layout) {
  std::map<std::string, int> byName;
  for (std::size_t i = 0; i < analysis.faceMarkerNames.size(); ++i)
    byName[analysis.faceMarkerNames[i]] = static_cast<int>(i);
  std::vector<int> partners(analysis.faceMarkerNames.size(), -1);
  for (std::size_t i = 0; i < partners.size(); ++i) {
    const std::string& mirror = layout.markers[analysis.faceMarkerLayoutIndex[i]].mirror;
    if (auto it = byName.find(mirror); !mirror.empty() && it != byName.end())
      partners[i] = it->second;
  }
  return partners;
}

Layout layoutOfSet(const ActorAnalysis& analysis, const Layout& layout,
                   const std::vector<int>& faceMarkers) {
  std::vector<char> keep(layout.markers.size(), 0);
  for (int m : faceMarkers) keep[analysis.faceMarkerLayoutIndex[m]] = 1;
  std::map<std::string, bool> kept;
  for (std::size_t m = 0; m < layout.markers.size(); ++m)
    kept[layout.markers[m].name] = keep[m] || layout.markers[m].role == MarkerRole::Head;
  Layout out;
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    if (!kept[layout.markers[m].name]) continue;
    LayoutMarker marker = layout.markers[m];
    if (!marker.mirror.empty() && !kept[marker.mirror]) marker.mirror.clear();
    out.markers.push_back(std::move(marker));
  }
  return out;
}

namespace {

std::vector<int> sortedUnique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

SetEditor::SetEditor(std::vector<int> partners, std::vector<int> start)
    : partners_(std::move(partners)), set_(sortedUnique(std::move(start))) {}

bool SetEditor::contains(int faceMarker) const {
  return std::binary_search(set_.begin(), set_.end(), faceMarker);
}

void SetEditor::toggle(int faceMarker) {
  if (faceMarker < 0 || faceMarker >= static_cast<int>(partners_.size())) return;
  std::vector<int> markers{faceMarker};
  if (pairsLocked_ && partners_[faceMarker] >= 0) markers.push_back(partners_[faceMarker]);
  const bool in = contains(faceMarker);
  undo_.push_back(set_);
  redo_.clear();
  std::vector<int> next;
  if (in) {
    std::remove_copy_if(set_.begin(), set_.end(), std::back_inserter(next), [&](int m) {
      return std::find(markers.begin(), markers.end(), m) != markers.end();
    });
  } else {
    next = set_;
    next.insert(next.end(), markers.begin(), markers.end());
  }
  set_ = sortedUnique(std::move(next));
}

namespace {

// One step of the history: the current set goes to `to`, the last of `from` comes back.
bool step(std::vector<std::vector<int>>& from, std::vector<std::vector<int>>& to,
          std::vector<int>& set) {
  if (from.empty()) return false;
  to.push_back(std::move(set));
  set = std::move(from.back());
  from.pop_back();
  return true;
}

}  // namespace

bool SetEditor::undo() {
  return step(undo_, redo_, set_);
}

bool SetEditor::redo() {
  return step(redo_, undo_, set_);
}

void SetEditor::reset(std::vector<int> start) {
  set_ = sortedUnique(std::move(start));
  undo_.clear();
  redo_.clear();
}

}  // namespace markerlab::gui
