add_executable(markerlab-cli main.cpp commands.cpp take_commands.cpp)
target_link_libraries(markerlab-cli PRIVATE markerlab_io)
target_compile_options(markerlab-cli PRIVATE ${MARKERLAB_WARNINGS})
target_compile_definitions(markerlab-cli PRIVATE MARKERLAB_VERSION="${PROJECT_VERSION}")
