#include "core/animation/scans.h"

#include "core/animation/weights.h"

namespace markerlab {

int Scans::shapeIndex(const std::string& name) const {
  for (std::size_t i = 0; i < shapeNames.size(); ++i)
    if (shapeNames[i] == name) return static_cast<int>(i);
  return -1;
}

int WeightTable::shapeIndex(const std::string& name) const {
  for (std::size_t i = 0; i < shapeNames.size(); ++i)
    if (shapeNames[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace markerlab
