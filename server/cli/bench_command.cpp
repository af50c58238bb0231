// prefpush bench: the simulated-oracle comparison of methods (architecture.md, CLI contract).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli/bench/bench_runner.hpp"
#include "cli/commands.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::cli {
namespace {

constexpr const char* kUsage =
    "usage: prefpush bench --problem P --methods M1,M2 --seeds N --init K --iters T\n"
    "                      [--json FILE] [--jobs N] [--oracle-noise S] [--options JSON]\n"
    "  --problem       pusher, pusher-refined, forrester, branin, hartmann3, hartmann6, ackley4, "
    "levy4\n"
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
                      {"suggest_seconds", run.suggest_seconds},
                      {"recommended", rec},
                      {"recommended_cost", run.recommended_cost}});
    }
    methods.push_back({{"name", m.name},
                       {"runs", runs},
                       {"mean_best_cost", m.mean_best_cost},
                       {"stderr_best_cost", m.stderr_best_cost}});
  }
  std::vector<int> seeds;
  for (int s = 0; s < r.config.seeds; ++s) seeds.push_back(s);
  return {{"problem", r.problem},    {"dim", r.dim},   {"init", r.config.init},
          {"iters", r.config.iters}, {"seeds", seeds}, {"oracle_noise", r.config.oracle_noise},
          {"methods", methods}};
}

// Human summary on stderr: mean +- standard error of best_cost at every fifth iteration, and the
// median suggest time.
void print_summary(const bench::BenchResult& r) {
  std::fprintf(stderr, "%-10s", "method");
  for (int k = 0; k <= r.config.iters; k += 5)
    std::fprintf(stderr, "  %19s", ("iter " + std::to_string(k)).c_str());
  std::fprintf(stderr, "  %12s\n", "median s/duel");
  for (const auto& m : r.methods) {
    std::fprintf(stderr, "%-10s", m.name.c_str());
    for (int k = 0; k <= r.config.iters; k += 5)
      std::fprintf(stderr, "  %9.3f +- %6.3f", m.mean_best_cost[k], m.stderr_best_cost[k]);
    std::vector<double> t;
    for (const auto& run : m.runs)
      t.insert(t.end(), run.suggest_seconds.begin(), run.suggest_seconds.end());
    std::sort(t.begin(), t.end());
    std::fprintf(stderr, "  %12.4f\n", t.empty() ? 0.0 : t[t.size() / 2]);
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
