#include "layout_io.h"

#include "atomic_file.h"
#include "core/util/error.h"
#include "file_error.h"
#include "file_kind.h"
#include "json_util.h"

namespace markerlab {

using json_util::Json;

Layout readLayout(const std::filesystem::path& path) {
  refuseOtherKind(path, FileKind::Layout);
  const Json j = json_util::readJsonFile(path);
  json_util::requireFormat(j, path, "markerlab-layout");
  const Json& markers = json_util::field(j, "markers", path, "");
  if (!markers.is_array())
    throw FileError(path, "markers",
                    "expected an array, found " + json_util::describeType(markers));
  Layout layout;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const std::string place = "markers[" + std::to_string(i) + "]";
    const Json& m = markers[i];
    if (!m.is_object()) throw FileError(path, place, "expected an object");
    LayoutMarker marker;
    marker.name = json_util::stringField(m, "name", path, place);
    const std::string role = json_util::stringField(m, "role", path, place);
    if (role == "head")
      marker.role = MarkerRole::Head;
    else if (role == "face")
      marker.role = MarkerRole::Face;
    else
      throw FileError(path, place + " ('" + marker.name + "').role",
                      "expected \"head\" or \"face\", found \"" + role + "\"");
    if (m.contains("mirror") && !m["mirror"].is_null())
      marker.mirror = json_util::stringField(m, "mirror", path, place);
    if (m.contains("vertex") && !m["vertex"].is_null()) {
      const long long v = json_util::integerField(m, "vertex", path, place);
      if (v < 0 || v > 100000000)
        throw FileError(path, place + " ('" + marker.name + "').vertex",
                        "expected a vertex index >= 0, found " + std::to_string(v));
      marker.vertex = static_cast<int>(v);
    }
    layout.markers.push_back(std::move(marker));
  }
  try {
    layout.validate();
  } catch (const InputError& e) {
    throw FileError(path, "", e.what());
  }
  return layout;
}

std::string layoutToJson(const Layout& layout) {
  Json j;
  j["format"] = "markerlab-layout";
  j["version"] = 1;
  j["markers"] = Json::array();
  for (const auto& m : layout.markers) {
    Json o;
    o["name"] = m.name;
    o["role"] = m.role == MarkerRole::Head ? "head" : "face";
    if (!m.mirror.empty()) o["mirror"] = m.mirror;
    if (m.vertex) o["vertex"] = *m.vertex;
    j["markers"].push_back(std::move(o));
  }
  return j.dump(2) + "\n";
}

void writeLayout(const std::filesystem::path& path, const Layout& layout) {
  writeFileAtomically(path, layoutToJson(layout));
}

}  // namespace markerlab
