# GUI tests: run under xvfb-run (a real X server with Mesa llvmpipe), or skip without $DISPLAY.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(markerlab_gui_tests gui_test_main.cpp test_main_window.cpp test_window_state.cpp
  test_set_editor.cpp test_layout_editor.cpp test_curve_chart.cpp test_shape_chart.cpp
  test_baselines.cpp test_design_panel.cpp)
target_link_libraries(markerlab_gui_tests PRIVATE markerlab_gui Qt6::Test GTest::gtest)
target_compile_options(markerlab_gui_tests PRIVATE ${MARKERLAB_WARNINGS})
target_compile_definitions(markerlab_gui_tests PRIVATE MARKERLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MARKERLAB_BASELINE_DIR="${PROJECT_SOURCE_DIR}/tests/gui/baselines"
  MARKERLAB_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/images")
target_include_directories(markerlab_gui_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
vtk_module_autoinit(TARGETS markerlab_gui_tests MODULES ${VTK_LIBRARIES})
gtest_discover_tests(markerlab_gui_tests PROPERTIES LABELS gui DISCOVERY_TIMEOUT 60
  ENVIRONMENT "MARKERLAB_NO_DIALOGS=1")
