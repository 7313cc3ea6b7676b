#include "take_commands.h"

#include "arguments.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

#include "core/util/error.h"
#include "core/capture/layout_from_take.h"
#include "core/capture/marker_data.h"
#include "io/atomic_file.h"
#include "io/file_error.h"
#include "io/layout_io.h"
#include "io/take_io.h"

namespace markerlab::cli {

namespace fs = std::filesystem;

int exportTakeCommand(std::vector<std::string> args) {
  const auto out = takeSingleOption(args, "-o", "--out");
  const auto layoutPath = takeSingleOption(args, "--layout");
  const bool force = takeFlag(args, "--force");
  const fs::path takePath = onlyArgument(args, "export-take");
  if (!out) usageError("export-take needs -o OUT.c3d|.trc|.csv");
  const fs::path outPath = *out;
  refuseToOverwrite(outPath, force);
  TakeReadInfo info;
  Take take = readTakeWithInfo(takePath, info);
  for (const std::string& w : info.warnings) std::cerr << "warning: " << w << "\n";
  if (!info.subjectPrefix.empty())
    std::cerr << "note: subject prefix '" << info.subjectPrefix << "' removed from the labels\n";
  if (layoutPath) {
    const Layout layout = readLayout(*layoutPath);
    std::vector<std::string> ignored;
    FrameMatrix reduced;
    try {
      reduced = inLayoutOrder(take, layout, &ignored);
    } catch (const InputError& e) {
      throw FileError(*layoutPath, "", e.what());
    }
    take.positionsMm = std::move(reduced);
    take.markerNames.clear();
    for (const LayoutMarker& m : layout.markers) take.markerNames.push_back(m.name);
    if (!ignored.empty()) {
      std::cerr << "left out " << ignored.size() << " markers the layout does not name:";
      for (const std::string& n : ignored) std::cerr << " " << n;
      std::cerr << "\n";
    }
  }
  writeTake(outPath, take);
  std::cout << "wrote " << outPath.string() << ": " << take.markerCount() << " markers, "
            << take.frameCount() << " frames at " << take.rateHz << " Hz\n";
  return 0;
}

int layoutFromCommand(std::vector<std::string> args) {
  LayoutProposalOptions options;
  options.headMarkers = takeOptions(args, "--head");
  const auto out = takeSingleOption(args, "-o", "--out");
  const bool force = takeFlag(args, "--force");
  const fs::path takePath = onlyArgument(args, "layout-from");
  if (out) refuseToOverwrite(*out, force);
  const Take take = readTake(takePath);
  LayoutProposal proposal;
  try {
    proposal = proposeLayout(take, options);
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {
    throw FileError(takePath, "", e.what());
  }
  const Eigen::Vector3d& n = proposal.planeNormal;
  std::cerr << std::fixed << std::setprecision(3) << "mirror plane: normal (" << n.x() << ", "
            << n.y() << ", " << n.z() << "), offset " << std::setprecision(1)
            << proposal.planeOffset << " mm; " << proposal.pairsFromNames
            << " pairs from names, " << proposal.pairsFromGeometry << " from geometry (mean mirror error "
            << proposal.meanMirrorErrorMm << " mm), " << proposal.midline.size() << " on the midline\n";
  for (const ProposedMarker& m : proposal.unpaired)
    std::cerr << "unpaired: " << m.name << ": " << m.note << "\n";
  for (const ProposedMarker& m : proposal.leftOut)
    std::cerr << "left out: " << m.name << ": " << m.note << "\n";
  const std::string json = layoutToJson(proposal.layout);
  if (out) {
    writeFileAtomically(*out, json);
    std::cerr << "wrote " << *out << "\n";
  } else {
    std::cout << json;
  }
  return 0;
}

}  // namespace markerlab::cli
