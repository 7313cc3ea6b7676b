#include "figures_process.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "arguments.h"
#include "core/util/error.h"
#include "io/file_error.h"
#ifdef MARKERLAB_HAVE_FIGURES
#include "gui/figure_files.h"
#endif

extern char** environ;

namespace markerlab::cli {

namespace fs = std::filesystem;

namespace {

// Beside this program, as both are built (build/cli/) and installed.
fs::path figuresProgram() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::path() : self.parent_path()) / "markerlab-figures";
}

}  // namespace

void requireFigures() {
#ifdef MARKERLAB_HAVE_FIGURES
  if (const std::string why = gui::figuresUnavailableReason(); !why.empty())
    throw InputError("--figures: " + why);
  const fs::path program = figuresProgram();
  std::error_code ec;
  if (!fs::exists(program, ec))
    throw InputError("--figures: the figures are drawn by " + program.string() +
                     ", which does not exist (install it beside markerlab-cli)");
#else
  usageError("--figures needs markerlab-cli built with the GUI (MARKERLAB_BUILD_GUI=ON)");
#endif
}

void refuseExistingFigures(const std::vector<std::string>& actors, const fs::path& folder) {
#ifdef MARKERLAB_HAVE_FIGURES
  for (const fs::path& p : gui::figureFiles(actors, folder))
    if (fs::exists(p))
      throw FileError(p, "", "exists already; choose another folder or pass --force");
#else
  (void)actors;
  (void)folder;
#endif
}

void refuseExistingDesignFigures(const fs::path& png) {
#ifdef MARKERLAB_HAVE_FIGURES
  for (const fs::path& p : gui::designFigureFiles(png))
    if (fs::exists(p)) throw FileError(p, "", "exists already; choose another name or pass --force");
#else
  (void)png;
#endif
}

namespace {

// markerlab-figures with `arguments` (replacing figures: the caller has checked), with this
// program's stdout and stderr; its exit status.
int runFiguresProgram(const std::vector<std::string>& arguments, bool quiet) {
  const std::string program = figuresProgram().string();
  std::vector<std::string> words = {program};
  words.insert(words.end(), arguments.begin(), arguments.end());
  words.push_back("--force");
  if (quiet) words.push_back("--quiet");
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  // What this program printed comes before what the child prints.
  std::cout.flush();
  std::cerr.flush();
  pid_t child = 0;
  if (const int e = posix_spawn(&child, program.c_str(), nullptr, nullptr, argv.data(), environ))
    throw InputError("--figures: cannot run " + program + ": " + std::strerror(e));
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("--figures: lost " + program + ": " + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::cerr << "markerlab-cli: " << program << " was killed by signal " << WTERMSIG(status)
            << "; the results are written, the figures are not\n";
  return 2;
}

}  // namespace

int drawFigures(const fs::path& results, bool quiet) {
  return runFiguresProgram({results.string()}, quiet);
}

int drawDesignFigures(const fs::path& layout, const fs::path& study, const std::string& actor,
                      bool quiet) {
  return runFiguresProgram({"--design", layout.string(), "--study", study.string(), "--actor", actor},
                           quiet);
}

}  // namespace markerlab::cli
