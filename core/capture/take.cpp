#include "core/capture/take.h"

namespace markerlab {

int Take::markerIndex(const std::string& name) const {
  for (std::size_t i = 0; i < markerNames.size(); ++i)
    if (markerNames[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace markerlab
