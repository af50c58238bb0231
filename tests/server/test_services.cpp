// The campaign services driven directly, without HTTP or sockets: the typed requests in, the
// typed answers and domain errors out, the worker preparing duels, the vote log feeding the
// model. What the REST tests check through JSON, here at the service's own boundary.
#include <gtest/gtest.h>

#include "campaign/errors.hpp"
#include "campaign/services.hpp"
#include "test_support.hpp"

using namespace prefpush;

namespace {

struct Harness {
  std::string dir = test::temp_dir();
  store::Store store{dir + "/s.db"};
  campaign::EventHub events;
  backends::Registry registry = test::fake_registry();
  campaign::Services services{store, events, registry, 1};
  ~Harness() {
    services.stop();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

campaign::CampaignSpec quadratic(int budget) {
  campaign::CampaignSpec spec;
  spec.name = "quadratic";
  spec.backend = "none";
  engine::Space space;
  space.params = {{"x", -1.0, 1.0, ""}};
  spec.space = space;
  spec.init_duels = 1;
  spec.budget = budget;
  spec.seed = 3;
  return spec;
}

TEST(Services, ACampaignRunsFromTypedRequestsToAFinalRecommendation) {
  Harness h;
  const auto admin = h.services.experts.ensure_admin(std::nullopt)->expert;
  const auto c = h.services.campaigns.create(admin, quadratic(3));
  EXPECT_EQ(c.status, campaign::CampaignStatus::active);
  for (int i = 0; i < 3; ++i) {
    const auto n = h.services.duels.next_wait(admin, c.data.row.id, 30000);
    ASSERT_EQ(n.status, "ready");
    const auto d = h.services.duels.get(admin, *n.duel_id, false);
    double cost[2];
    int k = 0;
    for (const auto* e : {&d.a, &d.b}) {
      const double x = campaign::parse_point(e->params_json)[0];
      cost[k++] = x * x;
      if (e->status != "pending") continue;  // a stored push reused by the method
      campaign::ExperimentReport r;
      r.cost = x * x;
      h.services.experiments.report(admin, e->id, r);
    }
    campaign::VoteRequest v;
    v.outcome = cost[0] <= cost[1] ? campaign::VoteOutcome::a : campaign::VoteOutcome::b;
    v.vote_id = "v" + std::to_string(i);
    EXPECT_TRUE(h.services.votes.vote(admin, *n.duel_id, v).second);
    EXPECT_FALSE(h.services.votes.vote(admin, *n.duel_id, v).second);  // the retry stores nothing
  }
  h.services.wait_idle();
  const auto done = h.services.campaigns.get(admin, c.data.row.id);
  EXPECT_EQ(done.status, campaign::CampaignStatus::completed);
  EXPECT_EQ(done.counts.active_votes, 3);
  // The vote log is the model's only data: the stored optimiser state carries no comparisons.
  const auto data = h.store.read([&](store::Repo& r) {
    return campaign::load_campaign(r, c.data.row.id, campaign::Load::model);
  });
  EXPECT_EQ(data.comparisons.size(), 3u);
  const auto state = nlohmann::json::parse(*data.row.state_json);
  ASSERT_TRUE(state.contains("comparisons"));
  EXPECT_TRUE(state["comparisons"].empty());
  ASSERT_TRUE(done.data.recommended);
}

// Found by CI under the sanitizers (Resume.RestartedServerProposesTheSameDuels, 1 run in ~40): an
// expert handed the prepared duel is still counted as waiting until duels:next updates the demand
// after its commit; a worker step in between made a third duel from the same votes, a copy of the
// second, which the expert got after voting. The window is opened here by hand.
TEST(Services, AnExpertHandedADuelIsNotWaitingForAnotherOne) {
  Harness h;
  const auto admin = h.services.experts.ensure_admin(std::nullopt)->expert;
  const auto c = h.services.campaigns.create(admin, quadratic(4));
  const std::int64_t id = c.data.row.id;
  const auto n = h.services.duels.next_wait(admin, id, 30000);
  ASSERT_EQ(n.status, "ready");
  const auto d = h.services.duels.get(admin, *n.duel_id, false);
  for (const auto* e : {&d.a, &d.b}) {
    campaign::ExperimentReport r;
    r.cost = 1;
    h.services.experiments.report(admin, e->id, r);
  }
  campaign::VoteRequest v;
  v.outcome = campaign::VoteOutcome::a;
  v.vote_id = "v0";
  h.services.votes.vote(admin, *n.duel_id, v);
  h.services.wait_idle();  // duel 2 prepared, one ahead
  const auto counts = [&] {
    return h.store.read([&](store::Repo& r) { return r.count_duels(id, "method"); });
  };
  ASSERT_EQ(counts(), 2);
  // The expert asked, and duel 2 was handed to them; duels:next has not yet told the demand.
  h.services.ctx.demand.want_live(id, admin.id);
  h.store.write([&](store::Repo& r) {
    const auto second = r.unassigned_method_duel(id);
    ASSERT_TRUE(second);
    r.set_assigned_expert(*second, admin.id);
    r.insert_assignment(*second, admin.id);
  });
  h.services.proposer.step(id);
  EXPECT_EQ(counts(), 2);  // no duel from the same votes as the one being looked at
}

TEST(Services, RulesAreDomainErrorsNotHttpCodes) {
  Harness h;
  const auto admin = h.services.experts.ensure_admin(std::nullopt)->expert;
  const auto kind = [](auto&& f) {
    try {
      f();
    } catch (const campaign::DomainError& e) {
      return e.kind();
    }
    ADD_FAILURE() << "no domain error";
    return campaign::ErrorKind::invalid;
  };
  EXPECT_EQ(kind([&] { h.services.campaigns.get(admin, 99); }), campaign::ErrorKind::not_found);
  auto bad = quadratic(1);
  bad.budget = 0;
  EXPECT_EQ(kind([&] { h.services.campaigns.create(admin, bad); }), campaign::ErrorKind::invalid);
  const auto remote = h.services.experts.create({"rex", "remote", "human"}).expert;
  const auto c = h.services.campaigns.create(admin, quadratic(2));
  EXPECT_EQ(kind([&] { h.services.duels.next(remote, c.data.row.id); }),
            campaign::ErrorKind::forbidden);
  EXPECT_EQ(kind([&] {
              h.services.experts.create({"rex", "expert", "human"});
            }),
            campaign::ErrorKind::conflict);
}

// An attack probe revoked the only admin token, and the server then refused to start with its own
// token file (an SQL unique-key message). The last admin token is kept, and a revoked token in the
// file is refused by name.
TEST(Services, TheLastAdminTokenIsKeptAndARevokedOneIsNotTakenBack) {
  Harness h;
  const auto first = h.services.experts.ensure_admin(std::nullopt);
  ASSERT_TRUE(first);
  const auto admin = first->expert;
  try {
    h.services.experts.revoke(admin, first->token_id);
    ADD_FAILURE() << "the last admin token was revoked";
  } catch (const campaign::DomainError& e) {
    EXPECT_EQ(e.kind(), campaign::ErrorKind::conflict);
    EXPECT_NE(std::string(e.what()).find("issue another admin token first"), std::string::npos);
  }
  EXPECT_TRUE(h.services.experts.authenticate(first->token));
  const auto second = h.services.experts.issue_token(admin.id);
  EXPECT_FALSE(h.services.experts.revoke(admin, first->token_id).revoked_at->empty());
  EXPECT_FALSE(h.services.experts.authenticate(first->token));
  // The revoked token as --admin-token-file: refused by name, not taken back.
  try {
    h.services.experts.ensure_admin(first->token);
    ADD_FAILURE() << "a revoked token was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("was revoked"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(h.services.experts.authenticate(first->token));
  EXPECT_TRUE(h.services.experts.authenticate(second.token));
  // An expert's own last token is theirs to revoke.
  const auto eve = h.services.experts.create({"eve", "expert", "human"});
  EXPECT_TRUE(h.services.experts.revoke(eve.expert, eve.token_id).revoked_at);
}

}  // namespace
