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

markerlab_test(markerlab_core_tests LIBS markerlab_core markerlab_demo markerlab_test_reference LABELS core SOURCES
  core/test_layout.cpp core/test_demo_study.cpp core/test_stabilizer.cpp
  core/test_weight_solver.cpp core/test_pfa.cpp core/test_evaluation.cpp core/test_kmeans_fast.cpp
  core/test_solver_fast.cpp core/test_marker_data.cpp core/test_greedy.cpp
  core/test_consensus.cpp core/test_unconstrained_screen.cpp core/test_design.cpp
  core/test_shape_focus.cpp core/test_set_error.cpp core/test_pca_input.cpp
  core/test_actor_handed_over.cpp)
markerlab_test(markerlab_io_tests LIBS markerlab_io markerlab_demo LABELS io SOURCES
  io/test_atomic_file.cpp io/test_c3d.cpp io/test_csv_take.cpp io/test_scan_io.cpp
  io/test_weights_csv.cpp io/test_study_io.cpp io/test_take_formats.cpp
  io/test_layout_from_take.cpp io/test_layout_faults.cpp io/test_results_io.cpp
  io/test_file_kind.cpp io/test_csv_writer.cpp io/test_sha256.cpp io/test_line_reader.cpp)

# The pipeline on the shared real and virtual data (skips without it).
markerlab_test(markerlab_analysis_tests LIBS markerlab_io markerlab_test_reference LABELS analysis SOURCES
  analysis/test_facial_sing.cpp analysis/test_virtual_actors.cpp analysis/test_selectors.cpp
  analysis/test_design_ict.cpp)

# The command line: exit status and messages.
markerlab_test(markerlab_cli_tests LIBS markerlab_io markerlab_demo nlohmann_json::nlohmann_json LABELS cli
  SOURCES cli/test_cli.cpp cli/test_take_commands.cpp cli/test_cluster.cpp
  cli/test_design_command.cpp)
add_dependencies(markerlab_cli_tests markerlab-cli)
target_compile_definitions(markerlab_cli_tests PRIVATE MARKERLAB_CLI="$<TARGET_FILE:markerlab-cli>"
                           MARKERLAB_CLI_HAS_GUI=$<BOOL:${MARKERLAB_BUILD_GUI}>)
if(MARKERLAB_BUILD_GUI)
  # --figures runs markerlab-figures beside markerlab-cli.
  add_dependencies(markerlab_cli_tests markerlab-figures)
  target_compile_definitions(markerlab_cli_tests PRIVATE
                             MARKERLAB_FIGURES="$<TARGET_FILE:markerlab-figures>")
endif()
