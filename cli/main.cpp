// markerlab-cli: batch use of the MarkerLab library. Thin: parses arguments, calls core and io,
// prints. Exit status: 0 ok, 1 bad input (the message names the file and the fault),
// 2 internal error.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "core/util/error.h"
#include "design_command.h"
#include "take_commands.h"

namespace {

const char* kUsage =
    R"(markerlab-cli )" MARKERLAB_VERSION R"( - marker selection for facial motion capture

Usage:
  markerlab-cli analyze STUDY.json --out DIR [options]
  markerlab-cli demo --out DIR [options]
  markerlab-cli merge OUT_DIR PART_DIR... [--figures] [--force] [--allow-missing]
  markerlab-cli evaluate STUDY.json --layout L.layout.json [--layout ...] [--out DIR] [options]
  markerlab-cli info FILE
  markerlab-cli export-take TAKE [--layout LAYOUT.json] -o OUT.c3d|.trc|.csv [--force]
  markerlab-cli layout-from TAKE [--head NAME]... [-o LAYOUT.json] [--force]
  markerlab-cli design STUDY.json --actor NAME --markers N -o OUT.layout.json [options]
  markerlab-cli bench [STUDY.json] [--frames N] [options]
  markerlab-cli bench --scale [STUDY.json] [--scale-cells M:F:R,...] [options]
  markerlab-cli bench --design STUDY.json --actor NAME --markers N [design's options]
  markerlab-cli --help | --version

analyze  Runs the analysis of a study: stabilisation, basis, weights, the PFA sweep and the
         evaluation. Writes DIR/results.json and DIR/curve.csv (and figures with --figures).
merge    Joins the results.json of parts of one study (analyze --actor, one actor per task of
         a cluster job) into OUT_DIR/results.json and curve.csv, the actors in the study's
         order: what one analyze of the whole study writes. Refuses parts whose study (or
         the takes, layouts and scans it names), parameters or tool version differ, or that
         hold the same actor, and a merge that misses actors of the study unless
         --allow-missing.
demo     Writes the built-in demo study (three synthetic actors) under DIR/study and analyses
         it into DIR. Needs no files.
evaluate Scores layouts as analyze scores its sets: per actor the weight MSE against the
         complete set, held out per fold, per shape, and the share of random layouts of the
         same size that do better. With --out, DIR/evaluation.json.
info     Tells what a take (.c3d, .csv), scan (.obj, .ply, .off, .stl), layout (.layout.json),
         study (.study.json) or results.json holds.
export-take  Writes a take (.c3d, .trc, .csv) as C3D, TRC or CSV (by OUT's extension),
         reduced to the markers of LAYOUT in its order when given. Keeps an existing OUT
         unless --force.
layout-from  Proposes a layout for a take: the --head markers (at least 3) remove head
         motion; left/right pairs come from the names and are confirmed by mirror symmetry
         (or from symmetry alone when the names carry no side). The layout goes to stdout
         (or -o); unpaired and left-out markers, with the reason, to stderr.
design   Designs a layout before the capture: marker sites on the actor's neutral scan
         (moving, visible skin, in mirror pairs, --min-spacing apart), chosen by the greedy
         search and by PFA on a simulated capture (--weights FILE.weights.csv, else a built-in
         mix of every shape alone and random sparse mixes, plus --noise); the layout is the
         set with the lower held-out error unless --selector greedy|pfa. Writes OUT.layout.json
         (vertex and position per marker), OUT.table.md/.csv (name, side, position, nearest
         landmark) and OUT.report.json (the expected weight error, in sample and on weights
         the choice did not see). Options: --min-spacing MM (8), --min-motion MM (0.3),
         --noise MM (0.2), --held-out-weights FILE, --keep L.layout.json (extend a layout),
         --candidates-from L.layout.json (choose among a layout's markers), --head-markers N
         (4), --pfa-restarts N (1000), --seed S, --threads T, --solver MODE, --screen-frames
         N, --figures (OUT.head.png/.svg/.pdf: the head with the markers numbered as in the
         table, drawn by markerlab-figures), --force, --quiet.
         See docs/layout-design.md.
bench    Times the full default analysis (of STUDY.json, else the demo study): seconds per
         actor and stage, k-means runs per second. --frames N plays every performance take
         forward and back until it has N frames (how cost grows with frames). With
         --design: the seconds of one design of the actor, per stage. With --scale: how the
         poster's analysis (PFA and its sets' evaluation) of the first actor grows with face
         markers (66 / 150 / 500, added as blends of its pairs), frames (10k / 100k / 1M) and
         restarts (100 / 1000 / 10000), k up to 20 unless --k-max, each cell in its own
         process with its peak memory; --scale-cells M:F:R,... runs those cells instead (0
         keeps the actor's own).

Options of analyze and demo:
  --actor NAME        analyse only this actor of the study (repeatable; in the study's order)
  --restarts N        k-means restarts per k (default 1000)
  --seed S            random seed (default 1); the same seed gives the same output
  --threads T         worker threads (default: all cores); never changes the output
  --variance V        PCA variance kept, 0..1 (default 0.98)
  --k-min K           smallest k of the sweep (default 2)
  --k-max K           largest k (default: the number of face features)
  --solver MODE       bounded (0<=w<=1, default), nonneg (w>=0) or none
  --max-gap F         interpolate gaps up to F frames for the PCA input (default 30)
  --basis-window W    hold (default: the run of frames the actor holds the expression) or a
                      number N for a fixed window of +-N frames
  --hold-tolerance MM how far a face marker may move and still be in the hold (default 1.0)
  --selectors LIST    comma list of pfa, greedy, random, consensus (default
                      pfa,greedy,random); PFA always runs: it is the poster's reproduction
  --consensus         also one greedy sequence for every actor on the mean of their errors
                      (actors that share their face markers; the summary prints it per count)
  --random-draws N    random paired layouts per marker count for the chance band (100)
  --folds N           blocked folds over time for the held-out error (default 2; 1: none)
  --screen-frames N   frames the greedy search screens candidates on (default 300)
  --random-frames N   frames the chance band is judged on (default 60)
  --compare L.json    score a layout on every actor beside the selectors (repeatable)
  --best-rule R       rmse (default: the fewest markers with held-out weight RMSE at most
                      --best-rmse, over every selector), knee or threshold
  --best-rmse X       with rmse: the largest weight RMSE (default 0.05)
  --best-threshold X  with --best-rule threshold: the largest acceptable error
  --knee-weight X     with knee: weight of the error against the marker count (default 1)
  --absolute-rows     cluster |eigenvector rows| (the sign-invariant PFA variant)
  --sweep-to-k-max    sweep every k, not only up to the first complete set
  --figures           also write, per actor, the error chart with every selector and the
                      random band (DIR/ACTOR.curve.svg, .pdf, .png: 85 x 65 mm, 300 dpi),
                      the head with PFA's best set (DIR/ACTOR.head.png), the best set's
                      error per expression (DIR/ACTOR.shapes.svg, .pdf, .png), and
                      DIR/curves.svg/.pdf/.png with every actor.
                      Needs an X display for the head (xvfb-run -a on a server); drawn by
                      markerlab-figures (beside markerlab-cli), which alone loads Qt and VTK
  --force             overwrite an existing DIR/results.json (and figures)
  --quiet             no progress output

Exit status: 0 ok, 1 bad input, 2 internal error.
)";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::cout << kUsage;
      return args.empty() ? 1 : 0;
    }
    if (args[0] == "--version") {
      std::cout << "markerlab-cli " MARKERLAB_VERSION "\n";
      return 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    if (command == "analyze") return markerlab::cli::analyzeCommand(args, false);
    if (command == "demo") return markerlab::cli::analyzeCommand(args, true);
    if (command == "info") return markerlab::cli::infoCommand(args);
    if (command == "export-take") return markerlab::cli::exportTakeCommand(args);
    if (command == "layout-from") return markerlab::cli::layoutFromCommand(args);
    if (command == "bench") {
      if (const auto it = std::find(args.begin(), args.end(), "--design"); it != args.end()) {
        args.erase(it);
        return markerlab::cli::designBenchCommand(args);
      }
      return markerlab::cli::benchCommand(args);
    }
    if (command == "evaluate") return markerlab::cli::evaluateCommand(args);
    if (command == "design") return markerlab::cli::designCommand(args);
    if (command == "merge") return markerlab::cli::mergeCommand(args);
    std::cerr << "markerlab-cli: unknown command '" << command << "' (see --help)\n";
    return 1;
  } catch (const markerlab::Cancelled&) {
    std::cerr << "markerlab-cli: cancelled\n";
    return 1;
  } catch (const markerlab::InputError& e) {
    std::cerr << "markerlab-cli: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "markerlab-cli: internal error: " << e.what() << "\n";
    return 2;
  }
}
