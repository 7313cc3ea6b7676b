# Benchmarks (Google Benchmark). Figures are reported as ratios measured in one run; never
# as timed assertions in tests.
add_executable(markerlab_bench bench_core.cpp bench_layout_edit.cpp)
target_link_libraries(markerlab_bench PRIVATE markerlab_core markerlab_io markerlab_test_reference
                      benchmark::benchmark)
target_compile_definitions(markerlab_bench PRIVATE MARKERLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(markerlab_bench PRIVATE ${MARKERLAB_WARNINGS})
