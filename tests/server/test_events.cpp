// The per-campaign event ring (campaign/events.hpp): ids that go on across restarts, a resume
// point the process never sent, and progress events that never push others out.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "campaign/events.hpp"

using namespace prefpush;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> types(const std::vector<campaign::Event>& es) {
  std::vector<std::string> out;
  for (const auto& e : es) out.push_back(e.type);
  return out;
}

// A restarted server's hub: its ids are above the last process's, so a browser resuming with
// the old last id gets the new events (the ids restarted at 1: it heard nothing for a while).
TEST(EventHub, IdsGoOnAboveAnEarlierHubs) {
  std::uint64_t before = 0;
  {
    campaign::EventHub old;
    for (int i = 0; i < 100; ++i) old.publish(1, "vote-recorded", {{"i", i}});
    before = old.last_id();
  }
  std::this_thread::sleep_for(1ms);  // a restart takes far longer
  campaign::EventHub restarted;
  restarted.publish(1, "duel-ready", {{"duel_id", 7}});
  const auto got = restarted.wait(1, restarted.resume_after(before), 0ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_GT(got[0].id, before);
}

// An id later than any sent (a probe sent 2^64 - 1) resumes from now, not after it for good.
TEST(EventHub, AResumePointNeverSentIsNow) {
  campaign::EventHub hub;
  hub.publish(1, "vote-recorded", nlohmann::json::object());
  const std::uint64_t now = hub.last_id();
  EXPECT_EQ(hub.resume_after(UINT64_MAX), now);
  EXPECT_EQ(hub.resume_after(now - 1), now - 1);                // one it sent is kept
  const std::uint64_t from = hub.resume_after(UINT64_MAX - 5);  // a stream connects
  hub.publish(1, "duel-ready", nlohmann::json::object());
  EXPECT_EQ(types(hub.wait(1, from, 0ms)), std::vector<std::string>{"duel-ready"});
}

// Progress events (an analysis step each) keep only the last few of theirs: before, nine
// analyses filled a campaign's ring and a client reconnecting missed its votes and ready duels.
TEST(EventHub, ProgressEventsNeverPushOthersOutOfTheRing) {
  campaign::EventHub hub(8, 2);
  hub.publish(1, "vote-recorded", nlohmann::json::object());
  for (int i = 0; i < 50; ++i)
    hub.publish(1, "analysis-progress", {{"step", i}}, {.expert = 3, .transient = true});
  hub.publish(1, "duel-ready", nlohmann::json::object());
  const auto got = hub.wait(1, 0, 0ms);
  EXPECT_EQ(types(got), (std::vector<std::string>{"vote-recorded", "analysis-progress",
                                                  "analysis-progress", "duel-ready"}));
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(nlohmann::json::parse(got[2].data)["step"], 49);  // the latest are the ones kept
  EXPECT_TRUE(got[1].transient);
  EXPECT_FALSE(got[3].transient);
  for (int i = 0; i < 20; ++i) hub.publish(1, "vote-recorded", nlohmann::json::object());
  EXPECT_EQ(hub.wait(1, 0, 0ms).size(), 8u);  // the ring's own bound still holds
}

}  // namespace
