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
#include "cli/numbers.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::cli {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// The command line as given; converted after the parse by the parsers of cli/numbers.hpp.
struct BenchOptions {
  std::string problem, methods, seeds = "0", init = "-1", iters = "-1", jobs = "1";
  std::string oracle_noise = "0", options, json_file;
};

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

int run_bench(const BenchOptions& opt, const CLI::App& app);

}  // namespace

Run add_bench(CLI::App& parent) {
  CLI::App* app =
      add_command(parent, "bench", "Compares methods on a simulated oracle (JSON result).",
                  "--problem P --methods M1,M2 --seeds N --init K --iters T [options]");
  auto opt = std::make_shared<BenchOptions>();
  // One option a line, in the order of the help.
  app->add_option("--problem", opt->problem,
                  "pusher, pusher-refined, forrester, branin, hartmann3, hartmann6, ackley4, levy4")
      ->required()
      ->type_name("P");
  app->add_option("--methods", opt->methods,
                  "comma-separated: random, bo-ei, la-ei, ep-muc, eubo, ... (see the README)")
      ->required()
      ->type_name("M1,M2");
  app->add_option("--seeds", opt->seeds, "seeds 0..N-1 (the same for every method)")
      ->type_name("N");
  app->add_option("--init", opt->init,
                  "K random initial duels (2K uniform points; other designs: --options "
                  "'{\"initial_design\": \"knockout\"}' (K + 1 points) or \"halton\")")
      ->type_name("K");
  app->add_option("--iters", opt->iters, "T duels chosen by the method")->type_name("T");
  app->add_option("--json", opt->json_file, "write the JSON result to FILE instead of stdout")
      ->type_name("FILE");
  app->add_option("--jobs", opt->jobs,
                  "run (method, seed) pairs on N threads; results do not depend on N")
      ->type_name("N");
  app->add_option("--oracle-noise", opt->oracle_noise,
                  "probit noise of scale S on the cost difference (a noisy expert)")
      ->type_name("S");
  app->add_option("--options", opt->options, "method options, e.g. '{\"refit_every\": 5}'")
      ->type_name("JSON");
  return [opt, app] { return run_bench(*opt, *app); };
}

namespace {

int run_bench(const BenchOptions& opt, const CLI::App& app) {
  bench::BenchConfig cfg;
  const std::string& json_file = opt.json_file;
  try {
    cfg.problem = opt.problem;
    cfg.methods = split(opt.methods);
    if (app.count("--seeds")) cfg.seeds = parse_integer<int>(opt.seeds, "--seeds");
    if (app.count("--init")) cfg.init = parse_integer<int>(opt.init, "--init");
    if (app.count("--iters")) cfg.iters = parse_integer<int>(opt.iters, "--iters");
    if (app.count("--jobs")) cfg.jobs = parse_integer<int>(opt.jobs, "--jobs");
    if (app.count("--oracle-noise"))
      cfg.oracle_noise = parse_number(opt.oracle_noise, "--oracle-noise");
    if (app.count("--options")) {
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(opt.options);
      } catch (const nlohmann::json::exception&) {
        throw std::invalid_argument("--options: not valid JSON");
      }
      cfg.options = engine::options_from_json(j, bench::contract_options());
    }
    cfg.check();
  } catch (const std::invalid_argument& e) {
    return usage_error("bench", e.what());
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

}  // namespace
}  // namespace prefpush::cli
