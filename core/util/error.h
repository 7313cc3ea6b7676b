#pragma once
// The root of every exception MarkerLab throws. Boundaries (the CLI's main, the GUI's job
// runner) catch Error; everything below them lets it fly.
#include <stdexcept>
#include <string>

namespace markerlab {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input that cannot be analysed as given: a layout whose mirrors disagree, a basis frame
// outside its take, a file that is not what it claims. The CLI exits with status 1.
class InputError : public Error {
 public:
  using Error::Error;
};

// The user asked to stop; thrown from a Progress check so that long work unwinds promptly.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace markerlab
