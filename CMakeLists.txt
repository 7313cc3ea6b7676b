cmake_minimum_required(VERSION 3.25)
# C is enabled too: VTK's exported targets (used by the GUI) need it at generate time.
project(MarkerLab VERSION 0.1.0 DESCRIPTION "Marker selection for facial motion capture" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MARKERLAB_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(MARKERLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(MARKERLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MARKERLAB_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(MARKERLAB_BUILD_GUI "Build the Qt 6 + VTK desktop front end" ON)

set(MARKERLAB_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wconversion -Wsign-conversion -Wno-sign-conversion
    -Wno-conversion)
if(MARKERLAB_WERROR)
  list(APPEND MARKERLAB_WARNINGS -Werror)
endif()
if(MARKERLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

message(STATUS "MarkerLab ${PROJECT_VERSION}: WERROR=${MARKERLAB_WERROR} SANITIZE=${MARKERLAB_SANITIZE} "
               "TESTS=${MARKERLAB_BUILD_TESTS} BENCH=${MARKERLAB_BUILD_BENCH} GUI=${MARKERLAB_BUILD_GUI}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(demo)
add_subdirectory(io)
if(MARKERLAB_BUILD_GUI)
  # Debian's VTK Qt module is built for Qt 5: VTK is embedded in Qt 6 by our own adapter
  # (gui/vtk_view), so only VTK's rendering modules are asked for.
  find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGLWidgets Charts Svg Test)
  find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore FiltersSources
               RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
               InteractionStyle IOImage)
  add_subdirectory(gui)
endif()
# After the GUI: with it, markerlab-cli links its figures (analyze --figures).
add_subdirectory(cli)

# The reference implementations of the tests, also the baselines of the benchmarks.
if(MARKERLAB_BUILD_TESTS OR MARKERLAB_BUILD_BENCH)
  add_subdirectory(tests/reference)
endif()
if(MARKERLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(MARKERLAB_BUILD_GUI)
    add_subdirectory(tests/gui)
  endif()
endif()
if(MARKERLAB_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

option(MARKERLAB_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; CTest label fuzz)" OFF)
if(MARKERLAB_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
