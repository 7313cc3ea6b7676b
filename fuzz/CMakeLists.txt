# libFuzzer targets (clang only): configure with
#   CXX=clang++ CC=clang cmake -S . -B build-fuzz -G Ninja -DMARKERLAB_FUZZ=ON
# and run `ctest --test-dir build-fuzz -L fuzz`: each target runs MARKERLAB_FUZZ_RUNS inputs,
# starting from the seeds here and in ../shared/data (or $MARKERLAB_DATA).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MARKERLAB_FUZZ=ON needs clang (libFuzzer): set CMAKE_CXX_COMPILER=clang++")
endif()
set(MARKERLAB_FUZZ_RUNS 20000 CACHE STRING "Executions per fuzz target in the fuzz CTest label")

# Coverage for libFuzzer and the sanitizers in the libraries under test; the link options go
# to everything that links them (the CLI and the tests too).
set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
foreach(lib markerlab_core markerlab_io)
  target_compile_options(${lib} PRIVATE ${fuzz_flags})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

if(DEFINED ENV{MARKERLAB_DATA})
  set(fuzz_data "$ENV{MARKERLAB_DATA}")
else()
  set(fuzz_data "${PROJECT_SOURCE_DIR}/../shared/data")
endif()

function(markerlab_fuzz name)
  cmake_parse_arguments(F "" "" "SEEDS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE markerlab_io)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${MARKERLAB_WARNINGS} ${fuzz_flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  # The first folder is the working corpus libFuzzer adds to; the seeds are only read.
  set(corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}")
  file(MAKE_DIRECTORY "${corpus}")
  set(seeds "")
  foreach(s ${F_SEEDS})
    if(IS_DIRECTORY "${s}")
      list(APPEND seeds "${s}")
    endif()
  endforeach()
  add_test(NAME ${name}
           COMMAND ${name} -runs=${MARKERLAB_FUZZ_RUNS} -max_len=65536 -timeout=10
                   -rss_limit_mb=2048 -print_final_stats=1 "${corpus}" ${seeds})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endfunction()

markerlab_fuzz(fuzz_c3d SEEDS "${fuzz_data}/c3d" "${fuzz_data}/facial-sing")
markerlab_fuzz(fuzz_trc SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds/trc")
markerlab_fuzz(fuzz_csv SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds/csv")
markerlab_fuzz(fuzz_json SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds/json")
markerlab_fuzz(fuzz_scan SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds/scan")
markerlab_fuzz(fuzz_weights SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds/weights")
