// prefpush bench: the simulated-oracle comparison of methods (architecture.md, CLI contract).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "bench/bench_runner.hpp"
#include "cli/commands.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::cli {
namespace {

constexpr const char* kUsage =
    "usage: prefpush bench --problem P --methods M1,M2 --seeds N --init K --iters T\n"
    "                      [--json FILE] [--jobs N] [--oracle-noise S] [--options JSON]\n"
    "  --problem       pusher, pusher-refined, forrester, branin, hartmann3, hartmann6, ackley4, "
    "levy4,\n"
    "                  rosenbrock4, camel, styblinski3, styblinski6, griewank6\n"
    "  --methods       comma-separated: random, bo-ei, la-ei, ep-muc, eubo, ... (see the README)\n"
    "  --seeds N       seeds 0..N-1 (the same for every method)\n"
    "  --init K        K random initial duels (2K uniform points; other designs: --options\n"
    "                  '{\"initial_design\": \"knockout\"}' (K + 1 points) or \"halton\")\n"
    "  --iters T       T duels chosen by the method\n"
    "  --json FILE     write the JSON result to FILE instead of stdout\n"
    "  --jobs N        run (method, seed) pairs on N threads; results do not depend on N\n"
    "  --oracle-noise  probit noise of scale S on the cost difference (a noisy expert)\n"
    "  --options JSON  method options, e.g. '{\"refit_every\": 5}'\n";

int parse_int(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  int x = 0;
  try {
    x = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty())
    throw std::invalid_argument(flag + ": '" + v + "' is not an integer");
  return x;
}

double parse_double(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty() || !std::isfinite(x))
    throw std::invalid_argument(flag + ": '" + v + "' is not a number");
  return x;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

nlohmann::json to_json(const bench::BenchResult& r) {
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& m : r.methods) {
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& run : m.runs) {
      std::vector<double> rec(run.recommended.data(),
                              run.recommended.data() + run.recommended.size());
      runs.push_back({{"seed", run.seed},
                      {"best_cost", run.best_cost},
                      {"experiments", run.experiments},
                      {"best_cost_by_experiment", run.best_cost_by_experiment},
                      {"suggest_seconds", run.suggest_seconds},
                      {"recommended", rec},
                      {"recommended_cost", run.recommended_cost}});
    }
    methods.push_back({{"name", m.name},
                       {"runs", runs},
                       {"mean_best_cost", m.mean_best_cost},
                       {"stderr_best_cost", m.stderr_best_cost},
                       {"mean_best_cost_by_experiment", m.mean_best_cost_by_experiment},
                       {"stderr_best_cost_by_experiment", m.stderr_best_cost_by_experiment},
                       {"mean_recommended_cost", m.recommended_cost.mean},
                       {"stderr_recommended_cost", m.recommended_cost.stderr_of_mean},
                       {"mean_experiments", m.pushes.mean}});
  }
  std::vector<int> seeds;
  for (int s = 0; s < r.config.seeds; ++s) seeds.push_back(s);
  const nlohmann::json minimum =
      std::isfinite(r.minimum) ? nlohmann::json(r.minimum) : nlohmann::json(nullptr);
  return {{"problem", r.problem},
          {"dim", r.dim},
          {"minimum", minimum},
          {"init", r.config.init},
          {"iters", r.config.iters},
          {"seeds", seeds},
          {"oracle_noise", r.config.oracle_noise},
          {"methods", methods}};
}

// Human summary on stderr, two tables of mean +- standard error. By duel: the best cost (the
// regret, cost - minimum, when the problem's minimum is known) every fifth iteration, the
// recommendation's noise-free cost (regret), the pushes run and the median suggest time. By push:
// the best after every fifth push from the end of the initial duels, up to the number of pushes
// every run of every method reached, so methods that spend two pushes a duel compare at equal cost.
void print_summary(const bench::BenchResult& r) {
  const bool regret = std::isfinite(r.minimum);
  const double shift = regret ? r.minimum : 0.0;
  const char* what = regret ? "regret" : "cost";
  auto cell = [](double mean, double se) { std::fprintf(stderr, "  %9.3f +- %6.3f", mean, se); };
  std::fprintf(stderr, "best %s by duel%s\n", what,
               regret ? (" (minimum " + std::to_string(r.minimum) + ")").c_str() : "");
  std::fprintf(stderr, "%-10s", "method");
  for (int k = 0; k <= r.config.iters; k += 5)
    std::fprintf(stderr, "  %19s", ("iter " + std::to_string(k)).c_str());
  std::fprintf(stderr, "  %19s  %7s  %12s\n", (std::string("recommended ") + what).c_str(),
               "pushes", "median s/duel");
  for (const auto& m : r.methods) {
    std::fprintf(stderr, "%-10s", m.name.c_str());
    for (int k = 0; k <= r.config.iters; k += 5)
      cell(m.mean_best_cost[k] - shift, m.stderr_best_cost[k]);
    cell(m.recommended_cost.mean - shift, m.recommended_cost.stderr_of_mean);
    std::vector<double> t;
    for (const auto& run : m.runs)
      t.insert(t.end(), run.suggest_seconds.begin(), run.suggest_seconds.end());
    std::sort(t.begin(), t.end());
    std::fprintf(stderr, "  %7.1f  %12.4f\n", m.pushes.mean, t.empty() ? 0.0 : t[t.size() / 2]);
  }
  // Pushes at the end of the initial duels (the same for every method) and the common reach.
  std::size_t first = std::numeric_limits<std::size_t>::max(), last = first;
  for (const auto& m : r.methods) {
    last = std::min(last, m.mean_best_cost_by_experiment.size());
    for (const auto& run : m.runs)
      first = std::min(first, static_cast<std::size_t>(run.experiments[0]));
  }
  if (first == 0 || first > last) return;
  std::vector<std::size_t> columns;
  for (std::size_t n = first; n <= last; n += 5) columns.push_back(n);
  if (columns.back() != last) columns.push_back(last);
  std::fprintf(stderr, "best %s by push\n%-10s", what, "method");
  for (std::size_t n : columns)
    std::fprintf(stderr, "  %19s", ("push " + std::to_string(n)).c_str());
  std::fprintf(stderr, "\n");
  for (const auto& m : r.methods) {
    std::fprintf(stderr, "%-10s", m.name.c_str());
    for (std::size_t n : columns)
      cell(m.mean_best_cost_by_experiment[n - 1] - shift, m.stderr_best_cost_by_experiment[n - 1]);
    std::fprintf(stderr, "\n");
  }
}

}  // namespace

int run_bench(int argc, char** argv) {
  bench::BenchConfig cfg;
  std::string json_file;
  bool have_problem = false, have_methods = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument(flag + ": missing value (or unknown flag)");
      const std::string v = argv[++i];
      if (flag == "--problem")
        cfg.problem = v, have_problem = true;
      else if (flag == "--methods")
        cfg.methods = split(v), have_methods = true;
      else if (flag == "--seeds")
        cfg.seeds = parse_int(flag, v);
      else if (flag == "--init")
        cfg.init = parse_int(flag, v);
      else if (flag == "--iters")
        cfg.iters = parse_int(flag, v);
      else if (flag == "--jobs")
        cfg.jobs = parse_int(flag, v);
      else if (flag == "--oracle-noise")
        cfg.oracle_noise = parse_double(flag, v);
      else if (flag == "--json")
        json_file = v;
      else if (flag == "--options") {
        nlohmann::json j;
        try {
          j = nlohmann::json::parse(v);
        } catch (const nlohmann::json::exception&) {
          throw std::invalid_argument("--options: not valid JSON");
        }
        cfg.options = engine::options_from_json(j, bench::contract_options());
      } else
        throw std::invalid_argument("unknown flag '" + flag + "'");
    }
    if (!have_problem) throw std::invalid_argument("--problem is required");
    if (!have_methods) throw std::invalid_argument("--methods is required");
    cfg.check();
  } catch (const std::invalid_argument& e) {
    std::cerr << "prefpush bench: " << e.what() << "\n";
    return 2;
  }
  const bench::BenchResult result =
      bench::run_bench(cfg, [](const std::string& s) { std::cerr << s << "\n"; });
  const std::string text = to_json(result).dump(1);
  if (json_file.empty()) {
    std::cout << text << "\n";
  } else {
    std::ofstream out(json_file);
    out << text << "\n";
    if (!out) {
      std::cerr << "prefpush bench: cannot write " << json_file << "\n";
      return 1;
    }
  }
  print_summary(result);
  return 0;
}

}  // namespace prefpush::cli
