# markerlab_io: readers and writers of every file format, on top of core.
add_library(markerlab_io
  atomic_file.cpp text_util.cpp file_kind.cpp take_reader.cpp
  c3d/bytes.cpp c3d/header.cpp c3d/parameters.cpp c3d/point_section.cpp c3d/points.cpp
  c3d_reader.cpp c3d_writer.cpp trc_take.cpp csv_take.cpp take_io.cpp csv_writer.cpp
  json_util.cpp layout_io.cpp study_io.cpp results_io.cpp results_merge.cpp selection_json.cpp evaluation_io.cpp scan_io.cpp openmesh_guard.cpp
  sha256.cpp machine_info.cpp
  weights_csv.cpp design_io.cpp)
target_include_directories(markerlab_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(markerlab_io PUBLIC markerlab_core PRIVATE nlohmann_json::nlohmann_json OpenMeshCore)
target_compile_options(markerlab_io PRIVATE ${MARKERLAB_WARNINGS})
