#pragma once
// Reads the 3D points of a C3D file (c3d.org) into a Take. Analog data is skipped: MarkerLab
// needs only marker trajectories. See spec/c3d.md for the format facts this relies on.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/capture/take.h"

namespace markerlab {

// What the file says about itself, after the fallbacks (parameter, else header) are applied.
// For diagnostics, tests and the CLI's "info" output; the Take is the actual result.
struct C3dInfo {
  std::string processor;  // "Intel", "DEC" or "MIPS"
  bool floatStorage = false;
  double pointScale = 0.0;  // negative means float storage
  int pointsUsed = 0;
  int labelCount = 0;  // names in POINT:LABELS, LABELS2, ...: can exceed pointsUsed
  int frames = 0;
  int firstFrame = 0, lastFrame = 0;  // as numbered by the file (usually from 1)
  double rateHz = 0.0;
  int analogSamplesPerFrame = 0;  // skipped, but part of every frame's size
  int parameterBlock = 0;         // 1-based block numbers, as the file counts them
  int dataStartBlock = 0;
  // POINT:UNITS as written (trimmed; empty when missing or blank, read as mm); the Take is in
  // mm regardless.
  std::string units;
  // Samples whose residual word says valid but whose coordinates are NaN or infinite (float
  // storage only): they become gaps, and are counted here.
  long nonFiniteSamples = 0;
  // Where the file contradicts itself and one reading is still supported by its size (the
  // header's frame range against POINT:FRAMES, a POINT:DATA_START of 0 or past the end
  // against header word 9): the value taken and both claims, each message naming the file.
  std::vector<std::string> warnings;
};

// Throws FileError (naming the place: header word, parameter block and byte, frame) when the
// file cannot be read as a C3D file with at least one uniquely labelled point and one frame,
// or when POINT:UNITS is not mm, cm or m (any case, blanks around it; missing or blank = mm).
// Coordinates in cm or m are converted to mm. Contradictions the file's size resolves are
// read past with a warning (C3dInfo::warnings); when neither claim fits, FileError names both.
// Invalid samples (negative residual word) become NaN in all three coordinates.
// residualWords, when given, receives the raw residual word of every sample (frames x points):
// negative = invalid, 0 = interpolated, otherwise camera mask and residual.
Take readC3d(const std::filesystem::path& path, C3dInfo* info = nullptr,
             Eigen::MatrixXf* residualWords = nullptr);

}  // namespace markerlab
