#include "core/design/layout_choice.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/util/error.h"
#include "core/util/parallel.h"

namespace markerlab {

namespace {

std::vector<int> sitesOf(const std::vector<std::vector<int>>& units, const std::vector<int>& set,
                         const std::vector<int>& kept) {
  std::vector<int> out = kept;
  for (int u : set) out.insert(out.end(), units[u].begin(), units[u].end());
  std::sort(out.begin(), out.end());
  return out;
}

int markerCount(const std::vector<std::vector<int>>& units, const std::vector<int>& set) {
  int n = 0;
  for (int u : set) n += static_cast<int>(units[u].size());
  return n;
}

// (B_S^T B_S + ridge I)^-1 of the kept sites and the units in `set`, from scratch.
Eigen::MatrixXd inverseGram(const WeightSolver& solver, const std::vector<int>& sites) {
  const int n = solver.shapeCount();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int s : sites) a += solver.markerGram(s);
  a.diagonal().array() += solver.ridge();
  return a.llt().solve(Eigen::MatrixXd::Identity(n, n));
}

}  // namespace

std::vector<int> thinUnitsByClosedForm(const WeightSolver& solver,
                                       const std::vector<std::vector<int>>& units,
                                       const std::vector<int>& keptSites, int markers,
                                       int threads) {
  std::vector<int> set(units.size());
  for (std::size_t u = 0; u < units.size(); ++u) set[u] = static_cast<int>(u);
  Eigen::MatrixXd inverse = inverseGram(solver, sitesOf(units, set, keptSites));
  const RowMajorMatrix& rows = solver.basisRows();
  while (markerCount(units, set) > markers && set.size() > 1) {
    // Removing unit u (rows U) from A: tr((A - U^T U)^-1) = tr(A^-1) + tr(C^-1 T T^T) with
    // T = U A^-1 and C = I - T U^T; the smallest increase goes.
    std::vector<double> increase(set.size());
    parallelFor(0, static_cast<int>(set.size()), threads, [&](int i) {
      const std::vector<int>& sites = units[set[i]];
      Eigen::MatrixXd u(3 * sites.size(), rows.cols());
      for (std::size_t k = 0; k < sites.size(); ++k)
        u.middleRows(3 * static_cast<Eigen::Index>(k), 3) = rows.middleRows(3 * sites[k], 3);
      const Eigen::MatrixXd t = u * inverse;
      const Eigen::MatrixXd c =
          Eigen::MatrixXd::Identity(u.rows(), u.rows()) - t * u.transpose();
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(c);
      // A unit whose loss makes the system singular is indispensable.
      increase[i] = lu.isInvertible() ? lu.solve(t * t.transpose()).trace()
                                      : std::numeric_limits<double>::infinity();
      if (!(increase[i] >= 0)) increase[i] = std::numeric_limits<double>::infinity();
    });
    const std::size_t drop = static_cast<std::size_t>(
        std::min_element(increase.begin(), increase.end()) - increase.begin());
    set.erase(set.begin() + static_cast<long>(drop));
    // A fresh inverse rather than the downdate: repeated downdates lose digits, and a step
    // costs no more than one pass over the set's Gram matrices.
    inverse = inverseGram(solver, sitesOf(units, set, keptSites));
  }
  return set;
}

DesignChoice chooseSites(const SimulatedJudge& judge, const std::vector<std::vector<int>>& units,
                         const std::vector<int>& keptSites, const DesignChoiceOptions& options,
                         const Progress* progress) {
  const int kept = static_cast<int>(keptSites.size());
  if (kept >= options.maxFaceMarkers)
    throw InputError("the kept layout has " + std::to_string(kept) +
                     " face markers already: --markers " + std::to_string(options.maxFaceMarkers) +
                     " leaves none to add");
  if (units.empty()) throw InputError("no candidate sites to choose from");
  DesignChoice out;
  const int budget = options.maxFaceMarkers - kept;

  // Thinning: the closed form alone takes hundreds of units down to a few times the budget.
  std::vector<int> pool(units.size());
  for (std::size_t u = 0; u < units.size(); ++u) pool[u] = static_cast<int>(u);
  const int thinTo = static_cast<int>(std::ceil(options.thinToFactor * budget));
  if (markerCount(units, pool) > thinTo) {
    if (progress) progress->report("design: thinning the candidates", 0.0);
    pool = thinUnitsByClosedForm(judge.solver(), units, keptSites, thinTo, options.threads);
  }
  out.unitsAfterThinning = static_cast<int>(pool.size());
  std::vector<std::vector<int>> poolUnits;
  std::vector<int> sizes;
  for (int u : pool) {
    poolUnits.push_back(units[u]);
    sizes.push_back(static_cast<int>(units[u].size()));
  }

  std::vector<int> all(pool.size());
  for (std::size_t u = 0; u < pool.size(); ++u) all[u] = static_cast<int>(u);
  if (markerCount(poolUnits, all) <= budget) {
    out.sites = sitesOf(poolUnits, all, keptSites);
    out.error = judge.judge(out.sites);
    out.sequence = {out.sites};
    return out;
  }

  const FrameSelection screen =
      everyNthFrame(judge.frameUsed(), strideForFrames(judge.frameUsed(), options.screenFrames));
  GreedyOptions greedy;
  greedy.threads = options.threads;
  greedy.forwardUnits = 0;  // forward steps serve sets of a few units, far below any budget
  greedy.exchangeMinMarkers = std::max(1, budget - 4);
  greedy.exchangeMaxMarkers = budget;
  const UnitSetError error = [&](const std::vector<int>& set, const std::vector<int>&) {
    return judge.judge(sitesOf(poolUnits, set, keptSites), &screen).mse();
  };
  // As analyze: below a third as many markers as shapes the closed form ranks badly, and such
  // sets are screened by the bounded solve itself.
  const int closedFormFrom = (judge.shapes() + 2) / 3;
  const UnitSetError closedForm = [&](const std::vector<int>& set, const std::vector<int>&) {
    const std::vector<int> sites = sitesOf(poolUnits, set, keptSites);
    if (static_cast<int>(sites.size()) < closedFormFrom) return judge.judge(sites, &screen).mse();
    return judge.closedFormMse(sites);
  };
  const GreedyPath path =
      greedySelection(sizes, error, greedy, progress, 0.1, 0.85, &closedForm);
  out.evaluations = path.evaluations;
  out.screenEvaluations = path.screenEvaluations;

  // The largest count within the budget; its elimination and its exchanged set judged on
  // every frame, the better kept (the search saw a subsample).
  int count = 0;
  for (int c = 1; c < static_cast<int>(pool.size()); ++c)
    if (markerCount(poolUnits, path.chosen[c]) <= budget) count = c;
  if (count == 0) throw InputError("no candidate unit fits in " + std::to_string(budget) + " markers");
  const std::vector<int> eliminated = sitesOf(poolUnits, path.eliminated[count], keptSites);
  const std::vector<int> chosen = sitesOf(poolUnits, path.chosen[count], keptSites);
  const SetError e = judge.judge(eliminated);
  out.sites = eliminated;
  out.error = e;
  if (chosen != eliminated) {
    const SetError c = judge.judge(chosen);
    if (c.mse() < e.mse()) {
      out.sites = chosen;
      out.error = c;
    }
  }
  for (int c = 1; c < count; ++c) out.sequence.push_back(sitesOf(poolUnits, path.chosen[c], keptSites));
  out.sequence.push_back(out.sites);
  if (progress) progress->report("design: chosen", 1.0);
  return out;
}

}  // namespace markerlab
