#include "core/design/layout_design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>

#include "core/design/layout_choice.h"
#include "core/design/pfa_choice.h"
#include "core/design/simulated_capture.h"
#include "core/design/simulated_judge.h"
#include "core/design/surface.h"
#include "core/selection/random_layouts.h"
#include "core/util/parallel.h"
#include "core/util/error.h"

namespace markerlab {

namespace {

// The held-out capture's noise is another draw than the choice's.
constexpr std::uint64_t kHeldOutNoise = 0x48454C44;  // "HELD"

std::vector<int> allSites(int n) {
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

int checkedVertex(const LayoutMarker& m, const Scans& scans, const std::string& what) {
  if (!m.vertex)
    throw InputError(what + ": marker '" + m.name +
                     "' has no vertex: a designed layout places every face marker on the scan");
  if (*m.vertex >= scans.vertexCount())
    throw InputError(what + ": marker '" + m.name + "' sits on vertex " +
                     std::to_string(*m.vertex) + ", but the neutral scan " +
                     scans.neutralSource + " has " + std::to_string(scans.vertexCount()));
  return *m.vertex;
}

std::string numbered(const std::string& prefix, int n) {
  std::ostringstream s;
  s << prefix << std::setw(2) << std::setfill('0') << n;
  return s.str();
}

}  // namespace

std::vector<int> LayoutDesign::faceVertices() const {
  std::vector<int> out;
  for (const DesignedMarker& m : markers)
    if (m.role == MarkerRole::Face && m.vertex) out.push_back(*m.vertex);
  return out;
}

double simulatedMse(const Scans& scans, const std::vector<int>& vertices,
                    const Eigen::MatrixXd& weights, double noiseMm, std::uint64_t seed,
                    SolverMode solver) {
  const SimulatedJudge judge(siteBasis(scans, vertices), weights, noiseMm, seed, solver);
  return judge.judge(allSites(static_cast<int>(vertices.size()))).mse();
}

LayoutDesign designLayout(const DesignInput& input, const DesignOptions& options,
                          const Progress* progress) {
  if (!input.scans) throw InputError("design: no scans");
  const Scans& scans = *input.scans;
  const int shapes = static_cast<int>(scans.shapes.size());
  if (shapes == 0) throw InputError("design: " + scans.neutralSource + " has no shape scans");
  for (const auto* w : {input.weights ? &*input.weights : nullptr,
                        input.heldOutWeights ? &*input.heldOutWeights : nullptr})
    if (w && (w->cols() != shapes || w->rows() == 0))
      throw InputError("design: the weights have " + std::to_string(w->cols()) + " shapes and " +
                       std::to_string(w->rows()) + " frames; the scans have " +
                       std::to_string(shapes) + " shapes");
  LayoutDesign out;

  // What stays: the kept layout's face and head markers, the actor's head markers.
  std::vector<const LayoutMarker*> keptFace, keptHead;
  if (input.keep)
    for (const LayoutMarker& m : input.keep->markers)
      (m.role == MarkerRole::Face ? keptFace : keptHead).push_back(&m);
  if (keptHead.empty() && input.actorLayout)
    for (const LayoutMarker& m : input.actorLayout->markers)
      if (m.role == MarkerRole::Head) keptHead.push_back(&m);
  std::vector<int> keptVertices;
  Eigen::Matrix3Xd occupied(3, static_cast<Eigen::Index>(keptFace.size()));
  for (std::size_t k = 0; k < keptFace.size(); ++k) {
    keptVertices.push_back(checkedVertex(*keptFace[k], scans, "--keep"));
    occupied.col(static_cast<Eigen::Index>(k)) = scans.neutral.row(keptVertices.back()).transpose();
  }

  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
  };
  auto started = Clock::now();
  if (progress) progress->report("design: candidate sites", 0.0);
  CandidateOptions candidateOptions = options.candidates;
  candidateOptions.threads = options.threads;
  out.candidates = designCandidates(scans, candidateOptions, occupied, keptHead.empty());
  std::vector<int> siteVertices = out.candidates.faceVertices;
  std::vector<int> sitePartner = out.candidates.facePartner;
  if (input.candidatesFrom) {
    const Layout& from = *input.candidatesFrom;
    const std::vector<int> face = from.faceMarkers();
    siteVertices.clear();
    sitePartner.clear();
    for (int m : face) siteVertices.push_back(checkedVertex(from.markers[m], scans, "candidates"));
    for (int m : face) {
      const int partner = from.markers[m].mirror.empty() ? m : from.indexOf(from.markers[m].mirror);
      sitePartner.push_back(static_cast<int>(std::find(face.begin(), face.end(), partner) - face.begin()));
    }
  }
  const std::vector<std::vector<int>> units = siteUnits(sitePartner);
  out.candidateSites = static_cast<int>(siteVertices.size());
  out.candidateUnits = static_cast<int>(units.size());
  std::vector<int> keptSites;
  for (int v : keptVertices) {
    keptSites.push_back(static_cast<int>(siteVertices.size()));
    siteVertices.push_back(v);
  }

  out.timings.candidates = seconds(started);
  started = Clock::now();
  // The choice on the simulated performance.
  out.builtinChoice = !input.weights;
  const Eigen::MatrixXd weights =
      input.weights ? *input.weights
                    : builtinWeightMix(shapes, options.builtinCombinations, options.seed);
  out.framesChosenOn = static_cast<int>(weights.rows());
  const Eigen::MatrixXd basis = siteBasis(scans, siteVertices);
  const SimulatedJudge judge(basis, weights, options.noiseMm, options.seed, options.solver);
  DesignChoiceOptions choiceOptions;
  choiceOptions.maxFaceMarkers = options.maxFaceMarkers;
  choiceOptions.screenFrames = options.screenFrames;
  choiceOptions.threads = options.threads;
  std::optional<Progress> greedyPart, pfaPart;
  if (progress) {
    greedyPart.emplace(progress, 0.0, options.pfa ? 0.6 : 0.95);
    if (options.pfa) pfaPart.emplace(progress, 0.6, 0.35);
  }
  const DesignChoice choice =
      chooseSites(judge, units, keptSites, choiceOptions, greedyPart ? &*greedyPart : nullptr);
  out.unitsAfterThinning = choice.unitsAfterThinning;
  out.timings.choice = seconds(started);

  const Eigen::MatrixXd heldOut =
      input.heldOutWeights
          ? *input.heldOutWeights
          : builtinWeightMix(shapes, options.builtinCombinations,
                             out.builtinChoice ? options.seed + 1 : options.seed);
  out.framesHeldOut = static_cast<int>(heldOut.rows());
  const auto verticesOf = [&](const std::vector<int>& sites) {
    std::vector<int> vertices;
    for (int s : sites) vertices.push_back(siteVertices[s]);
    return vertices;
  };
  // The expected error on weights the choice did not see, with another noise draw.
  const auto judged = [&](const std::vector<int>& sites, const SetError& inSample) {
    DesignedSet set;
    set.vertices = verticesOf(sites);
    set.mse = inSample.mse();
    const SimulatedJudge held(siteBasis(scans, set.vertices), heldOut, options.noiseMm,
                              heldOutNoiseSeed(options.seed), options.solver);
    const SetError e = held.judge(allSites(static_cast<int>(set.vertices.size())));
    set.mseHeldout = e.mse();
    set.shapeRmseHeldout = e.shapeRmse();
    return set;
  };
  started = Clock::now();
  SelectorDesign greedy;
  greedy.selector = "greedy";
  greedy.set = judged(choice.sites, choice.error);
  greedy.seconds = out.timings.choice;
  out.timings.heldOut = seconds(started);
  out.selectors.push_back(greedy);
  std::vector<std::vector<int>> selectorSites = {choice.sites};

  if (options.pfa) {
    started = Clock::now();
    // PFA sees the capture every n-th frame, as greedy's search does (its PCA is of thousands
    // of coordinates), with the noise the judge's capture has there: the face sites come
    // first in the judge's capture, and each frame's noise is drawn in column order.
    const int faceColumns = 3 * out.candidateSites;
    const FrameMatrix capture = simulateDisplacements(basis.topRows(faceColumns), weights,
                                                      options.noiseMm, options.seed);
    const int stride = strideForFrames(judge.frameUsed(), options.screenFrames);
    Eigen::MatrixXd sampled((capture.rows() + stride - 1) / stride, faceColumns);
    for (Eigen::Index f = 0; f < sampled.rows(); ++f) sampled.row(f) = capture.row(f * stride);
    PfaDesignOptions pfaOptions;
    pfaOptions.maxFaceMarkers = options.maxFaceMarkers;
    pfaOptions.restarts = options.pfaRestarts;
    pfaOptions.seed = options.seed;
    pfaOptions.threads = options.threads;
    const PfaDesignChoice pfa = choosePfaSites(judge, sampled, units, keptSites, pfaOptions,
                                               pfaPart ? &*pfaPart : nullptr);
    SelectorDesign s;
    s.selector = "pfa";
    s.set = judged(pfa.sites, pfa.error);
    s.k = pfa.k;
    s.q = pfa.q;
    s.seconds = seconds(started);
    out.timings.pfa = s.seconds;
    out.selectors.push_back(s);
    selectorSites.push_back(pfa.sites);
  }
  std::size_t picked = 0;
  out.selectorAsked = options.selector != DesignSelector::BestHeldOut;
  for (std::size_t i = 0; i < out.selectors.size(); ++i) {
    const std::string& name = out.selectors[i].selector;
    if (options.selector == DesignSelector::BestHeldOut
            ? out.selectors[i].set.mseHeldout < out.selectors[picked].set.mseHeldout
            : name == (options.selector == DesignSelector::Pfa ? "pfa" : "greedy"))
      picked = i;
  }
  if (options.selector == DesignSelector::Pfa && out.selectors[picked].selector != "pfa")
    throw InputError("design: --selector pfa, but PFA did not run");
  const std::vector<int>& chosenSites = selectorSites[picked];
  out.selector = out.selectors[picked].selector;
  out.mse = out.selectors[picked].set.mse;
  out.mseHeldout = out.selectors[picked].set.mseHeldout;
  out.shapeRmseHeldout = out.selectors[picked].set.shapeRmseHeldout;
  out.closedFormMse = judge.closedFormMse(chosenSites);

  // The chance band: random paired layouts of the same size from the same candidates.
  started = Clock::now();
  if (options.randomDraws > 0) {
    std::vector<int> sizes;
    for (const auto& u : units) sizes.push_back(static_cast<int>(u.size()));
    const int free = static_cast<int>(chosenSites.size()) - static_cast<int>(keptSites.size());
    const std::vector<std::vector<int>> draws =
        randomUnitLayouts(sizes, free, options.randomDraws, options.seed);
    const FrameSelection frames = everyNthFrame(
        judge.frameUsed(), strideForFrames(judge.frameUsed(), options.screenFrames));
    std::vector<double> errors(draws.size());
    parallelFor(0, static_cast<int>(draws.size()), options.threads, [&](int d) {
      std::vector<int> sites = keptSites;
      for (int u : draws[d]) sites.insert(sites.end(), units[u].begin(), units[u].end());
      std::sort(sites.begin(), sites.end());
      errors[d] = judge.judge(sites, &frames).mse();
    });
    const double designed = judge.judge(chosenSites, &frames).mse();
    out.randomDraws = static_cast<int>(errors.size());
    out.randomMedianMse = quantile(errors, 0.5);
    out.randomP10Mse = quantile(errors, 0.1);
    int below = 0;
    for (double e : errors) below += e < designed;
    out.randomPercentile = errors.empty() ? 0.0 : 100.0 * below / static_cast<double>(errors.size());
  }
  out.timings.choice += seconds(started);

  // The markers: head first, then the face top to bottom, pairs named by number.
  const FaceFrame& frame = out.candidates.frame;
  out.landmarks = findLandmarks(scans, frame, largestComponent(scans.vertexCount(), scans.triangles));
  const auto sideOf = [&](const Eigen::Vector3d& p) -> std::string {
    const double x = frame.local(p).x();
    return std::abs(x) < 1.0 ? "" : x > 0 ? "L" : "R";
  };
  const auto place = [&](DesignedMarker& m) {
    if (m.vertex) m.positionMm = scans.neutral.row(*m.vertex).transpose();
    m.side = m.vertex ? sideOf(m.positionMm) : "";
    if (m.vertex) m.landmark = nearestLandmark(out.landmarks, frame, m.positionMm);
  };
  std::set<std::string> names;
  for (const LayoutMarker* m : keptHead) names.insert(m->name);
  for (const LayoutMarker* m : keptFace) names.insert(m->name);
  std::vector<DesignedMarker> head;
  if (keptHead.empty()) {
    int n = 0;
    for (int v : out.candidates.headVertices) {
      DesignedMarker m;
      do m.name = "Head" + std::to_string(++n);
      while (names.count(m.name));
      m.role = MarkerRole::Head;
      m.vertex = v;
      place(m);
      head.push_back(m);
    }
  } else {
    for (const LayoutMarker* k : keptHead) {
      DesignedMarker m;
      m.name = k->name;
      m.role = MarkerRole::Head;
      m.mirror = k->mirror;
      if (k->vertex && *k->vertex < scans.vertexCount()) m.vertex = k->vertex;
      m.kept = true;
      place(m);
      head.push_back(m);
    }
  }
  const auto height = [&](const Eigen::Vector3d& p) { return frame.local(p).y(); };
  // Face markers of a set of sites: units in order from the top of the face down.
  const auto markersOf = [&](const std::vector<int>& sites) {
    std::vector<DesignedMarker> markers = head;
    std::vector<std::vector<int>> chosenUnits;  // indices into siteVertices
    for (const auto& u : units)
      if (std::binary_search(sites.begin(), sites.end(), u.front())) chosenUnits.push_back(u);
    const auto unitHeight = [&](const std::vector<int>& u) {
      return height(scans.neutral.row(siteVertices[u.front()]).transpose());
    };
    std::stable_sort(chosenUnits.begin(), chosenUnits.end(),
                     [&](const auto& a, const auto& b) { return unitHeight(a) > unitHeight(b); });
    std::vector<DesignedMarker> face;
    for (const LayoutMarker* k : keptFace) {
      DesignedMarker m;
      m.name = k->name;
      m.mirror = k->mirror;
      m.vertex = k->vertex;
      m.kept = true;
      place(m);
      face.push_back(m);
    }
    int unitNumber = 0;
    for (const auto& u : chosenUnits) {
      std::string base;
      do base = numbered("M", ++unitNumber);
      while (names.count(base) || names.count(base + "_L") || names.count(base + "_R"));
      std::vector<DesignedMarker> members;
      for (int s : u) {
        DesignedMarker m;
        m.vertex = siteVertices[s];
        place(m);
        members.push_back(m);
      }
      if (members.size() == 2) {
        if (members[0].side != "L") std::swap(members[0], members[1]);  // left first
        members[0].name = base + "_L";
        members[1].name = base + "_R";
        members[0].mirror = members[1].name;
        members[1].mirror = members[0].name;
        members[0].side = "L";
        members[1].side = "R";
      } else {
        members[0].name = base;
        members[0].side = "";
      }
      for (auto& m : members) face.push_back(m);
    }
    std::stable_sort(face.begin(), face.end(), [&](const auto& a, const auto& b) {
      return height(a.positionMm) > height(b.positionMm);
    });
    for (auto& m : face) markers.push_back(m);
    int number = 0;
    for (auto& m : markers) m.number = ++number;
    return markers;
  };
  for (std::size_t i = 0; i < out.selectors.size(); ++i)
    out.selectors[i].set.markers = markersOf(selectorSites[i]);
  out.markers = out.selectors[picked].set.markers;

  if (options.everyCount) {
    for (std::size_t c = 0; c < choice.sequence.size(); ++c) {
      if (progress) progress->throwIfCancelled();
      const std::vector<int>& sites = choice.sequence[c];
      if (progress)
        progress->report("design: judging every count", 0.95 + 0.05 * c / choice.sequence.size());
      DesignedSet set = c + 1 == choice.sequence.size() ? out.selectors.front().set
                                                        : judged(sites, judge.judge(sites));
      set.markers = markersOf(sites);
      out.greedySequence.push_back(std::move(set));
    }
  }
  return out;
}

std::uint64_t heldOutNoiseSeed(std::uint64_t seed) { return seed ^ kHeldOutNoise; }

Layout toLayout(const LayoutDesign& design) {
  Layout layout;
  for (const DesignedMarker& d : design.markers) {
    LayoutMarker m;
    m.name = d.name;
    m.role = d.role;
    m.mirror = d.mirror;
    m.vertex = d.vertex;
    layout.markers.push_back(m);
  }
  layout.validate();
  return layout;
}

}  // namespace markerlab
