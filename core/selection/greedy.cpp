#include "core/selection/greedy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "core/util/error.h"
#include "core/util/parallel.h"

namespace markerlab {

namespace {

using Units = std::vector<int>;

Units without(const Units& set, int unit) {
  Units out;
  out.reserve(set.size());
  for (int u : set)
    if (u != unit) out.push_back(u);
  return out;
}

Units with(const Units& set, int unit) {
  Units out = set;
  out.insert(std::lower_bound(out.begin(), out.end(), unit), unit);
  return out;
}

int markersOf(const Units& set, const std::vector<int>& sizes) {
  int n = 0;
  for (int u : set) n += sizes[u];
  return n;
}

class Search {
 public:
  Search(const std::vector<int>& sizes, const UnitSetError& error, const UnitSetError* screen,
         const GreedyOptions& options, const Progress* progress)
      : sizes_(sizes), error_(error), screen_(screen), options_(options), progress_(progress) {}

  // The errors of many candidate sets, evaluated in parallel and returned by index. A set
  // asked about again from the same `near` gets its first answer (an exchange pass screens
  // the neighbours of a set that the elimination screened already): the same number a second
  // call would give, since the errors are functions of their arguments.
  std::vector<double> errors(const std::vector<Units>& candidates, const Units& near,
                             bool screening = false) {
    if (progress_) progress_->throwIfCancelled();
    const bool screened = screening && screen_;
    const UnitSetError& f = screened ? *screen_ : error_;
    std::map<std::pair<Units, Units>, double>& known = screened ? screenKnown_ : errorKnown_;
    std::vector<double> out(candidates.size());
    std::vector<int> asked;  // the candidates not answered before, each once
    std::map<Units, int> askedAt;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto it = known.find({candidates[i], near});
      if (it != known.end()) {
        out[i] = it->second;
      } else if (askedAt.emplace(candidates[i], static_cast<int>(i)).second) {
        asked.push_back(static_cast<int>(i));
      }
    }
    parallelFor(0, static_cast<int>(asked.size()), options_.threads, [&](int a) {
      if (progress_) progress_->throwIfCancelled();
      out[asked[a]] = f(candidates[asked[a]], near);
    });
    for (int i : asked) known.emplace(std::make_pair(candidates[i], near), out[i]);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto it = askedAt.find(candidates[i]);
      if (it != askedAt.end()) out[i] = out[it->second];
    }
    (screened ? screenEvaluations_ : evaluations_) += static_cast<long>(asked.size());
    return out;
  }

  // The best candidate and its error: ranked by the screening error where there is one, the
  // best few of them judged by the error. Ties go to the first candidate.
  std::pair<std::size_t, double> best(const std::vector<Units>& candidates, const Units& near) {
    if (!screen_ || static_cast<int>(candidates.size()) <= options_.verifyTop) {
      const std::vector<double> e = errors(candidates, near);
      const std::size_t b = lowest(e);
      return {b, e[b]};
    }
    const std::vector<double> s = errors(candidates, near, true);
    std::vector<std::size_t> order(candidates.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return s[a] < s[b] || (std::isnan(s[b]) && !std::isnan(s[a]));
    });
    order.resize(static_cast<std::size_t>(std::max(1, options_.verifyTop)));
    std::sort(order.begin(), order.end());  // ties by candidate order, as without screening
    std::vector<Units> top;
    for (std::size_t i : order) top.push_back(candidates[i]);
    const std::vector<double> e = errors(top, near);
    const std::size_t b = lowest(e);
    return {order[b], e[b]};
  }

  // The lowest error; ties go to the first candidate.
  static std::size_t lowest(const std::vector<double>& e) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < e.size(); ++i)
      if (e[i] < e[best] || (std::isnan(e[best]) && !std::isnan(e[i]))) best = i;
    return best;
  }

  // Swaps one unit out for one of the same size until no swap lowers the error.
  void exchange(Units& set, double& error) {
    const int units = static_cast<int>(sizes_.size());
    for (int round = 0; round < options_.exchangeRounds; ++round) {
      Units outside;
      for (int u = 0; u < units; ++u)
        if (!std::binary_search(set.begin(), set.end(), u)) outside.push_back(u);
      if (outside.empty()) return;
      std::vector<std::pair<int, int>> swaps;  // (out of the set, into it)
      const std::size_t k = static_cast<std::size_t>(std::max(1, options_.exchangeCandidates));
      if (set.size() * outside.size() <= 2 * k * k + units) {
        for (int u : set)
          for (int v : outside)
            if (sizes_[u] == sizes_[v]) swaps.emplace_back(u, v);
      } else {
        // Screen: the units whose removal hurts least, and those whose addition helps most.
        std::vector<Units> removed, added;
        if (set.size() > 1)
          for (int u : set) removed.push_back(without(set, u));
        for (int v : outside) added.push_back(with(set, v));
        const std::vector<double> removedError = errors(removed, set, true);
        const std::vector<double> addedError = errors(added, set, true);
        std::vector<int> byRemoval(removed.size()), byAddition(added.size());
        std::iota(byRemoval.begin(), byRemoval.end(), 0);
        std::iota(byAddition.begin(), byAddition.end(), 0);
        std::stable_sort(byRemoval.begin(), byRemoval.end(),
                         [&](int a, int b) { return removedError[a] < removedError[b]; });
        std::stable_sort(byAddition.begin(), byAddition.end(),
                         [&](int a, int b) { return addedError[a] < addedError[b]; });
        for (std::size_t i = 0; i < std::min(k, byRemoval.size()); ++i)
          for (std::size_t j = 0; j < std::min(k, byAddition.size()); ++j) {
            const int u = set[byRemoval[i]], v = outside[byAddition[j]];
            if (sizes_[u] == sizes_[v]) swaps.emplace_back(u, v);
          }
      }
      if (swaps.empty()) return;
      std::vector<Units> candidates;
      for (auto [u, v] : swaps) candidates.push_back(with(without(set, u), v));
      const auto [b, e] = best(candidates, set);
      if (!(e < error)) return;
      set = candidates[b];
      error = e;
    }
  }

  long evaluations() const { return evaluations_; }
  long screenEvaluations() const { return screenEvaluations_; }

 private:
  const std::vector<int>& sizes_;
  const UnitSetError& error_;
  const UnitSetError* screen_;
  const GreedyOptions& options_;
  const Progress* progress_;
  long evaluations_ = 0, screenEvaluations_ = 0;
  // The answers so far, by (set, near).
  std::map<std::pair<Units, Units>, double> errorKnown_, screenKnown_;
};

}  // namespace

GreedyPath greedySelection(const std::vector<int>& unitSizes, const UnitSetError& error,
                           const GreedyOptions& options, const Progress* progress,
                           double progressStart, double progressSpan,
                           const UnitSetError* screen) {
  const int units = static_cast<int>(unitSizes.size());
  if (units == 0) throw InputError("greedy selection: there are no selection units");
  for (int s : unitSizes)
    if (s < 1) throw InputError("greedy selection: a unit without markers");
  Search search(unitSizes, error, screen, options, progress);
  auto report = [&](const std::string& what, double within) {
    if (progress) progress->report(what, progressStart + progressSpan * within);
  };

  GreedyPath path;
  path.eliminated.assign(units + 1, {});
  path.eliminatedError.assign(units + 1, std::numeric_limits<double>::quiet_NaN());
  Units current(units);
  std::iota(current.begin(), current.end(), 0);
  path.eliminated[units] = current;
  path.eliminatedError[units] = search.errors({current}, {})[0];
  for (int c = units - 1; c >= 1; --c) {
    report("greedy: elimination to " + std::to_string(c) + " units", 0.5 * (units - c) / units);
    std::vector<Units> candidates;
    for (int u : current) candidates.push_back(without(current, u));
    const auto [best, e] = search.best(candidates, current);
    current = candidates[best];
    path.eliminated[c] = current;
    path.eliminatedError[c] = e;
  }

  // Forward steps: from the single best unit upwards, kept where they beat the elimination at
  // the same number of markers.
  std::vector<Units> forwardByMarkers(markersOf(path.eliminated[units], unitSizes) + 1);
  std::vector<double> forwardError(forwardByMarkers.size(), std::numeric_limits<double>::infinity());
  Units forward;
  for (int c = 1; c <= std::min(options.forwardUnits, units - 1); ++c) {
    std::vector<Units> candidates;
    for (int v = 0; v < units; ++v)
      if (!std::binary_search(forward.begin(), forward.end(), v)) candidates.push_back(with(forward, v));
    const auto [best, e] = search.best(candidates, forward);
    forward = candidates[best];
    const int m = markersOf(forward, unitSizes);
    if (e < forwardError[m]) forwardByMarkers[m] = forward, forwardError[m] = e;
  }

  path.chosen = path.eliminated;
  path.chosenError = path.eliminatedError;
  for (int c = 1; c < units; ++c) {
    report("greedy: exchanges at " + std::to_string(c) + " units", 0.5 + 0.5 * c / units);
    Units& set = path.chosen[c];
    double& e = path.chosenError[c];
    const int m = markersOf(set, unitSizes);
    if (forwardError[m] < e && static_cast<int>(forwardByMarkers[m].size()) == c)
      set = forwardByMarkers[m], e = forwardError[m];
    const bool inRange = m >= options.exchangeMinMarkers &&
                         (options.exchangeMaxMarkers <= 0 || m <= options.exchangeMaxMarkers);
    if (options.exchange && inRange) search.exchange(set, e);
  }
  path.evaluations = search.evaluations();
  path.screenEvaluations = search.screenEvaluations();
  return path;
}

}  // namespace markerlab
