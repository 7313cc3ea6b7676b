#include "core/capture/layout.h"

#include <map>

#include "core/util/error.h"

namespace markerlab {

void Layout::validate() const {
  if (markers.empty()) throw InputError("the layout has no markers");
  std::map<std::string, int> byName;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const auto& m = markers[i];
    if (m.name.empty()) throw InputError("marker " + std::to_string(i) + " has an empty name");
    if (!byName.emplace(m.name, static_cast<int>(i)).second)
      throw InputError("marker name '" + m.name + "' appears twice");
    if (m.vertex && *m.vertex < 0)
      throw InputError("marker '" + m.name + "' has a negative vertex index " +
                       std::to_string(*m.vertex));
  }
  for (const auto& m : markers) {
    if (m.mirror.empty()) continue;
    if (m.mirror == m.name) throw InputError("marker '" + m.name + "' names itself as mirror");
    auto it = byName.find(m.mirror);
    if (it == byName.end())
      throw InputError("marker '" + m.name + "' names mirror '" + m.mirror +
                       "', which is not in the layout");
    const auto& partner = markers[it->second];
    if (partner.mirror != m.name)
      throw InputError(
          "mirror pair is not reciprocal: '" + m.name + "' names '" + m.mirror + "', but '" +
          m.mirror + "' names " +
          (partner.mirror.empty() ? std::string("no mirror") : "'" + partner.mirror + "'"));
    if (partner.role != m.role)
      throw InputError("mirror pair '" + m.name + "'/'" + m.mirror +
                       "' mixes a head and a face marker");
  }
  if (faceMarkers().empty()) throw InputError("the layout has no face markers");
}

int Layout::indexOf(const std::string& name) const {
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == name) return static_cast<int>(i);
  return -1;
}

static std::vector<int> markersWithRole(const Layout& layout, MarkerRole role) {
  std::vector<int> out;
  for (std::size_t i = 0; i < layout.markers.size(); ++i)
    if (layout.markers[i].role == role) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> Layout::headMarkers() const {
  return markersWithRole(*this, MarkerRole::Head);
}
std::vector<int> Layout::faceMarkers() const {
  return markersWithRole(*this, MarkerRole::Face);
}

std::vector<MarkerGroup> Layout::faceGroups() const {
  std::vector<MarkerGroup> groups;
  std::vector<bool> taken(markers.size(), false);
  for (int i : faceMarkers()) {
    if (taken[i]) continue;
    MarkerGroup g;
    g.markers.push_back(i);
    taken[i] = true;
    if (!markers[i].mirror.empty()) {
      int j = indexOf(markers[i].mirror);
      if (j >= 0 && !taken[j]) {
        g.markers.push_back(j);
        taken[j] = true;
      }
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

}  // namespace markerlab
