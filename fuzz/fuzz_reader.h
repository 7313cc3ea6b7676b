#pragma once
// The shape of every MarkerLab fuzz target: the readers take paths, so each input is written
// to a private temporary file and read from there. A FileError/InputError is the expected
// answer to a bad file; any other exception escaping a reader is a bug, and aborts so that
// libFuzzer records the input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/util/error.h"

namespace markerlab::fuzz {

template <typename Read>
int readFromBytes(const std::uint8_t* data, std::size_t size, const char* extension, Read read) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("markerlab_fuzz_" + std::to_string(::getpid()) + extension);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    read(path);
  } catch (const InputError&) {
    // the expected answer to a damaged file
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reader threw a non-InputError exception: %s\n", e.what());
    std::abort();
  }
  std::error_code ignored;
  std::filesystem::remove(path, ignored);  // leave nothing in the temporary folder
  return 0;
}

}  // namespace markerlab::fuzz
