#include "core/capture/layout_from_take.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "core/util/error.h"
#include "core/capture/mirror_plane.h"
#include "core/capture/stabilizer.h"
#include "core/util/point_grid.h"

namespace markerlab {
namespace {

bool isSeparator(char c) { return c == '_' || c == '-' || c == '.' || c == ' '; }
bool isUpper(char c) { return c >= 'A' && c <= 'Z'; }
bool isLower(char c) { return c >= 'a' && c <= 'z'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

// L <-> R, keeping the case.
char otherSide(char c) {
  switch (c) {
    case 'L': return 'R';
    case 'R': return 'L';
    case 'l': return 'r';
    case 'r': return 'l';
    default: return c;
  }
}
bool isSide(char c) { return c == 'L' || c == 'R' || c == 'l' || c == 'r'; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "left" <-> "right" in the case pattern of the original word (left, Left, LEFT).
std::string swapWord(const std::string& word) {
  const bool toRight = lower(word) == "left";
  std::string out = toRight ? "right" : "left";
  if (isUpper(word[0])) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  if (word.size() > 1 && isUpper(word[1]))
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string fmt(double v, int precision = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

std::vector<std::string> mirrorNameCandidates(const std::string& name) {
  std::vector<std::string> out;
  const auto add = [&](std::string s) {
    if (s != name && std::find(out.begin(), out.end(), s) == out.end()) out.push_back(std::move(s));
  };
  // The words Left / Right anywhere.
  const std::string low = lower(name);
  for (const char* word : {"left", "right"}) {
    const std::string w = word;
    for (std::size_t at = low.find(w); at != std::string::npos; at = low.find(w, at + 1))
      add(name.substr(0, at) + swapWord(name.substr(at, w.size())) + name.substr(at + w.size()));
  }
  const std::size_t n = name.size();
  if (n >= 2) {
    // A leading L or R: followed by a separator ("L_Brow"), by an upper-case letter or a digit
    // ("LBrow", "L3"), or lower-case followed by a separator ("l_brow").
    const char first = name[0], second = name[1];
    if (isSide(first) && (isSeparator(second) || ((isUpper(first)) && (isUpper(second) || isDigit(second)))))
      add(std::string(1, otherSide(first)) + name.substr(1));
    // A trailing L or R: after a separator ("Brow_L"), or an upper-case one after a lower-case
    // letter or a digit ("BrowL", "Brow3L").
    const char last = name[n - 1], before = name[n - 2];
    if (isSide(last) && (isSeparator(before) || (isUpper(last) && (isLower(before) || isDigit(before)))))
      add(name.substr(0, n - 1) + std::string(1, otherSide(last)));
  }
  return out;
}

LayoutProposal proposeLayout(const Take& take, const LayoutProposalOptions& options) {
  const int markers = take.markerCount();
  const int frames = take.frameCount();
  LayoutProposal out;
  out.meanPositions.setConstant(3, markers, std::numeric_limits<double>::quiet_NaN());

  std::vector<int> head;
  for (const std::string& name : options.headMarkers) {
    const int m = take.markerIndex(name);
    if (m < 0)
      throw InputError("head marker '" + name + "' is not in the take " + take.source);
    if (std::find(head.begin(), head.end(), m) == head.end()) head.push_back(m);
  }
  if (!head.empty() && head.size() < 3)
    throw InputError("--head names " + std::to_string(head.size()) +
                     " markers; removing head motion needs at least 3");

  // The mean face in the head's frame.
  FrameMatrix positions = take.positionsMm;
  if (!head.empty()) {
    int reference = -1;
    for (int f = 0; f < frames && reference < 0; ++f)
      if (std::all_of(head.begin(), head.end(), [&](int m) { return take.valid(f, m); }))
        reference = f;
    if (reference < 0)
      throw InputError("no frame of " + take.source + " has all " + std::to_string(head.size()) +
                       " head markers valid (needed as the reference of the head's frame)");
    positions = stabilise(take.positionsMm, head, markerColumns(take.positionsMm, reference, head))
                    .positionsMm;
  }
  std::vector<int> kept;
  for (int m = 0; m < markers; ++m) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int valid = 0;
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector3d q = positions.block<1, 3>(f, 3 * m).transpose();
      if (!q.allFinite()) continue;
      sum += q;
      ++valid;
    }
    const std::string& name = take.markerNames[static_cast<std::size_t>(m)];
    const bool isHead = std::find(head.begin(), head.end(), m) != head.end();
    if (valid == 0 || valid < options.minValidFraction * frames) {
      if (isHead)
        throw InputError("head marker '" + name + "' is valid in only " + std::to_string(valid) +
                         " of " + std::to_string(frames) + " frames of " + take.source);
      out.leftOut.push_back({name, "valid in only " + std::to_string(valid) + " of " +
                                       std::to_string(frames) + " frames"});
      continue;
    }
    out.meanPositions.col(m) = sum / valid;
    kept.push_back(m);
  }
  if (kept.size() < 2)
    throw InputError("fewer than 2 markers of " + take.source + " are valid often enough");
  const int n = static_cast<int>(kept.size());
  Eigen::Matrix3Xd p(3, n);
  std::map<std::string, int> localOf;
  for (int k = 0; k < n; ++k) {
    p.col(k) = out.meanPositions.col(kept[k]);
    localOf[take.markerNames[static_cast<std::size_t>(kept[k])]] = k;
  }
  const auto nameOf = [&](int k) { return take.markerNames[static_cast<std::size_t>(kept[k])]; };
  const auto roleOf = [&](int k) {
    return std::find(head.begin(), head.end(), kept[k]) != head.end() ? MarkerRole::Head
                                                                      : MarkerRole::Face;
  };

  // Pairs by name.
  std::vector<int> namePartner(n, -1);
  std::vector<char> hasSide(n, 0);
  std::vector<std::pair<int, int>> namePairs;
  for (int k = 0; k < n; ++k) {
    const auto candidates = mirrorNameCandidates(nameOf(k));
    hasSide[k] = !candidates.empty();
    for (const std::string& c : candidates)
      if (const auto it = localOf.find(c); it != localOf.end() && namePartner[it->second] < 0 &&
                                           namePartner[k] < 0) {
        namePartner[k] = it->second;
        namePartner[it->second] = k;
        namePairs.emplace_back(std::min(k, it->second), std::max(k, it->second));
        break;
      }
  }

  // The plane: from the name pairs when there are some, else the best of the three principal
  // axes of the mean face, each refined by pairing.
  const PointGrid grid(p);
  MirrorPlane plane;
  if (namePairs.size() >= 2) {
    // A pair the names get wrong (a swapped label, a marker placed off) must not tilt the
    // plane: the worst pair is dropped while it is far worse than the median.
    std::vector<std::pair<int, int>> trusted = namePairs;
    for (;;) {
      plane = *planeFromPairs(p, trusted, {}, Eigen::Vector3d::UnitX());
      if (trusted.size() <= 2) break;
      std::vector<double> errors;
      for (const auto& [i, j] : trusted) errors.push_back((plane.reflect(p.col(i)) - p.col(j)).norm());
      std::vector<double> sorted = errors;
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
      const double median = sorted[sorted.size() / 2];
      const auto worst = std::max_element(errors.begin(), errors.end());
      if (*worst <= 3.0 * median + 1.0) break;
      trusted.erase(trusted.begin() + (worst - errors.begin()));
    }
    plane = plane.oriented();
  } else {
    plane = fitMirrorPlane(p, grid);
  }
  out.planeNormal = plane.n;
  out.planeOffset = plane.d;

  // Confirm the name pairs by geometry; pair the rest by geometry alone.
  const MirrorPairing g = pairByMirror(p, grid, plane);
  std::vector<int> partner(n, -1);
  std::vector<std::string> why(n);
  for (const auto& [i, j] : namePairs) {
    const NearestPoint ni = grid.nearest(plane.reflect(p.col(i)));
    const NearestPoint nj = grid.nearest(plane.reflect(p.col(j)));
    const double error = (plane.reflect(p.col(i)) - p.col(j)).norm();
    if (roleOf(i) != roleOf(j)) {
      why[i] = "pairs by name with '" + nameOf(j) + "', but one is a head marker and the other is not";
      why[j] = "pairs by name with '" + nameOf(i) + "', but one is a head marker and the other is not";
    } else if (ni.index == j || nj.index == i) {
      partner[i] = j;
      partner[j] = i;
      ++out.pairsFromNames;
    } else {
      for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
        const NearestPoint na = a == i ? ni : nj;
        why[a] = "pairs by name with '" + nameOf(b) + "', but the geometry disagrees: its mirror "
                 "image is " + fmt(error) + " mm from '" + nameOf(b) + "' and " +
                 fmt(na.distance) + " mm from '" + nameOf(na.index) + "'";
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (partner[i] >= 0 || !why[i].empty()) continue;
    const int j = g.partner[i];
    if (hasSide[i] && namePartner[i] < 0) {
      const auto candidates = mirrorNameCandidates(nameOf(i));
      why[i] = "its name has a side but the take has no '" + candidates.front() + "'";
      continue;
    }
    if (g.onMidline[i]) continue;
    if (j >= 0 && partner[j] < 0 && why[j].empty() && !hasSide[j] && roleOf(i) == roleOf(j)) {
      partner[i] = j;
      partner[j] = i;
      ++out.pairsFromGeometry;
      continue;
    }
    const NearestPoint best = grid.nearest(plane.reflect(p.col(i)));
    why[i] = "no mirror partner: " + fmt(std::abs(plane.n.dot(p.col(i)) - plane.d)) +
             " mm from the plane, its mirror image is " + fmt(best.distance) + " mm from '" +
             nameOf(best.index) + "', whose own mirror image is nearer to another marker";
  }

  double errorSum = 0;
  int pairCount = 0;
  for (int k = 0; k < n; ++k) {
    LayoutMarker m;
    m.name = nameOf(k);
    m.role = roleOf(k);
    if (partner[k] >= 0) {
      m.mirror = nameOf(partner[k]);
      if (partner[k] > k) {
        errorSum += (plane.reflect(p.col(k)) - p.col(partner[k])).norm();
        ++pairCount;
      }
    } else if (why[k].empty()) {
      out.midline.push_back(m.name);
    } else {
      out.unpaired.push_back({m.name, why[k]});
    }
    out.layout.markers.push_back(std::move(m));
  }
  out.meanMirrorErrorMm = pairCount ? errorSum / pairCount : 0.0;
  out.layout.validate();
  return out;
}

}  // namespace markerlab
