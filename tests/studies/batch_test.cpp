// The studies' batch runner: every item once, reports in item order, threads split, the first
// failure rethrown, progress counted, and the shard rule.
#include "studies/batch.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace gaitlab {
namespace {

std::vector<BatchItem> items(std::size_t n) {
  std::vector<BatchItem> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    v[k].what = "item " + std::to_string(k);
    v[k].generations = 4;
  }
  return v;
}

TEST(Batch, RunsEveryItemOnceAndReportsInItemOrder) {
  std::ostringstream log;
  BatchOptions o;
  o.threads = 3;
  o.log = &log;
  std::mutex m;
  std::multiset<std::size_t> ran;
  std::set<unsigned> threads;
  std::vector<std::size_t> done_order;
  const auto reports = run_batch(
      items(7), o,
      [&](std::size_t k, unsigned t, const InRun& in_run) {
        for (std::size_t g = 0; g <= 4; ++g) in_run(g, 10 * g);
        std::lock_guard lock(m);
        ran.insert(k);
        threads.insert(t);
        return BatchDone{100 + k, k == 2, "k=" + std::to_string(k)};
      },
      [&](std::size_t k, const BatchDone&) { done_order.push_back(k); });
  ASSERT_EQ(reports.size(), 7u);
  for (std::size_t k = 0; k < 7; ++k) {
    EXPECT_EQ(ran.count(k), 1u) << k;
    EXPECT_EQ(reports[k].evaluations, 100 + k);
    EXPECT_EQ(reports[k].summary, "k=" + std::to_string(k));
  }
  EXPECT_EQ(done_order.size(), 7u);
  EXPECT_EQ(threads, std::set<unsigned>{1});  // 3 side by side, 3 / 3 threads each
  // One line per finished run, the last "run 7/7", a resumed one said so.
  EXPECT_THAT(log.str(), ::testing::HasSubstr("run 7/7"));
  EXPECT_THAT(log.str(), ::testing::HasSubstr("item 2 (resumed): k=2"));
}

TEST(Batch, OneRunAtATimeGetsTheThreadsAsGiven) {
  BatchOptions o;
  o.threads = 4;
  o.quiet = true;
  o.side_by_side = false;  // a Python problem's grid
  std::atomic<int> at_once{0}, most{0};
  std::set<unsigned> threads;
  run_batch(items(3), o, [&](std::size_t, unsigned t, const InRun&) {
    most = std::max(most.load(), ++at_once);
    threads.insert(t);
    --at_once;
    return BatchDone{};
  });
  EXPECT_EQ(most.load(), 1);
  EXPECT_EQ(threads, std::set<unsigned>{4});
}

TEST(Batch, TwoThreadsForTwoRunsOfFour) {
  BatchOptions o;
  o.threads = 4;
  o.quiet = true;
  std::mutex m;
  std::set<unsigned> threads;
  run_batch(items(2), o, [&](std::size_t, unsigned t, const InRun&) {
    std::lock_guard lock(m);
    threads.insert(t);
    return BatchDone{};
  });
  EXPECT_EQ(threads, std::set<unsigned>{2});
}

TEST(Batch, TheFirstFailureIsRethrownAfterTheOthersEnd) {
  BatchOptions o;
  o.threads = 2;
  o.quiet = true;
  std::atomic<int> finished{0};
  EXPECT_THROW(run_batch(items(5), o,
                         [&](std::size_t k, unsigned, const InRun&) {
                           if (k == 1) throw std::runtime_error("run 1 failed");
                           ++finished;
                           return BatchDone{};
                         }),
               std::runtime_error);
  EXPECT_GE(finished.load(), 1);
}

TEST(Batch, ReplyRoundTripsAndShardsPartitionTheItems) {
  const BatchDone d{12345, true, "best fitness 1.5"};
  const BatchDone back = parse_batch_reply(batch_reply(d));
  EXPECT_EQ(back.evaluations, d.evaluations);
  EXPECT_EQ(back.resumed, d.resumed);
  EXPECT_EQ(back.summary, d.summary);
  for (std::size_t i = 0; i < 20; ++i) {
    int owners = 0;
    for (std::size_t k = 1; k <= 3; ++k) owners += in_shard(i, k, 3);
    EXPECT_EQ(owners, 1) << i;
    EXPECT_TRUE(in_shard(i, 0, 0));  // no shards: every item
  }
  EXPECT_TRUE(in_shard(4, 2, 3));
}

}  // namespace
}  // namespace gaitlab
