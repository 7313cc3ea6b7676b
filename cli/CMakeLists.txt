# markerlab-cli links no Qt and no VTK: a headless run (a cluster node) maps none of them.
add_executable(markerlab-cli main.cpp arguments.cpp commands.cpp merge_command.cpp
  take_commands.cpp figures_process.cpp design_command.cpp scale_bench.cpp)
target_link_libraries(markerlab-cli PRIVATE markerlab_io markerlab_demo)
target_compile_options(markerlab-cli PRIVATE ${MARKERLAB_WARNINGS})
target_compile_definitions(markerlab-cli PRIVATE MARKERLAB_VERSION="${PROJECT_VERSION}")
if(MARKERLAB_BUILD_GUI)
  # --figures runs markerlab-figures, built beside markerlab-cli; the CLI itself knows only the
  # figures' file names (to refuse overwriting them before a run) from the Qt-free part.
  target_link_libraries(markerlab-cli PRIVATE markerlab_figure_files)
  target_compile_definitions(markerlab-cli PRIVATE MARKERLAB_HAVE_FIGURES=1)
  add_executable(markerlab-figures figures_main.cpp)
  target_link_libraries(markerlab-figures PRIVATE markerlab_gui)
  target_compile_options(markerlab-figures PRIVATE ${MARKERLAB_WARNINGS})
  target_compile_definitions(markerlab-figures PRIVATE MARKERLAB_VERSION="${PROJECT_VERSION}")
  vtk_module_autoinit(TARGETS markerlab-figures MODULES ${VTK_LIBRARIES})
endif()
