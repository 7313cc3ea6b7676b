# markerlab_demo: the built-in synthetic study (`markerlab-cli demo`, File > Open demo, tests).
# Not part of the pipeline: it makes a study that core then analyses.
add_library(markerlab_demo
  demo_study.cpp head_mesh.cpp blendshapes.cpp demo_layout.cpp head_motion.cpp performance.cpp
  capture.cpp)
target_include_directories(markerlab_demo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(markerlab_demo PUBLIC markerlab_core)
target_compile_options(markerlab_demo PRIVATE ${MARKERLAB_WARNINGS})
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(markerlab_demo PRIVATE -ffp-contract=off)
endif()
