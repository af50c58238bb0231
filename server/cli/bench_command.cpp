// prefpush bench: the simulated-oracle comparison of methods (architecture.md, CLI contract).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli/bench/bench_runner.hpp"
#include "cli/commands.hpp"
#include "cli/numbers.hpp"
#include "cli/output_files.hpp"
#include "cli/stop_signals.hpp"
#include "report/bench_report.hpp"
#include "serialise/json_vectors.hpp"
#include "serialise/optimizer_json.hpp"
#include "strict_json.hpp"

namespace prefpush::cli {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  if (!s.empty() && s.back() == ',') out.emplace_back();  // "random," is a typo, not one method
  return out;
}

// The command line as given; converted after the parse by the parsers of cli/numbers.hpp.
struct BenchOptions {
  std::string problem, methods, seeds = "0", init = "-1", iters = "-1", jobs = "1";
  std::string oracle_noise = "0", options, json_file, report_file, oracle = "cost",
              oracle_flip = "0.1";
};

nlohmann::json to_json(const bench::BenchResult& r) {
  using engine::json_vectors::array_of;
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& m : r.methods) {
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& run : m.runs) {
      nlohmann::json duels = nlohmann::json::array();
      for (const auto& d : run.duels)
        duels.push_back({{"a", array_of(d.a)},
                         {"b", array_of(d.b)},
                         {"cost_a", d.cost_a},
                         {"cost_b", d.cost_b},
                         {"a_is_new", d.a_is_new},
                         {"b_is_new", d.b_is_new},
                         {"outcome", engine::to_string(d.outcome)},
                         {"by_method", d.by_method}});
      runs.push_back({{"seed", run.seed},
                      {"duels", duels},
                      {"best_cost", run.best_cost},
                      {"experiments", run.experiments},
                      {"best_cost_by_experiment", run.best_cost_by_experiment},
                      {"suggest_seconds", run.suggest_seconds},
                      {"recommended", array_of(run.recommended)},
                      {"recommended_cost", run.recommended_cost},
                      {"best_push", array_of(run.best_push)},
                      {"best_push_cost", run.best_push_cost},
                      {"lengthscales", array_of(run.lengthscales)},
                      {"outputscale", run.outputscale},
                      {"method_pushes", run.method_pushes},
                      {"pushes_on_a_face", run.pushes_on_a_face}});
    }
    methods.push_back({{"name", m.name},
                       {"runs", runs},
                       {"mean_best_cost", m.mean_best_cost},
                       {"stderr_best_cost", m.stderr_best_cost},
                       {"mean_best_cost_by_experiment", m.mean_best_cost_by_experiment},
                       {"stderr_best_cost_by_experiment", m.stderr_best_cost_by_experiment},
                       {"mean_recommended_cost", m.recommended_cost.mean},
                       {"stderr_recommended_cost", m.recommended_cost.stderr_of_mean},
                       {"mean_best_push_cost", m.best_push_cost.mean},
                       {"stderr_best_push_cost", m.best_push_cost.stderr_of_mean},
                       {"mean_experiments", m.pushes.mean},
                       {"share_on_a_face", m.share_on_a_face}});
  }
  const nlohmann::json minimum =
      std::isfinite(r.minimum) ? nlohmann::json(r.minimum) : nlohmann::json(nullptr);
  return {{"problem", r.problem},
          {"dim", r.dim},
          {"minimum", minimum},
          {"init", r.config.init},
          {"iters", r.config.iters},
          {"seeds", r.seeds},
          {"interrupted", r.interrupted},
          {"seeds_requested", r.config.seeds},
          {"oracle_noise", r.config.oracle_noise},
          {"cost_range", r.cost_range > 0 ? nlohmann::json(r.cost_range) : nlohmann::json(nullptr)},
          {"oracle", r.config.oracle},
          {"oracle_flip", r.config.oracle == "lexicographic" ? nlohmann::json(r.config.oracle_flip)
                                                             : nlohmann::json(nullptr)},
          {"options", engine::options_to_json(r.config.options)},
          {"methods", methods}};
}

// Human summary on stderr, two tables of mean +- standard error. By duel: the best cost (the
// regret, cost - minimum, when the problem's minimum is known) every fifth iteration, the
// noise-free cost (regret) of the best push and of the recommendation, the pushes run and the
// median suggest time. By push:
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
  std::fprintf(stderr, "  %19s  %19s  %7s  %12s  %9s\n", (std::string("best push ") + what).c_str(),
               (std::string("recommended ") + what).c_str(), "pushes", "median s/duel",
               "on a face");
  for (const auto& m : r.methods) {
    std::fprintf(stderr, "%-10s", m.name.c_str());
    for (int k = 0; k <= r.config.iters; k += 5)
      cell(m.mean_best_cost[k] - shift, m.stderr_best_cost[k]);
    cell(m.best_push_cost.mean - shift, m.best_push_cost.stderr_of_mean);
    cell(m.recommended_cost.mean - shift, m.recommended_cost.stderr_of_mean);
    std::vector<double> t;
    for (const auto& run : m.runs)
      t.insert(t.end(), run.suggest_seconds.begin(), run.suggest_seconds.end());
    std::sort(t.begin(), t.end());
    std::fprintf(stderr, "  %7.1f  %12.4f  %8.0f%%\n", m.pushes.mean,
                 t.empty() ? 0.0 : t[t.size() / 2], 100 * m.share_on_a_face);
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

int run_bench(const BenchOptions& opt, const CLI::App& app);

}  // namespace

Run add_bench(CLI::App& parent) {
  CLI::App* app =
      add_command(parent, "bench", "Compares methods on a simulated oracle (JSON result).",
                  "--problem P --methods M1,M2 --seeds N --init K --iters T [options]");
  auto opt = std::make_shared<BenchOptions>();
  const bench::BenchConfig defaults;  // what a run without the flag uses, shown in the help
  const auto with_default = [](const std::string& what, const auto& value) {
    std::ostringstream s;
    s << what << " (default " << value << ")";
    return s.str();
  };
  // One option a line, in the order of the help.
  app->add_option(
         "--problem", opt->problem,
         "pusher, pusher-refined, forrester, branin, hartmann3, hartmann6, ackley4, levy4, "
         "rosenbrock4, camel, styblinski3, styblinski6, griewank6, goldstein, shekel4, "
         "michalewicz2, learned:FILE (a cost saved by "
         "learn-cost)")
      ->required()
      ->type_name("P");
  app->add_option("--methods", opt->methods,
                  "comma-separated: random, bo-ei, la-ei, ep-muc, eubo, ... (see the README)")
      ->required()
      ->type_name("M1,M2");
  app->add_option("--seeds", opt->seeds,
                  with_default("seeds 0..N-1 (the same for every method)", defaults.seeds))
      ->type_name("N");
  app->add_option(
         "--init", opt->init,
         with_default("K random initial duels (2K uniform points; other designs: --options "
                      "'{\"initial_design\": \"knockout\"}' (K + 1 points) or "
                      "\"halton\")",
                      defaults.init))
      ->type_name("K");
  app->add_option("--iters", opt->iters,
                  with_default("T duels chosen by the method", defaults.iters))
      ->type_name("T");
  app->add_option("--json", opt->json_file, "write the JSON result to FILE instead of stdout")
      ->type_name("FILE");
  app->add_option("--report", opt->report_file,
                  "also write an HTML report (best so far by duel and by push, mean +- s.e.)")
      ->type_name("FILE.html");
  app->add_option("--jobs", opt->jobs,
                  with_default("run (method, seed) pairs on N threads; results do not depend on N",
                               defaults.jobs))
      ->type_name("N");
  app->add_option("--oracle-noise", opt->oracle_noise,
                  with_default("probit noise of scale S on the cost difference (a noisy expert); "
                               "S% is a share of the cost's range over the box",
                               defaults.oracle_noise))
      ->type_name("S");
  app->add_option("--oracle", opt->oracle,
                  with_default("cost (prefers the lower cost) or lexicographic (pusher: goal, then "
                               "smoothness, then time; see analysis/simulated_expert.hpp)",
                               defaults.oracle))
      ->type_name("O");
  app->add_option("--oracle-flip", opt->oracle_flip,
                  with_default("lexicographic oracle: probability of reversing an answer",
                               defaults.oracle_flip))
      ->type_name("P");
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
    if (app.count("--oracle-noise")) {
      std::string noise = opt.oracle_noise;
      cfg.oracle_noise_of_range = !noise.empty() && noise.back() == '%';
      if (cfg.oracle_noise_of_range) noise.pop_back();
      cfg.oracle_noise = parse_number(noise, "--oracle-noise");
      if (cfg.oracle_noise_of_range) cfg.oracle_noise /= 100;
    }
    cfg.oracle = opt.oracle;
    if (app.count("--oracle-flip")) {
      if (opt.oracle != "lexicographic")  // the cost oracle has no flips: it was ignored
        throw std::invalid_argument("--oracle-flip: only with --oracle lexicographic");
      cfg.oracle_flip = parse_number(opt.oracle_flip, "--oracle-flip");
    }
    if (app.count("--options")) {
      nlohmann::json j;
      try {
        j = parse_json_refusing_duplicate_keys(opt.options);
      } catch (const nlohmann::json::out_of_range&) {  // 1e400 was "not valid JSON"
        throw std::invalid_argument("--options: a number too large for a double");
      } catch (const nlohmann::json::exception&) {
        throw std::invalid_argument("--options: not valid JSON");
      } catch (const RefusedJson& e) {
        throw std::invalid_argument(std::string("--options: ") + e.what());
      }
      if (j.is_object() && j.contains("initial_random_duels"))  // it was overwritten silently
        throw std::invalid_argument("--options: initial_random_duels is set by --init");
      cfg.options = engine::options_from_json(j, bench::contract_options());
    }
    cfg.check();
    check_outputs(app, {{"--json", json_file}, {"--report", opt.report_file}},
                  {{"--problem", bench::learned_cost_file(opt.problem)}});
  } catch (const std::invalid_argument& e) {
    return usage_error("bench", e.what());
  }
  // Ctrl-C or SIGTERM: no run starts, the runs going are dropped, and the seeds every method
  // finished are written as usual (marked interrupted); the exit code is 128 + the signal.
  std::atomic<bool> stop{false};  // before `signals`: its handler uses these to the end
  std::atomic<int> signal_number{0};
  StopSignals signals;
  signals.on_signal(StopSignals::second_signal_exits, [&](int sig) {
    std::cerr << "prefpush bench: signal " << sig
              << ", stopping: the runs going are dropped, the seeds finished are kept (a second "
                 "signal ends it at once)\n";
    signal_number = sig;
    stop = true;
  });
  bench::BenchResult result;
  try {
    result = bench::run_bench(
        cfg, [](const std::string& s) { std::cerr << s << "\n"; }, &stop);
  } catch (const bench::BenchStopped& e) {
    signals.close();
    std::cerr << "prefpush bench: " << e.what() << "; nothing written\n";
    return 128 + signal_number;
  }
  signals.close();
  const nlohmann::json json = to_json(result);
  const std::string text = json.dump(1);
  if (json_file.empty()) {
    std::cout << text << "\n";
  } else if (!write_whole_file(json_file, text + "\n")) {
    std::cerr << "prefpush bench: cannot write " << json_file << "\n";
    return 1;
  }
  if (!opt.report_file.empty() &&
      !write_whole_file(opt.report_file, report::bench_report_html(json))) {
    std::cerr << "prefpush bench: cannot write " << opt.report_file << "\n";
    return 1;
  }
  print_summary(result);
  if (result.interrupted) {
    std::cerr << "prefpush bench: interrupted: " << result.seeds.size() << " of " << cfg.seeds
              << " seeds written\n";
    return 128 + signal_number;
  }
  return 0;
}

}  // namespace
}  // namespace prefpush::cli
