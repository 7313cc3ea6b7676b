# markerlab_core: the science on plain data. Eigen and the standard library only.
add_library(markerlab_core
  take.cpp layout.cpp layout_from_take.cpp scans.cpp study.cpp random.cpp parallel.cpp
  demo_study.cpp marker_data.cpp stabilizer.cpp basis.cpp weight_solver.cpp pca.cpp
  simd.cpp kmeans.cpp pfa.cpp evaluation.cpp analysis.cpp head_model.cpp)
target_include_directories(markerlab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(markerlab_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(markerlab_core PRIVATE ${MARKERLAB_WARNINGS})
# The SIMD kernels must give the same bits on every path (simd.h): a multiply and an add are
# never fused into an FMA, even inside functions compiled for a CPU that has one.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(markerlab_core PRIVATE -ffp-contract=off)
endif()
