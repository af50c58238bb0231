// `prefpush simulate`: one push of the simulated pusher-slider, printed as JSON on stdout with a
// one-line summary on stderr (shared/design/architecture.md, CLI contract).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/campaign_analysis.hpp"
#include "cli/commands.hpp"
#include "cli/numbers.hpp"
#include "json/trajectory_json.hpp"
#include "pusher/params.hpp"
#include "pusher/simulate.hpp"

namespace prefpush::cli {
namespace {

struct Options {
  std::string tau, seed = "0", mu_p, weights;
  bool noiseless = false, exact_pd = false, allow_outside = false;
};

nlohmann::ordered_json to_json(const hw::Episode& ep, const hw::CostWeights& w, std::uint64_t seed,
                               bool noiseless) {
  nlohmann::ordered_json out;
  out["tau"] = ep.tau;
  out["status"] = hw::to_string(ep.status);
  out["steps"] = ep.steps;
  out["J1"] = ep.cost.j1;
  out["J2"] = ep.cost.j2;
  out["J3"] = ep.cost.j3;
  out["J"] = w.total(ep.cost);
  out["weights"] = {w.a1, w.a2, w.a3};
  out["seed"] = seed;
  out["noiseless"] = noiseless;
  out["trajectory"] = json_io::trajectory_json(ep.trajectory);
  return out;
}

std::string summary(const hw::Episode& ep, double j) {
  char line[160];
  const double t = ep.trajectory.empty() ? 0.0 : ep.trajectory.back().t;
  if (ep.status == hw::EpisodeStatus::success)
    std::snprintf(line, sizeof line, "success in %.1f s, J=%.6g", t, j);
  else
    std::snprintf(line, sizeof line, "%s after %.1f s, J=%.6g", hw::to_string(ep.status), t, j);
  return line;
}

}  // namespace

Run add_simulate(CLI::App& parent) {
  CLI::App* app =
      add_command(parent, "simulate",
                  "Simulates one push of the pusher-slider and prints it as JSON (cm, s, rad) on "
                  "stdout, a summary line on stderr.",
                  "--tau TX,TY,TTH,TD [options]");
  auto opt = std::make_shared<Options>();
  app->add_option("--tau", opt->tau,
                  "controller time constants in s; must lie in [1,4] x [1,4] x [0.1,2] x [0.1,2] "
                  "unless --allow-outside")
      ->type_name("TX,TY,TTH,TD")
      ->required();
  app->add_option("--seed", opt->seed, "seed of the initial-state, input and pose noise (0)")
      ->type_name("N");
  app->add_flag("--noiseless", opt->noiseless,
                "no noise: start at the mean initial state (the seed is ignored)")
      ->disable_flag_override();
  CLI::Option* mu_p =
      app->add_option("--mu-p", opt->mu_p, "pusher-slider friction (default 0: frictionless model)")
          ->type_name("X");
  CLI::Option* weights_flag =
      app->add_option("--weights", opt->weights,
                      "cost weights of J = A1 J1 + A2 J2 + A3 J3 (default 0.1,1,1; the refined set "
                      "is 0.035,7.5,11)")
          ->type_name("A1,A2,A3");
  app->add_flag("--exact-pd", opt->exact_pd,
                "exact critically damped loop update instead of the Euler PD")
      ->disable_flag_override();
  app->add_flag("--allow-outside", opt->allow_outside,
                "accept a finite, positive tau outside the box")
      ->disable_flag_override();
  return [opt, mu_p, weights_flag] {
    hw::PusherParams params;
    hw::Tau tau{};
    std::uint64_t seed = 0;
    hw::CostWeights weights = hw::CostWeights::initial();
    try {
      const auto t = parse_numbers(opt->tau, 4, "--tau");
      tau = hw::Tau{t[0], t[1], t[2], t[3]};
      seed = parse_integer<std::uint64_t>(opt->seed, "--seed");
      if (weights_flag->count() > 0)
        weights = analysis::parse_weights_text(opt->weights, "--weights");
      params.noise_enabled = !opt->noiseless;
      params.exact_pd = opt->exact_pd;
      if (mu_p->count() > 0) {
        params.mu_p = parse_number(opt->mu_p, "--mu-p");
        if (!(params.mu_p >= 0 && params.mu_p <= 1))  // PusherParams::check names its field
          throw std::invalid_argument("--mu-p: a friction coefficient in [0, 1], got " + opt->mu_p);
      }
      params.check();
      if (opt->allow_outside)
        hw::PusherParams::check_tau_usable(tau);
      else
        params.check_tau_in_box(tau);
    } catch (const std::invalid_argument& e) {
      return usage_error("simulate", e.what());
    }
    const hw::Episode ep = hw::simulate_episode(tau, params, seed);
    const double j = weights.total(ep.cost);
    // A tau far outside the box (--allow-outside) can make the simulation overflow, and weights
    // near 1e308 the sum: such a push has no cost to show, so it is refused, not printed as null.
    if (!std::isfinite(ep.cost.j1) || !std::isfinite(ep.cost.j2) || !std::isfinite(ep.cost.j3) ||
        !std::isfinite(j)) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the cost of this push is not finite (J1 = %g, J2 = %g, J3 = %g, J = %g): "
                    "--tau or --weights too extreme",
                    ep.cost.j1, ep.cost.j2, ep.cost.j3, j);
      return usage_error("simulate", buf);
    }
    std::cout << to_json(ep, weights, seed, opt->noiseless).dump() << "\n";
    std::cerr << summary(ep, j) << "\n";
    return 0;
  };
}

}  // namespace prefpush::cli
