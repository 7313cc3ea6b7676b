#pragma once
// A marker layout: which markers an actor wears, which are rigid (head) and which are the
// candidates for selection (face), and which face markers mirror each other.
#include <optional>
#include <string>
#include <vector>

namespace markerlab {

enum class MarkerRole { Head, Face };

struct LayoutMarker {
  std::string name;
  MarkerRole role = MarkerRole::Face;
  std::string mirror;         // empty: on the midline, selected alone
  std::optional<int> vertex;  // index into the neutral scan, when known
};

// A unit of selection: a left/right pair (two markers) or one midline marker. The poster
// enforces symmetric selections, so PFA selects groups, not single markers.
struct MarkerGroup {
  std::vector<int> markers;  // indices into Layout::markers, ascending
};

struct Layout {
  std::vector<LayoutMarker> markers;

  // Throws InputError naming the culprit: duplicate names, a mirror that names an unknown
  // marker, a mirror that is not reciprocal, a pair across roles, a marker mirroring itself.
  void validate() const;

  int indexOf(const std::string& name) const;  // -1 when absent
  std::vector<int> headMarkers() const;        // layout indices, in layout order
  std::vector<int> faceMarkers() const;        // layout indices, in layout order
  // The face markers grouped into pairs and midline markers, ordered by their first member.
  std::vector<MarkerGroup> faceGroups() const;
};

}  // namespace markerlab
