// Store: migrations, pragmas, the append-only vote log, prepared statements; auth helpers; point
// matching for experiment reuse.
#include <gtest/gtest.h>

#include <filesystem>

#include "campaign/points.hpp"
#include "campaign/tokens.hpp"
#include "store/migrations.hpp"
#include "store/repo.hpp"
#include "test_support.hpp"

using namespace prefpush;

namespace {
struct TempDb {
  std::string dir = test::temp_dir();
  std::string path = dir + "/s.db";
  ~TempDb() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

std::string pragma(store::Db& db, const std::string& name) {
  store::Stmt s = db.prepare("PRAGMA " + name);
  EXPECT_TRUE(s.step());
  return s.text(0);
}

// A campaign with one method duel over two experiments; returns the duel id.
std::int64_t seed_duel(store::Repo& st, std::int64_t expert) {
  store::CampaignRow c;
  c.name = "c";
  c.space_json = R"([{"name":"x","low":0,"high":1,"unit":""}])";
  c.method = "random";
  c.options_json = "{}";
  c.backend = "none";
  c.weights_json = "{}";
  c.created_by = expert;
  const auto cid = st.insert_campaign(c);
  store::ExperimentRow e;
  e.campaign_id = cid;
  e.params_json = "[0.25]";
  e.backend = "none";
  e.status = "pending";
  const auto a = st.insert_experiment(e, std::nullopt);
  e.params_json = "[0.75]";
  const auto b = st.insert_experiment(e, std::nullopt);
  store::DuelRow d;
  d.campaign_id = cid;
  d.seq = 1;
  d.source = "method";
  d.a_experiment_id = a;
  d.b_experiment_id = b;
  d.assigned_expert_id = expert;
  return st.insert_duel(d);
}
}  // namespace

TEST(Migrations, AppliedInOrderOnceAndRecorded) {
  TempDb t;
  {
    store::Db db(t.path);
    EXPECT_EQ(store::migrate(db), static_cast<int>(store::migrations().size()));
    EXPECT_EQ(store::schema_version(db), store::migrations().back().version);
  }
  store::Db db(t.path);
  EXPECT_EQ(store::migrate(db), 0);  // nothing left on a second start
  store::Stmt s = db.prepare("SELECT version FROM schema_migrations ORDER BY version");
  int prev = 0;
  while (s.step()) {
    EXPECT_GT(s.i64(0), prev);
    prev = static_cast<int>(s.i64(0));
  }
  EXPECT_GE(prev, 1);
}

TEST(Migrations, RefusesDatabaseFromNewerSchema) {
  TempDb t;
  {
    store::Db db(t.path);
    store::migrate(db);
    db.prepare("INSERT INTO schema_migrations(version, name, applied_at) VALUES (9999, 'x', 'now')")
        .run();
  }
  store::Db db(t.path);
  EXPECT_THROW(store::migrate(db), store::DbError);
}

TEST(Db, PragmasAreWalFullSyncForeignKeys) {
  TempDb t;
  store::Db db(t.path);
  EXPECT_EQ(pragma(db, "journal_mode"), "wal");
  EXPECT_EQ(pragma(db, "foreign_keys"), "1");
  EXPECT_EQ(pragma(db, "synchronous"), "2");  // FULL
}

TEST(Db, ForeignKeysAreEnforced) {
  TempDb t;
  store::Db db(t.path);
  store::migrate(db);
  store::Repo st(db);
  store::VoteRow v;
  v.duel_id = 12345;  // no such duel
  v.expert_id = 1;
  v.kind = "vote";
  v.outcome = "a";
  try {
    st.insert_vote(v);
    FAIL() << "a vote on a missing duel was stored";
  } catch (const store::DbError& e) {
    EXPECT_TRUE(e.is_constraint());
  }
}

TEST(Db, BoundTextIsNeverSql) {
  TempDb t;
  store::Db db(t.path);
  store::migrate(db);
  store::Repo st(db);
  const std::string evil = "x'); DROP TABLE experts; --";
  const auto id = st.insert_expert(evil, "expert", "human");
  ASSERT_TRUE(st.expert(id));
  EXPECT_EQ(st.expert(id)->name, evil);
  EXPECT_EQ(st.expert_by_name(evil)->id, id);
}

TEST(Db, TransactionRollsBackUnlessCommitted) {
  TempDb t;
  store::Db db(t.path);
  store::migrate(db);
  store::Repo st(db);
  {
    store::Transaction tx(db);
    st.insert_expert("ghost", "expert", "human");
  }
  EXPECT_FALSE(st.expert_by_name("ghost"));
}

TEST(Votes, UndoAndRestoreAreNewRowsAndToggleActive) {
  TempDb t;
  store::Db db(t.path);
  store::migrate(db);
  store::Repo st(db);
  const auto e = st.insert_expert("e", "expert", "human");
  const auto duel = seed_duel(st, e);
  store::VoteRow v;
  v.duel_id = duel;
  v.expert_id = e;
  v.kind = "vote";
  v.outcome = "b";
  v.client_vote_id = "v1";
  const auto vid = st.insert_vote(v);
  EXPECT_TRUE(st.vote(vid)->active);
  EXPECT_EQ(st.primary_comparisons(st.duel(duel)->campaign_id).size(), 1u);
  store::VoteRow u;
  u.duel_id = duel;
  u.expert_id = e;
  u.kind = "undo";
  u.target_vote_id = vid;
  st.insert_vote(u);
  EXPECT_FALSE(st.vote(vid)->active);
  EXPECT_TRUE(st.primary_comparisons(st.duel(duel)->campaign_id).empty());
  u.kind = "restore";
  st.insert_vote(u);
  EXPECT_TRUE(st.vote(vid)->active);
  EXPECT_EQ(st.votes_of_duel(duel).size(), 3u);  // nothing deleted
}

TEST(Votes, ClientVoteIdIsUniquePerExpert) {
  TempDb t;
  store::Db db(t.path);
  store::migrate(db);
  store::Repo st(db);
  const auto e1 = st.insert_expert("e1", "expert", "human");
  const auto e2 = st.insert_expert("e2", "expert", "human");
  const auto duel = seed_duel(st, e1);
  store::VoteRow v;
  v.duel_id = duel;
  v.expert_id = e1;
  v.kind = "vote";
  v.outcome = "a";
  v.client_vote_id = "same";
  st.insert_vote(v);
  EXPECT_THROW(st.insert_vote(v), store::DbError);
  v.expert_id = e2;  // another expert may use the same client id
  EXPECT_NO_THROW(st.insert_vote(v));
}

TEST(Auth, TokensAreRandomAndHashedWithSha256) {
  const auto a = campaign::new_token(), b = campaign::new_token();
  EXPECT_NE(a, b);
  EXPECT_EQ(a.size(), 3u + 64u);
  // SHA-256("abc"), FIPS 180-2 test vector.
  EXPECT_EQ(campaign::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Points, SameUpToUnitBoxRounding) {
  engine::Space s;
  s.params = {{"a", 1.0, 4.0, "s"}, {"b", 0.1, 2.0, "s"}};
  Eigen::VectorXd x(2);
  x << 1.7, 0.3;
  const Eigen::VectorXd y = s.from_unit(s.to_unit(x));
  EXPECT_TRUE(campaign::same_point(s, x, y));
  Eigen::VectorXd z = x;
  z[1] += 1e-6;
  EXPECT_FALSE(campaign::same_point(s, x, z));
  EXPECT_EQ(campaign::find_stored(s, {z, y}, x), std::optional<std::size_t>(1));
  EXPECT_FALSE(campaign::find_stored(s, {z}, x));
}
