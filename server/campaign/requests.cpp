#include "campaign/requests.hpp"

#include <cmath>

#include "campaign/errors.hpp"
#include "core/message_text.hpp"

namespace prefpush::campaign {
namespace {

void require_finite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw invalid(field + ": must be a finite number");
}

// A name is shown on one line in the UI, the CSV export and the reports: a tab or a newline in
// it would break their layout.
void require_one_line(const std::string& name, const std::string& field) {
  if (engine::has_control_character(name) || engine::has_invisible_control(name))
    throw invalid(field +
                  ": must not hold control characters (a tab, a line break, a text-direction "
                  "mark, ...)");
  if (engine::is_blank(name)) throw invalid(field + ": must not be blank");
}

}  // namespace

void ExpertSpec::check() const {
  if (name.empty() || name.size() > 100)
    throw invalid("body.name: 1 to 100 bytes of UTF-8 (an accented letter takes 2, an emoji 4)");
  require_one_line(name, "body.name");
  if (role != "admin" && role != "expert" && role != "remote")
    throw invalid("body.role: must be admin, expert or remote, got '" + role + "'");
  if (kind != "human" && kind != "oracle")
    throw invalid("body.kind: must be human or oracle, got '" + kind + "'");
}

void CampaignSpec::check() const {
  if (name.empty() || name.size() > 200)
    throw invalid("body.name: 1 to 200 bytes of UTF-8 (an accented letter takes 2, an emoji 4)");
  require_one_line(name, "body.name");
  if (space) {
    try {
      space->check();
    } catch (const std::invalid_argument& e) {
      throw invalid(std::string("body.") + e.what());
    }
    // ?vary= and ?at= list names with commas: "a,b" could never be sliced (an attack probe).
    // Checked here, not in Space::check, so that a campaign stored before still loads.
    for (std::size_t i = 0; i < space->params.size(); ++i) {
      const std::string field = "body.space[" + std::to_string(i) + "].name";
      if (space->params[i].name.find(',') != std::string::npos)
        throw invalid(field + ": must not hold a comma (?vary= lists names with commas)");
      require_one_line(space->params[i].name, field);
    }
  }
  if (init_duels && options_set_initial_duels && *init_duels != options.initial_random_duels)
    throw invalid("body.init_duels: differs from options.initial_random_duels");
  const int init = init_duels.value_or(options.initial_random_duels);
  if (init < 0 || init > kMaxBudget)
    throw invalid("body.init_duels: must be in [0, " + std::to_string(kMaxBudget) + "]");
  if (budget < 1 || budget > kMaxBudget)
    throw invalid("body.budget: must be in [1, " + std::to_string(kMaxBudget) + "]");
  if (budget < init)
    throw invalid("body.budget: must be at least init_duels (" + std::to_string(init) + ")");
  if (seed && (*seed < 0 || *seed > (std::int64_t{1} << 53)))
    throw invalid("body.seed: must be in [0, 2^53]");
  if (cost_weights) {
    try {
      cost_weights->check("body.cost_weights");
    } catch (const std::invalid_argument& e) {
      throw invalid(e.what());
    }
  }
}

void RemoteSettings::check() const {
  if (budget && (*budget < 0 || *budget > kMaxBudget))
    throw invalid("body.budget: must be in [0, " + std::to_string(kMaxBudget) + "]");
}

const char* to_string(VoteOutcome o) {
  switch (o) {
    case VoteOutcome::a:
      return "a";
    case VoteOutcome::b:
      return "b";
    case VoteOutcome::tie:
      return "tie";
  }
  return "tie";
}

void VoteRequest::check() const {
  if (vote_id.empty() || vote_id.size() > 128)
    throw invalid("body.vote_id: required, 1 to 128 characters");
}

void ExperimentFailure::check() const {
  if (reason.empty() || reason.size() > 500)
    throw invalid("body.reason: required, 1 to 500 characters");
  for (const unsigned char ch : reason)
    if (ch < 0x20 && ch != '\t') throw invalid("body.reason: one line of text");
}

void ExperimentReport::check() const {
  // A cost or cost term of 1e308 is finite, but the models square costs (bo-ei's GP on 1e308
  // answered a mean of NaN): magnitudes up to 1e12, like the cost weights.
  auto bounded = [](double v, const std::string& field) {
    require_finite(v, field);
    if (std::abs(v) > 1e12) throw invalid(field + ": magnitude at most 1e12");
  };
  if (cost) bounded(*cost, "body.cost");
  if (cost_terms) {
    bounded(cost_terms->j1, "body.cost_terms.j1");
    bounded(cost_terms->j2, "body.cost_terms.j2");
    bounded(cost_terms->j3, "body.cost_terms.j3");
  }
  if (metrics.size() > 64) throw invalid("body.metrics: at most 64 entries");
  for (const auto& [k, v] : metrics) {
    if (k.empty() || k.size() > 64) throw invalid("body.metrics: keys of 1 to 64 characters");
    require_finite(v, "body.metrics." + k);
  }
  if (trajectory) {
    if (trajectory->size() > 100000) throw invalid("body.trajectory: at most 100000 samples");
    for (std::size_t i = 0; i < trajectory->size(); ++i) {
      const auto& s = (*trajectory)[i];
      const std::string w = "body.trajectory[" + std::to_string(i) + "]";
      for (auto [k, v] : {std::pair{"t", s.t}, std::pair{"x", s.x}, std::pair{"y", s.y},
                          std::pair{"theta", s.theta}, std::pair{"d", s.d}, std::pair{"ux", s.ux},
                          std::pair{"uy", s.uy}})
        require_finite(v, w + "." + k);
    }
  }
  // A report is the experiment's result: it must say what the push cost (item: a report with
  // metrics or a trajectory alone left the cost null and the duel unvotable).
  if (!cost && !cost_terms) throw invalid("body.cost: required (or cost_terms, with cost weights)");
}

}  // namespace prefpush::campaign
