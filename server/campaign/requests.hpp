#pragma once
// What clients ask of the campaign service, as typed values. The HTTP layer parses JSON into them
// (http/request_parsing.cpp); check() validates what can be validated without the store and
// throws campaign::DomainError (invalid) with a message naming the field.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "method_options.hpp"
#include "pusher/episode.hpp"

namespace prefpush::campaign {

inline constexpr int kMaxBudget = 100000;

struct ExpertSpec {
  std::string name;
  std::string role = "expert";  // admin | expert | remote
  std::string kind = "human";   // human | oracle
  void check() const;
};

struct CampaignSpec {
  std::string name;
  std::string backend = "sim";
  std::optional<engine::Space> space;  // nullopt: the backend's default space
  std::string method = "random";
  engine::MethodOptions options;
  bool options_set_initial_duels = false;  // options named initial_random_duels
  std::optional<int> init_duels;
  int budget = 20;
  std::optional<std::int64_t> seed;  // nullopt: a random seed
  std::optional<hw::CostWeights> cost_weights;
  void check() const;
};

struct RemoteSettings {
  bool open = false;
  std::optional<int> budget;
  void check() const;
};

enum class VoteOutcome { a, b, tie };
const char* to_string(VoteOutcome o);

struct VoteRequest {
  VoteOutcome outcome = VoteOutcome::a;
  std::string vote_id;  // made by the client: a retry with the same id stores nothing
  void check() const;
};

struct ExperimentReport {
  std::optional<hw::CostTerms> cost_terms;
  std::optional<double> cost;
  std::map<std::string, double> metrics;
  std::optional<std::vector<hw::TrajectorySample>> trajectory;
  void check() const;
};

// A claimed push that did not complete (a safety stop on the runner's robot): it is logged and
// goes back to pending to be run again.
struct ExperimentFailure {
  std::string reason;
  void check() const;
};

// A slice of the campaign model: one or two parameters varied over their range, the others at
// `at` (default: the recommendation).
struct ModelQuery {
  std::vector<std::string> vary;
  int n = 41;
  std::optional<std::vector<double>> at;
};

}  // namespace prefpush::campaign
