#pragma once
// Runs markerlab-cli as a script would and keeps its exit status and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

namespace markerlab::test {

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

// `prefix` goes before the program, e.g. "env -u DISPLAY".
inline CliRun runCli(const std::string& arguments, const std::string& prefix = "") {
  CliRun r;
  const std::string command =
      (prefix.empty() ? "" : prefix + " ") + std::string(MARKERLAB_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

// A file's bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian).
inline std::pair<int, int> pngSize(const std::filesystem::path& p) {
  const std::string b = slurp(p);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return {-1, -1};
  auto be = [&](int at) {
    return (static_cast<unsigned char>(b[at]) << 24) |
           (static_cast<unsigned char>(b[at + 1]) << 16) |
           (static_cast<unsigned char>(b[at + 2]) << 8) | static_cast<unsigned char>(b[at + 3]);
  };
  return {be(16), be(20)};
}

// --figures draws with OpenGL: an X display (xvfb-run) is needed.
inline bool haveDisplay() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

}  // namespace markerlab::test
