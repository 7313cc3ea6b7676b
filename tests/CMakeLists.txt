find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per library so that the sanitizer job can run core and io alone.
function(markerlab_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${MARKERLAB_WARNINGS})
  target_compile_definitions(${name} PRIVATE MARKERLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

markerlab_test(markerlab_core_tests LIBS markerlab_core LABELS core SOURCES
  core/test_layout.cpp core/test_demo_study.cpp)
markerlab_test(markerlab_io_tests LIBS markerlab_io LABELS io SOURCES
  io/test_atomic_file.cpp io/test_c3d.cpp io/test_csv_take.cpp io/test_scan_io.cpp
  io/test_weights_csv.cpp)
