# markerlab_core: the science on plain data. Eigen and the standard library only.
# One folder per step of docs/algorithm.md (docs/architecture.md).
add_library(markerlab_core
  util/random.cpp util/parallel.cpp util/simd.cpp util/point_grid.cpp
  capture/take.cpp capture/layout.cpp capture/marker_data.cpp capture/stabilizer.cpp
  capture/layout_from_take.cpp capture/mirror_plane.cpp
  animation/scans.cpp animation/basis.cpp animation/weight_solver.cpp animation/head_model.cpp
  animation/take_weights.cpp animation/shape_focus.cpp
  animation/detail/solver_kernels.cpp animation/detail/cholesky_rows.cpp
  animation/detail/factor_cache.cpp animation/detail/box_qp.cpp
  selection/pca.cpp selection/kmeans.cpp selection/pfa.cpp selection/greedy.cpp
  selection/random_layouts.cpp
  selection/detail/kmeans_kernels.cpp selection/detail/kmeans_float_bound.cpp
  evaluation/evaluation.cpp evaluation/set_error.cpp evaluation/unconstrained_screen.cpp
  study/study.cpp study/analysis.cpp study/selector_runs.cpp study/layout_score.cpp
  study/consensus.cpp study/pca_input.cpp
  design/surface.cpp design/face_frame.cpp design/candidates.cpp
  design/simulated_capture.cpp design/simulated_judge.cpp design/layout_choice.cpp
  design/landmarks.cpp design/pfa_choice.cpp design/layout_design.cpp)
target_include_directories(markerlab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(markerlab_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(markerlab_core PRIVATE ${MARKERLAB_WARNINGS})
# The SIMD kernels must give the same bits on every path (util/simd.h): a multiply and an add
# are never fused into an FMA, even inside functions compiled for a CPU that has one.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(markerlab_core PRIVATE -ffp-contract=off)
endif()
