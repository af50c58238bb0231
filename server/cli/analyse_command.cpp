// prefpush analyse / learn-cost: the analysis of issue 12 from a database file, without a server.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "analysis/campaign_analysis.hpp"
#include "campaign/analysis.hpp"
#include "campaign/errors.hpp"
#include "cli/commands.hpp"
#include "cli/numbers.hpp"
#include "cli/output_files.hpp"
#include "http/analysis_view.hpp"
#include "report/analysis_report.hpp"
#include "serialise/learned_cost_json.hpp"
#include "store/store.hpp"

namespace prefpush::cli {
namespace {

struct AnalyseOptions {
  std::string db, campaign, weights, folds = "5", experts, json_file, report_file, bo_budget,
                                     bo_seeds = "5", bo_method = "bo-ei";
};
struct LearnOptions {
  std::string db, experts, out;
  std::vector<std::string> campaigns;
};

store::ExpertRow cli_caller() {
  store::ExpertRow e;
  e.name = "cli";
  e.role = "admin";
  return e;
}

// The file must exist and be prefpush's: opening a missing one would create an empty database,
// and opening another program's would add prefpush's tables to it.
void check_db(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw std::invalid_argument("--db: '" + path + "' is a folder, not a database file");
  if (!std::filesystem::is_regular_file(path))
    throw std::invalid_argument("--db: no database file '" + path + "'");
  if (!store::holds_prefpush_schema(path))
    throw std::invalid_argument("--db: '" + path + "' is not a prefpush database");
}

// Each step of the run on stderr as it begins: a campaign of a few hundred duels takes minutes.
analysis::Watch stderr_progress() {
  return {{}, [](const analysis::Step& step) {
            static const std::pair<const char*, const char*> kNames[] = {
                {"learned cost", "learned cost: fit"},
                {"experts", "each expert against the others: fit"},
                {"bo", "BO on the learned cost: seed"}};
            const char* name = step.stage.c_str();
            for (const auto& [stage, text] : kNames)
              if (step.stage == stage) name = text;
            std::cerr << "prefpush analyse: " << name << " " << step.index << " of " << step.count
                      << "\n";
          }};
}

bool write_text(const std::string& file, const std::string& text, const char* who) {
  if (write_whole_file(file, text + "\n")) return true;
  std::cerr << "prefpush " << who << ": cannot write " << file << "\n";
  return false;
}

int run_analyse(const AnalyseOptions& o, const CLI::App& app) {
  analysis::AnalysisRequest req;
  std::int64_t id = 0;
  std::optional<analysis::BoSettings> bo;
  try {
    check_db(o.db);
    id = parse_integer<std::int64_t>(o.campaign, "--campaign", 1, INT64_MAX);
    if (app.count("--weights")) req.weights = analysis::parse_weights_text(o.weights, "--weights");
    if (app.count("--experts")) req.experts = analysis::parse_ids_text(o.experts, "--experts");
    req.folds = parse_integer<int>(o.folds, "--folds");
    req.check();
    if (app.count("--bo-budget")) {
      analysis::BoSettings s;
      s.budget = parse_integer<int>(o.bo_budget, "--bo-budget");
      s.seeds = parse_integer<int>(o.bo_seeds, "--bo-seeds");
      s.method = o.bo_method;
      s.check();
      bo = s;
    } else if (app.count("--bo-seeds") || app.count("--bo-method")) {
      throw std::invalid_argument("--bo-seeds/--bo-method: need --bo-budget N");
    }
    check_outputs(app, {{"--json", o.json_file}, {"--report", o.report_file}}, {{"--db", o.db}});
  } catch (const std::invalid_argument& e) {
    return usage_error("analyse", e.what());
  }
  store::Store store(o.db);
  const backends::Registry registry = backends::default_registry();
  campaign::Analyses analyses(store, registry);
  nlohmann::json j;
  try {
    if (bo) {
      const auto r = analyses.bo(cli_caller(), id, req, *bo, stderr_progress());
      j = http::analysis_view(r.analysis, r.push);
    } else {
      j = http::analysis_view(analyses.analyse(cli_caller(), id, req, stderr_progress()));
    }
  } catch (const campaign::DomainError& e) {
    std::cerr << "prefpush analyse: " << e.what() << "\n";
    return e.kind() == campaign::ErrorKind::invalid ? 2 : 1;
  }
  const std::string text = j.dump(1);
  if (o.json_file.empty())
    std::cout << text << "\n";
  else if (!write_text(o.json_file, text, "analyse"))
    return 1;
  // report = f(the JSON above), the same function as for GET .../analysis.
  if (!o.report_file.empty() &&
      !write_text(o.report_file, report::analysis_report_html(j), "analyse"))
    return 1;
  std::cerr << "campaign " << id << ": " << j["duels"] << " voted duels\n";
  auto line = [](const char* what, const nlohmann::json& x, const char* key) {
    std::cerr << "  " << what << ": " << (x.is_null() || x[key].is_null() ? "n/a" : x[key].dump())
              << "\n";
  };
  line("designed cost share", j["designed"], "share");
  line("fitted linear share (in sample)", j["fitted_linear"], "share");
  line("fitted linear share (held out)", j["fitted_linear"], "heldout_share");
  line("learned cost share (in sample)", j["learned"], "in_sample_share");
  line("learned cost share (held out)", j["learned"], "heldout_share");
  if (j.contains("bo"))
    std::cerr << "  BO on the learned cost: optimum " << j["bo"]["optimum"]["learned_cost"]
              << " at " << j["bo"]["optimum"]["params"] << "\n";
  return 0;
}

int run_learn(const LearnOptions& o, const CLI::App& app) {
  std::vector<std::int64_t> ids, experts;
  try {
    check_db(o.db);
    for (const auto& c : o.campaigns) {
      ids.push_back(parse_integer<std::int64_t>(c, "--campaign", 1, INT64_MAX));
      if (std::count(ids.begin(), ids.end(), ids.back()) > 1)  // its votes would count twice
        throw std::invalid_argument("--campaign: " + c + " is given twice");
    }
    if (app.count("--experts")) experts = analysis::parse_ids_text(o.experts, "--experts");
    check_outputs(app, {{"--out", o.out}}, {{"--db", o.db}});
  } catch (const std::invalid_argument& e) {
    return usage_error("learn-cost", e.what());
  }
  store::Store store(o.db);
  engine::Space space;
  std::vector<engine::Comparison> comps;
  try {
    for (std::size_t k = 0; k < ids.size(); ++k) {
      auto d = store.read([&](store::Repo& r) {
        return campaign::load_dataset(r, campaign::load_campaign(r, ids[k]));
      });
      if (k == 0) {
        space = d->space;
      } else {
        bool same = d->space.dim() == space.dim();
        for (int i = 0; same && i < space.dim(); ++i)
          same = d->space.params[i].name == space.params[i].name &&
                 d->space.params[i].low == space.params[i].low &&
                 d->space.params[i].high == space.params[i].high;
        if (!same)
          throw campaign::invalid("campaign " + std::to_string(ids[k]) +
                                  " has another parameter space than campaign " +
                                  std::to_string(ids[0]));
      }
      std::vector<const analysis::Vote*> votes;
      if (experts.empty()) {
        votes = analysis::select_votes(*d, {});
      } else {
        for (const auto& v : d->votes)
          if (std::find(experts.begin(), experts.end(), v.expert_id) != experts.end())
            votes.push_back(&v);
      }
      for (const auto* v : votes) comps.push_back(analysis::comparison(*d, *v));
    }
    if (comps.empty()) throw campaign::invalid("no active votes to learn a cost from");
  } catch (const campaign::DomainError& e) {
    std::cerr << "prefpush learn-cost: " << e.what() << "\n";
    return e.kind() == campaign::ErrorKind::invalid ? 2 : 1;
  }
  engine::LearnedCostOptions lo;
  lo.seed = static_cast<std::uint64_t>(ids[0]);
  std::cerr << "prefpush learn-cost: fitting on " << comps.size() << " votes\n";
  const engine::LearnedCost cost = engine::fit_learned_cost(space, comps, lo);
  if (!write_text(o.out, engine::to_json(cost).dump(1), "learn-cost")) return 1;
  std::cerr << "learned cost from " << comps.size() << " votes written to " << o.out
            << " (outputscale " << cost.kernel().outputscale << ")\n";
  return 0;
}

}  // namespace

Run add_analyse(CLI::App& parent) {
  CLI::App* app = add_command(
      parent, "analyse",
      "Consistency of a campaign's votes with a designed, a fitted linear and a learned cost.",
      "--db FILE --campaign ID [--weights A1,A2,A3] [--json OUT] [--report FILE.html] "
      "[--bo-budget N --bo-seeds N]");
  auto opt = std::make_shared<AnalyseOptions>();
  app->add_option("--db", opt->db, "SQLite file of the server")->required()->type_name("FILE");
  app->add_option("--campaign", opt->campaign, "campaign id")->required()->type_name("ID");
  app->add_option("--weights", opt->weights, "designed cost weights (default: the campaign's)")
      ->type_name("A1,A2,A3");
  app->add_option("--folds", opt->folds, "k of the k-fold held-out prediction (default 5)")
      ->type_name("K");
  app->add_option("--experts", opt->experts,
                  "analyse every vote of these experts (default: the campaign's own votes)")
      ->type_name("ID1,ID2");
  app->add_option("--json", opt->json_file, "write the JSON to OUT instead of stdout")
      ->type_name("OUT");
  app->add_option("--report", opt->report_file,
                  "also write a self-contained HTML report of the analysis (charts, tables)")
      ->type_name("FILE.html");
  app->add_option("--bo-budget", opt->bo_budget, "run BO on the learned cost: N evaluations")
      ->type_name("N");
  app->add_option("--bo-seeds", opt->bo_seeds, "BO seeds (default 5)")->type_name("N");
  app->add_option("--bo-method", opt->bo_method, "method of the BO run (default bo-ei)")
      ->type_name("M");
  return [opt, app] { return run_analyse(*opt, *app); };
}

Run add_learn_cost(CLI::App& parent) {
  CLI::App* app = add_command(
      parent, "learn-cost",
      "Fits the preference GP on the votes of one or more campaigns and saves it as a cost.",
      "--db FILE --campaign ID [--campaign ID2 ...] [--experts ID1,ID2] --out model.json");
  auto opt = std::make_shared<LearnOptions>();
  app->add_option("--db", opt->db, "SQLite file of the server")->required()->type_name("FILE");
  app->add_option("--campaign", opt->campaigns, "campaign id (repeat for several)")
      ->required()
      ->type_name("ID");
  app->add_option("--experts", opt->experts,
                  "every vote of these experts (default: each campaign's own votes)")
      ->type_name("ID1,ID2");
  app->add_option("--out", opt->out, "the learned cost (bench: --problem learned:FILE)")
      ->required()
      ->type_name("FILE");
  return [opt, app] { return run_learn(*opt, *app); };
}

}  // namespace prefpush::cli
