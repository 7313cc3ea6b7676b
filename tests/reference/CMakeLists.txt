# Straightforward implementations the tests and benchmarks check the product against. Not part
# of any product target: they share no code with what they check.
add_library(markerlab_test_reference STATIC kmeans_reference.cpp box_qp_reference.cpp)
target_link_libraries(markerlab_test_reference PUBLIC markerlab_core)
target_compile_options(markerlab_test_reference PRIVATE ${MARKERLAB_WARNINGS})
# The same rounding as the kernels they are compared with, bit for bit: no fused multiply-add.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(markerlab_test_reference PRIVATE -ffp-contract=off)
endif()
