// prefpush runner: a reference runner for backend "none" (a lab whose robot is driven by its own
// software): claims the pending pushes of the server's campaigns (experiments/{id}:claim), runs
// each on the robot cell (--rig FILE, or the loopback fakes with --fake-rig) and reports its cost
// terms, cost and trajectory (experiments/{id}:report). A push the safety monitor stops is
// reported failed with its reason (experiments/{id}:fail, logged by the server; the experiment is
// pending again), claimed again and run again after a reset, up to --attempts times; the report
// also counts the failed attempts (metrics.failed_attempts). A push given up is left pending,
// never claimed, so another runner (or a later run) can take it.
#include "analysis/campaign_analysis.hpp"
#include "cli/rig_option.hpp"  // Eigen (through the backend headers) before httplib.h

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/numbers.hpp"
#include "cli/stop_signals.hpp"

namespace prefpush::cli {
namespace {

using nlohmann::json;

struct RunnerOptions {
  std::string url, token_file, max_pushes = "0", idle_exit = "0", attempts = "3";
  std::optional<std::string> campaign, weights;
  std::optional<std::string> rig_file;
  bool fake_rig = false;
};

int run_runner(RunnerOptions& opt);

}  // namespace

Run add_runner(CLI::App& parent) {
  CLI::App* app = add_command(
      parent, "runner",
      "Reference runner for backend none: claims pending pushes, runs them on the robot cell, "
      "reports them.",
      "--url URL --token-file FILE (--fake-rig | --rig FILE) [options]");
  auto opt = std::make_shared<RunnerOptions>();
  app->add_option("--url", opt->url, "the server, e.g. http://127.0.0.1:8080")
      ->required()
      ->type_name("URL");
  app->add_option("--token-file", opt->token_file, "file whose first line is a bearer token")
      ->required()
      ->type_name("FILE");
  app->add_option("--rig", opt->rig_file, "the robot cell's rig file (JSON)")->type_name("FILE");
  app->add_flag("--fake-rig", opt->fake_rig,
                "run on loopback fakes started in this process (the block is put back before "
                "every push)")
      ->disable_flag_override();
  app->add_option("--campaign", opt->campaign,
                  "serve this campaign only (default: every active "
                  "backend-none campaign of four time constants)")
      ->type_name("ID");
  app->add_option("--max-pushes", opt->max_pushes, "exit after N reported pushes (0: never)")
      ->type_name("N");
  app->add_option("--idle-exit", opt->idle_exit,
                  "exit 0 after S seconds with nothing to claim (0: never)")
      ->type_name("S");
  app->add_option("--attempts", opt->attempts,
                  "runs of one push before giving up when the safety monitor stops it (3)")
      ->type_name("N");
  app->add_option("--weights", opt->weights,
                  "cost weights a1,a2,a3 of the reported cost (default: the first ones)")
      ->type_name("A1,A2,A3");
  return [opt] { return run_runner(*opt); };
}

namespace {

int runner_usage_error(const std::string& msg) {
  return cli::usage_error("runner", msg);
}

// stop's value when stdin closed while resets need confirming (signals give their number).
constexpr int kStdinClosed = -1;

// scheme://host[:port], as serve's banner prints it (a trailing slash is no path); httplib's
// client takes no path, and an unparsable address failed later as "cannot reach: Connection".
std::string server_address(const std::string& given) {
  std::string url = given;
  while (!url.empty() && url.back() == '/') url.pop_back();
  // An IPv6 address as httplib 0.11's client reads one: digits and colons only ([::1]).
  static const std::regex form(R"(^https?://(\[[0-9:]+\]|[A-Za-z0-9._-]+)(:([0-9]{1,5}))?$)");
  std::smatch m;
  const bool ok = std::regex_match(url, m, form) &&
                  (!m[3].matched || (std::stoi(m[3].str()) >= 1 && std::stoi(m[3].str()) <= 65535));
  if (!ok)
    throw std::invalid_argument(
        "--url: give the server as http://HOST:PORT (or https://), without a path, an IPv6 "
        "address only of digits ([::1]); got '" +
        given + "'");
  return url;
}

class Api {
 public:
  Api(const std::string& url, std::string token) : cli_(url), token_(std::move(token)) {
    cli_.set_read_timeout(60, 0);
    cli_.set_connection_timeout(5, 0);
  }
  std::pair<int, json> call(const std::string& method, const std::string& path,
                            const json* body = nullptr) {
    httplib::Headers h{{"Authorization", "Bearer " + token_}};
    httplib::Result r = method == "GET"
                            ? cli_.Get(path, h)
                            : cli_.Post(path, h, body ? body->dump() : "", "application/json");
    if (!r) throw std::runtime_error("cannot reach the server: " + httplib::to_string(r.error()));
    json answer = json::parse(r->body, nullptr, false);
    // Every answer of prefpush's API is a JSON object; anything else is another server at --url.
    if (!answer.is_object())
      throw std::runtime_error(method + " " + path + ": the answer (HTTP " +
                               std::to_string(r->status) +
                               ") is not a JSON object; is --url a prefpush server?");
    return {r->status, std::move(answer)};
  }

 private:
  httplib::Client cli_;
  std::string token_;
};

std::string message_of(const json& body) {
  if (body.is_object() && body.contains("error")) return body["error"].value("message", "?");
  return body.dump();
}

json trajectory_of(const std::string& text) {
  return text.empty() ? json::array() : json::parse(text);
}

// Starts that may fail (nothing moved) before the runner gives a push up.
constexpr int kMaxNotStarted = 20;

// One claimed push: run (again after a safety stop, up to `attempts`), then report.
bool run_one(Api& api, backends::RobotBackendEntry& robot, const json& e, int attempts,
             const hw::CostWeights& w, const std::atomic<int>& stop) {
  const std::int64_t id = e.at("id").get<std::int64_t>();
  const json& xs = e.at("x");
  if (!xs.is_array() || xs.size() != 4) {
    std::cerr << "prefpush runner: experiment " << id << " is not 4 time constants; skipped\n";
    return false;
  }
  Eigen::VectorXd x(4);
  for (int i = 0; i < 4; ++i) x[i] = xs[static_cast<std::size_t>(i)].get<double>();
  const std::string path = "/api/v1/experiments/" + std::to_string(id);
  // The server logs the failure and puts the push back to pending; `reclaim` takes it again.
  auto fail = [&](const std::string& reason, bool reclaim) {
    json body{{"reason", reason.substr(0, 500)}};
    auto [st, r] = api.call("POST", path + ":fail", &body);
    if (st != 200) {
      std::cerr << "prefpush runner: failure of experiment " << id << ": " << st << " "
                << message_of(r) << "\n";
      return false;
    }
    if (!reclaim) return true;
    auto [cst, cr] = api.call("POST", path + ":claim", nullptr);
    if (cst != 200)
      std::cerr << "prefpush runner: experiment " << id << " taken meanwhile: " << message_of(cr)
                << "\n";
    return cst == 200;
  };
  int failed = 0, not_started = 0;
  for (int attempt = 1; attempt <= attempts;) {
    backends::PushResult res;
    try {
      res = robot.run_for(e.at("campaign_id").get<std::int64_t>(), x,
                          static_cast<std::uint64_t>(e.value("seed", std::int64_t{0})), w);
    } catch (const std::runtime_error& ex) {
      if (stop) {
        fail("runner interrupted before the push started", false);
        return false;
      }
      // Nothing moved (links not ready, block off its start): try again after a pause; on a
      // real cell the next try waits for the operator's next reset anyway.
      std::cerr << "prefpush runner: experiment " << id << ": push did not start: " << ex.what()
                << "\n";
      if (++not_started >= kMaxNotStarted) {
        fail(std::string("push did not start: ") + ex.what(), false);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      continue;
    }
    ++attempt;
    if (stop && res.failed) {  // stopped by the signal: give it back, pending, to any runner
      fail("runner interrupted", false);
      return false;
    }
    if (res.failed) {
      ++failed;
      const std::string reason = "stopped for safety: " + res.error.value_or("?");
      const bool again = attempt <= attempts;
      std::cerr << "prefpush runner: experiment " << id << ": run " << failed << " " << reason
                << (again ? "; run again" : "") << "\n";
      if (!fail(reason, again)) return false;
      continue;
    }
    if (!res.terms) {
      std::cerr << "prefpush runner: experiment " << id << ": " << res.error.value_or(res.status)
                << "\n";
      return false;
    }
    json body{{"cost", w.total(*res.terms)},
              {"cost_terms", {{"j1", res.terms->j1}, {"j2", res.terms->j2}, {"j3", res.terms->j3}}},
              {"metrics",
               {{"steps", res.steps.value_or(0)},
                {"success", res.status == "success" ? 1 : 0},
                {"failed_attempts", failed}}},
              {"trajectory", trajectory_of(res.trajectory_json.value_or(""))}};
    auto [st, r] = api.call("POST", "/api/v1/experiments/" + std::to_string(id) + ":report", &body);
    if (st != 200) {
      std::cerr << "prefpush runner: report of experiment " << id << ": " << st << " "
                << message_of(r) << "\n";
      return false;
    }
    std::cerr << "prefpush runner: experiment " << id << ": " << res.status << " in "
              << res.steps.value_or(0) << " steps, cost " << body["cost"].get<double>()
              << (failed ? " after " + std::to_string(failed) + " failed attempt(s)" : "") << "\n";
    return true;
  }
  std::cerr << "prefpush runner: experiment " << id << ": " << failed
            << " attempts stopped for safety, " << not_started
            << " did not start; left pending for another run (check the cell)\n";
  return false;
}

int run_runner(RunnerOptions& opt) {
  int max_pushes = 0, attempts = 3;
  double idle_exit = 0;
  std::optional<std::int64_t> only;
  hw::CostWeights w = hw::CostWeights::initial();
  try {
    max_pushes = parse_integer<int>(opt.max_pushes, "--max-pushes", 0, 1 << 30);
    attempts = parse_integer<int>(opt.attempts, "--attempts", 1, 100);
    idle_exit = parse_number(opt.idle_exit, "--idle-exit");
    if (idle_exit < 0) throw std::invalid_argument("--idle-exit: must be >= 0");
    // Given but empty is an error, not the default ("--campaign ''" served every campaign).
    if (opt.campaign) only = parse_integer<std::int64_t>(*opt.campaign, "--campaign", 1, INT64_MAX);
    if (opt.weights) w = analysis::parse_weights_text(*opt.weights, "--weights");
  } catch (const std::invalid_argument& e) {
    return runner_usage_error(e.what());
  }
  std::string url;
  try {
    url = server_address(opt.url);
  } catch (const std::invalid_argument& e) {
    return runner_usage_error(e.what());
  }
  if (!opt.fake_rig && !opt.rig_file) return runner_usage_error("give --fake-rig or --rig FILE");
  std::string token;
  {
    std::ifstream f(opt.token_file);
    if (!f) return runner_usage_error("--token-file: cannot read " + opt.token_file);
    std::getline(f, token);
    while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
    if (token.empty())
      return runner_usage_error("--token-file: no token on the first line of " + opt.token_file);
  }
  // Shared with the operator's thread, which is detached (it may block on stdin for good).
  std::shared_ptr<backends::RobotBackendEntry> robot;
  // Ctrl-C or SIGTERM: stop the push, hand its claim back (:fail) and exit; a claim kept by a
  // runner that is gone held its push from every other runner. Blocked before the robot's threads.
  StopSignals signals;
  const auto stop_flag = std::make_shared<std::atomic<int>>(0);
  std::atomic<int>& stop = *stop_flag;
  try {
    robot = make_robot(opt.rig_file, opt.fake_rig, /*auto_reset=*/true);
  } catch (const std::invalid_argument& e) {
    return runner_usage_error(e.what());
  }
  signals.on_signal([&](int sig) {
    std::cerr << "prefpush runner: signal " << sig << ", stopping\n";
    stop = sig;
    robot->abort("runner interrupted");
  });
  std::cerr << "prefpush runner: " << describe_robot(*robot, opt.rig_file, opt.fake_rig) << "\n";
  // On a real cell the operator confirms each reset on stdin.
  std::thread operator_thread;
  if (robot->rig().require_reset_confirmation) {
    std::cerr << "prefpush runner: put the block at its start pose and press Enter before each "
                 "push\n";
    operator_thread = std::thread([robot, stop_flag] {
      std::string line;
      while (std::getline(std::cin, line)) robot->confirm_reset();
      // Without stdin no reset can ever be confirmed: the runner stops, and a push that waits
      // for its reset is cancelled (it would wait for good with its claim held); a push under
      // way runs to its end. (Polled: the push may reach its wait after stdin closed.)
      int none = 0;
      stop_flag->compare_exchange_strong(none, kStdinClosed);
      for (;;) {
        if (const auto live = robot->live_state(); live && live->phase == "waiting_for_reset")
          robot->abort("standard input closed: no reset can be confirmed");
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
    operator_thread.detach();
  }
  Api api(url, token);
  int reported = 0;
  if (only) {  // a campaign the runner can never serve is an error, not an idle wait
    auto [st, list] = api.call("GET", "/api/v1/campaigns");
    if (st != 200) {
      std::cerr << "prefpush runner: campaigns: " << st << " " << message_of(list) << "\n";
      return 1;
    }
    const json campaigns = list.value("campaigns", json::array());  // found points into it
    const json* found = nullptr;
    for (const auto& c : campaigns)
      if (c.value("id", std::int64_t{0}) == *only) found = &c;
    if (!found)
      return runner_usage_error("--campaign " + std::to_string(*only) + ": no such campaign");
    if (found->value("backend", "") != "none")
      return runner_usage_error("--campaign " + std::to_string(*only) + ": its backend is " +
                                found->value("backend", "?") +
                                "; the runner runs the pushes of backend none campaigns");
  }
  auto idle_since = std::chrono::steady_clock::now();
  try {  // a JSON object of other fields than the API's: another server at --url
    while (!stop && (max_pushes == 0 || reported < max_pushes)) {
      bool worked = false;
      auto [st, list] = api.call("GET", "/api/v1/campaigns");
      if (st != 200) {
        std::cerr << "prefpush runner: campaigns: " << st << " " << message_of(list) << "\n";
        return 1;
      }
      for (const auto& c : list.value("campaigns", json::array())) {
        if (!c.contains("backend") || c["backend"] != "none" || c.value("status", "") != "active")
          continue;
        const std::int64_t cid = c.at("id").get<std::int64_t>();
        if (only && cid != *only) continue;
        auto [se, exps] =
            api.call("GET", "/api/v1/campaigns/" + std::to_string(cid) + "/experiments");
        if (se != 200) continue;
        for (const auto& e : exps.value("experiments", json::array())) {
          if (stop) break;
          if (e.value("status", "") != "pending") continue;
          // Only pushes of four time constants, checked before the claim (a claim is kept).
          if (!e.contains("x") || !e["x"].is_array() || e["x"].size() != 4) continue;
          const std::string eid = std::to_string(e.at("id").get<std::int64_t>());
          auto [sc, claimed] = api.call("POST", "/api/v1/experiments/" + eid + ":claim");
          if (sc != 200) continue;  // another runner took it
          worked = true;
          if (run_one(api, *robot, claimed, attempts, w, stop)) ++reported;
          if (max_pushes && reported >= max_pushes) break;
        }
        if (stop || (max_pushes && reported >= max_pushes)) break;
      }
      if (worked) {
        idle_since = std::chrono::steady_clock::now();
        continue;
      }
      if (idle_exit > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - idle_since).count() >
              idle_exit)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("unexpected answer from the server: ") + e.what());
  }
  signals.close();
  std::cout << json{{"reported", reported}}.dump() << "\n";
  if (stop == kStdinClosed) {
    std::cerr << "prefpush runner: standard input closed: no reset can be confirmed, stopped\n";
    return 1;
  }
  return stop ? 128 + stop : 0;
}

}  // namespace
}  // namespace prefpush::cli
