#include "model/outputscale_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "model/delta_space.hpp"
#include "model/ep.hpp"

namespace prefpush::engine {
namespace {

constexpr int kGridPoints = 37;
constexpr double kGridLow = 0.05;
const double kGridStep = std::sqrt(2.0);
const double kPriorLogMean = std::log(2.0);
constexpr double kPriorLogSd = 5.0;

double grid_value(int g) {
  return kGridLow * std::pow(kGridStep, g);
}

}  // namespace

double select_outputscale(const PreferenceData& data, const Kernel& kernel, double threshold,
                          bool full_search, const StopAsked& stop) {
  const double unset = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> score(kGridPoints, unset);
  const DifferenceSites sites = difference_sites(data);
  // log EP evidence + log prior at grid point g (-inf where EP does not converge).
  auto at = [&](int g) {
    if (std::isnan(score[g])) {
      if (stop && stop()) throw Stopped("the outputscale selection stopped");
      Kernel k = kernel;
      k.outputscale = grid_value(g);
      const EpResult e =
          ep_delta(difference_prior(data, sites, k), sites.outcome, threshold, {}, sites.pair);
      const double z = (std::log(k.outputscale) - kPriorLogMean) / kPriorLogSd;
      score[g] = e.converged && std::isfinite(e.log_evidence)
                     ? e.log_evidence - 0.5 * z * z
                     : -std::numeric_limits<double>::infinity();
    }
    return score[g];
  };
  int best = 0;
  if (full_search) {
    for (int g = 0; g < kGridPoints; ++g)
      if (at(g) > at(best)) best = g;
  } else {
    const double g0 = std::log(kernel.outputscale / kGridLow) / std::log(kGridStep);
    best = std::clamp(static_cast<int>(std::lround(g0)), 0, kGridPoints - 1);
    for (int step = 0; step < kGridPoints; ++step) {
      int next = best;
      for (int g : {best - 1, best + 1})
        if (g >= 0 && g < kGridPoints && at(g) > at(next)) next = g;
      if (next == best) break;
      best = next;
    }
  }
  return std::isfinite(at(best)) ? grid_value(best) : kernel.outputscale;
}

}  // namespace prefpush::engine
