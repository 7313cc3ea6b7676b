#pragma once
// Runs markerlab-cli as a script would and keeps its exit status and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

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

}  // namespace markerlab::test
