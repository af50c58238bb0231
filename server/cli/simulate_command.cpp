// `prefpush simulate`: one push of the simulated pusher-slider, printed as JSON on stdout with a
// one-line summary on stderr (shared/design/architecture.md, CLI contract).
#include <charconv>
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

#include "cli/commands.hpp"
#include "json/trajectory_json.hpp"
#include "pusher/params.hpp"
#include "pusher/simulate.hpp"

namespace prefpush::cli {
namespace {

constexpr const char* kUsage =
    "usage: prefpush simulate --tau TX,TY,TTH,TD [options]\n"
    "Simulates one push of the pusher-slider and prints it as JSON (cm, s, rad) on stdout.\n"
    "  --tau TX,TY,TTH,TD   controller time constants in s; must lie in\n"
    "                       [1,4] x [1,4] x [0.1,2] x [0.1,2] unless --allow-outside\n"
    "  --seed N             seed of the initial-state, input and pose noise (default 0)\n"
    "  --noiseless          no noise: start at the mean initial state (the seed is ignored)\n"
    "  --mu-p X             pusher-slider friction (default 0: frictionless model)\n"
    "  --weights A1,A2,A3   cost weights of J = A1 J1 + A2 J2 + A3 J3 (default 0.1,1,1;\n"
    "                       the refined set is 0.035,7.5,11)\n"
    "  --exact-pd           exact critically damped loop update instead of the Euler PD\n"
    "  --allow-outside      accept a finite, positive tau outside the box\n"
    "  --help               print this help\n";

// Bad command line: reported as one line on stderr with exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parse_number(std::string_view text, const std::string& what) {
  double value = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  // from_chars accepts neither a leading '+' nor whitespace, and must consume everything.
  const auto [end, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || end != last)
    throw UsageError(what + ": '" + std::string(text) + "' is not a number");
  if (!std::isfinite(value)) throw UsageError(what + ": '" + std::string(text) + "' is not finite");
  return value;
}

std::vector<double> parse_list(std::string_view text, std::size_t count, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    values.push_back(parse_number(item, what));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw UsageError(what + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got " + std::to_string(values.size()));
  return values;
}

std::uint64_t parse_seed(std::string_view text) {
  std::uint64_t value = 0;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, value);
  if (text.empty() || ec != std::errc() || end != last)
    throw UsageError("--seed: '" + std::string(text) + "' is not an unsigned 64-bit integer");
  return value;
}

struct Options {
  std::optional<hw::Tau> tau;
  std::uint64_t seed = 0;
  bool noiseless = false, exact_pd = false, allow_outside = false;
  std::optional<double> mu_p;
  hw::CostWeights weights = hw::CostWeights::initial();
};

Options parse_options(int argc, char** argv) {
  Options opt;
  std::vector<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i];
    std::optional<std::string> value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag.resize(eq);
    }
    for (const auto& s : seen)
      if (s == flag) throw UsageError(flag + " given twice");
    seen.push_back(flag);
    const bool takes_value =
        flag == "--tau" || flag == "--seed" || flag == "--mu-p" || flag == "--weights";
    const bool is_switch =
        flag == "--noiseless" || flag == "--exact-pd" || flag == "--allow-outside";
    if (!takes_value && !is_switch) {
      throw UsageError(flag.rfind("-", 0) == 0 ? "unknown option '" + flag + "'"
                                               : "unexpected argument '" + flag + "'");
    }
    if (is_switch) {
      if (value) throw UsageError(flag + " takes no value");
      if (flag == "--noiseless") opt.noiseless = true;
      if (flag == "--exact-pd") opt.exact_pd = true;
      if (flag == "--allow-outside") opt.allow_outside = true;
      continue;
    }
    if (!value) {
      if (i + 1 >= argc) throw UsageError(flag + " needs a value");
      value = argv[++i];
    }
    if (flag == "--tau") {
      const auto v = parse_list(*value, 4, "--tau");
      opt.tau = hw::Tau{v[0], v[1], v[2], v[3]};
    } else if (flag == "--seed") {
      opt.seed = parse_seed(*value);
    } else if (flag == "--mu-p") {
      opt.mu_p = parse_number(*value, "--mu-p");
    } else {
      const auto v = parse_list(*value, 3, "--weights");
      for (double a : v)
        if (a < 0) throw UsageError("--weights: weights must be >= 0");
      opt.weights = {v[0], v[1], v[2]};
    }
  }
  if (!opt.tau) throw UsageError("--tau TX,TY,TTH,TD is required");
  return opt;
}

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

int run_simulate(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  Options opt;
  hw::PusherParams params;
  try {
    opt = parse_options(argc, argv);
    params.noise_enabled = !opt.noiseless;
    params.exact_pd = opt.exact_pd;
    if (opt.mu_p) params.mu_p = *opt.mu_p;
    params.check();
    if (opt.allow_outside)
      hw::PusherParams::check_tau_usable(*opt.tau);
    else
      params.check_tau_in_box(*opt.tau);
  } catch (const std::invalid_argument& e) {
    std::cerr << "prefpush simulate: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "prefpush simulate: " << e.what() << " (see --help)\n";
    return 2;
  }
  const hw::Episode ep = hw::simulate_episode(*opt.tau, params, opt.seed);
  const double j = opt.weights.total(ep.cost);
  std::cout << to_json(ep, opt.weights, opt.seed, opt.noiseless).dump() << "\n";
  std::cerr << summary(ep, j) << "\n";
  return 0;
}

}  // namespace prefpush::cli
