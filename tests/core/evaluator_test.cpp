#include "core/evaluator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/error.hpp"

namespace gaitlab {
namespace {

// f = (x0 + 2 x1, x0 * x1); counts the calls that really ran. Throws for x0 > 9, so the error
// path is cached like any other result. `noisy` declares it non-deterministic.
class Counted : public Problem {
 public:
  explicit Counted(bool noisy = false) : noisy_(noisy) {}
  std::string name() const override { return "counted"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {-10, -10}; }
  Vector upper() const override { return {10, 10}; }
  std::vector<std::string> variable_names() const override { return {"a", "b"}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"f", Sense::minimise, ""}, {"g", Sense::minimise, ""}};
  }
  bool deterministic() const override { return !noisy_; }
  Evaluation evaluate(const Vector& x) const override {
    ++calls;
    if (x[0] > 9) throw std::runtime_error("a above 9");
    Evaluation e;
    // Tells 0.0 from -0.0, so a cache keyed by value (not bits) would answer wrongly.
    e.objectives = {x[0] + 2 * x[1], x[1] == 0 ? std::copysign(1.0, x[1]) : x[0] * x[1]};
    return e;
  }
  mutable std::atomic<int> calls{0};

 private:
  bool noisy_;
};

void expect_same(const std::vector<Evaluation>& a, const std::vector<Evaluation>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].objectives, b[i].objectives) << i;
    EXPECT_EQ(a[i].feasible, b[i].feasible) << i;
    EXPECT_EQ(a[i].reason, b[i].reason) << i;
    EXPECT_EQ(a[i].violation, b[i].violation) << i;
  }
}

// Without MPI workers (no mpirun: tests/core/mpi_test.cpp has the ranks), a registered problem
// runs on this process's threads, cache and errors as ever.
TEST(Evaluator, RemoteProblemWithoutWorkersRunsHere) {
  Counted p;
  Evaluator remote(2), local(2);
  remote.set_remote(&p, "counted");
  remote.set_cache(true);
  const std::vector<Vector> batch{{1, 2}, {10, 0}, {1, 2}, {3, -0.0}};
  const auto got = remote.evaluate(p, batch);
  EXPECT_EQ(p.calls, 3);  // the repeat from the cache
  EXPECT_EQ(remote.cache_hits(), 1u);
  expect_same(got, local.evaluate(p, batch));
  EXPECT_EQ(got[1].reason, "a above 9");
  remote.set_remote(nullptr, "ignored");
  EXPECT_EQ(remote.evaluate(p, {{1, 2}}).size(), 1u);
}

TEST(Evaluator, CacheIsOffByDefault) {
  Counted p;
  Evaluator ev(1);
  EXPECT_FALSE(ev.cache());
  ev.evaluate(p, {{1, 2}, {1, 2}});
  ev.evaluate(p, {{1, 2}});
  EXPECT_EQ(p.calls, 3);
  EXPECT_EQ(ev.count(), 3u);
  EXPECT_EQ(ev.cache_hits(), 0u);
}

TEST(Evaluator, CacheAnswersRepeatsWithinAndAcrossBatchesAndCountsThem) {
  for (unsigned threads : {1u, 2u}) {
    Counted cached, plain;
    Evaluator ev(threads), reference(threads);
    ev.set_cache(true);
    const std::vector<Vector> first = {{1, 2}, {3, 4}, {1, 2}, {9.5, 0}, {9.5, 0}};
    const std::vector<Vector> second = {{3, 4}, {5, 6}, {9.5, 0}, {1, 2}};
    expect_same(ev.evaluate(cached, first), reference.evaluate(plain, first));
    EXPECT_EQ(cached.calls, 3) << threads;  // (1,2), (3,4), (9.5,0)
    EXPECT_EQ(ev.cache_hits(), 2u);
    expect_same(ev.evaluate(cached, second), reference.evaluate(plain, second));
    EXPECT_EQ(cached.calls, 4) << threads;  // only (5,6) is new
    EXPECT_EQ(ev.cache_hits(), 5u);
    // The budget counts requests, hits included.
    EXPECT_EQ(ev.count(), 9u);
    EXPECT_EQ(ev.count() - ev.cache_hits(), static_cast<std::size_t>(cached.calls.load()));
    const auto failed = ev.evaluate(cached, {{9.5, 0}});
    EXPECT_FALSE(failed[0].feasible);
    EXPECT_EQ(failed[0].reason, "a above 9");
  }
}

TEST(Evaluator, CacheKeysAreBitwise) {
  Counted p;
  Evaluator ev(1);
  ev.set_cache(true);
  const auto out = ev.evaluate(p, {{1, 0.0}, {1, -0.0}});
  EXPECT_EQ(p.calls, 2);
  EXPECT_EQ(out[0].objectives[1], 1.0);
  EXPECT_EQ(out[1].objectives[1], -1.0);
  ev.evaluate(p, {{1, std::nextafter(0.0, 1.0)}});
  EXPECT_EQ(p.calls, 3);
  EXPECT_EQ(ev.cache_hits(), 0u);
}

TEST(Evaluator, ANonDeterministicProblemOptsOut) {
  Counted noisy(true);
  Evaluator ev(2);
  ev.set_cache(true);
  ev.evaluate(noisy, {{1, 2}, {1, 2}});
  ev.evaluate(noisy, {{1, 2}});
  EXPECT_EQ(noisy.calls, 3);
  EXPECT_EQ(ev.cache_hits(), 0u);
  EXPECT_EQ(ev.count(), 3u);
}

TEST(Evaluator, SetCacheEmptiesItAndOneCacheServesOneProblem) {
  Counted a, b;
  Evaluator ev(1);
  ev.set_cache(true);
  ev.evaluate(a, {{1, 2}});
  ev.evaluate(a, {{1, 2}});
  EXPECT_EQ(ev.cache_hits(), 1u);
  EXPECT_THROW(ev.evaluate(b, {{1, 2}}), std::logic_error);
  ev.set_cache(true);  // emptied: a new run, possibly of another problem
  EXPECT_EQ(ev.cache_hits(), 0u);
  ev.evaluate(b, {{1, 2}});
  EXPECT_EQ(b.calls, 1);
  ev.set_cache(false);
  ev.evaluate(b, {{1, 2}});
  EXPECT_EQ(b.calls, 2);
}

TEST(Evaluator, AFullCacheIsEmptiedNotGrown) {
  Counted p;
  Evaluator ev(1);
  ev.set_cache(true);
  std::vector<Vector> batch;
  for (std::size_t i = 0; i < Evaluator::cache_capacity; ++i)
    batch.push_back({static_cast<double>(i) * 1e-4, 1});
  ev.evaluate(p, batch);
  ev.evaluate(p, {batch[0]});  // would overflow: emptied first, so evaluated again
  EXPECT_EQ(p.calls, static_cast<int>(Evaluator::cache_capacity) + 1);
  ev.evaluate(p, {batch[0]});
  EXPECT_EQ(ev.cache_hits(), 1u);
}

TEST(Evaluator, ABudgetTooSmallForTheBatchIsRefusedWithTheCacheOn) {
  Counted p;
  Evaluator ev(1);
  ev.set_cache(true);
  ev.set_limit(2);
  EXPECT_THROW(ev.evaluate(p, {{1, 2}, {1, 2}, {1, 2}}), InputError);
  EXPECT_EQ(p.calls, 0);
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// Counted as a batched problem: records each evaluate_batch call (size, thread).
class Batched : public Counted {
 public:
  bool batched() const override { return true; }
  std::vector<Evaluation> evaluate_batch(const std::vector<Vector>& batch) const override {
    sizes.push_back(batch.size());
    threads.push_back(std::this_thread::get_id());
    if (fail) throw std::runtime_error("batch failed");
    return Counted::evaluate_batch(batch);
  }
  mutable std::vector<std::size_t> sizes;
  mutable std::vector<std::thread::id> threads;
  bool fail = false;
};

TEST(Evaluator, ABatchedProblemGetsTheCacheMissesInOneCallOnTheCallersThread) {
  Batched p;
  Counted plain;
  Evaluator ev(4), reference(4);
  ev.set_cache(true);
  const std::vector<Vector> first = {{1, 2}, {3, 4}, {1, 2}};
  expect_same(ev.evaluate(p, first), reference.evaluate(plain, first));
  EXPECT_EQ(p.sizes, (std::vector<std::size_t>{2}));  // (1,2) once
  ev.evaluate(p, {{3, 4}, {1, 2}});                   // all cached: no call
  EXPECT_EQ(p.sizes.size(), 1u);
  expect_same(ev.evaluate(p, {{5, 6}, {3, 4}}), reference.evaluate(plain, {{5, 6}, {3, 4}}));
  EXPECT_EQ(p.sizes, (std::vector<std::size_t>{2, 1}));
  for (auto id : p.threads) EXPECT_EQ(id, std::this_thread::get_id());
  EXPECT_EQ(ev.count(), 7u);
  EXPECT_EQ(ev.cache_hits(), 4u);
}

TEST(Evaluator, ABatchedProblemsExceptionPropagatesAndLeavesNoHalfFilledCacheEntry) {
  Batched p;
  Evaluator ev(2);
  ev.set_cache(true);
  p.fail = true;
  EXPECT_THROW(ev.evaluate(p, {{7, 8}, {1, 1}}), std::runtime_error);
  p.fail = false;
  // Had the failed batch's entries stayed, (7,8) would be answered by an empty Evaluation.
  const auto out = ev.evaluate(p, {{7, 8}});
  EXPECT_EQ(out[0].objectives, (Vector{23, 56}));
  EXPECT_EQ(p.sizes, (std::vector<std::size_t>{2, 1}));
  // Without the cache, too: the exception reaches the caller (no point marked infeasible).
  Evaluator plain(2);
  p.fail = true;
  EXPECT_THROW(plain.evaluate(p, {{7, 8}}), std::runtime_error);
}

}  // namespace
}  // namespace gaitlab

TEST(RunConcurrently, EveryTaskRunsOnceOnTheThreadsGiven) {
  for (unsigned threads : {0u, 1u, 2u, 5u}) {
    std::vector<std::atomic<int>> runs(37);
    std::atomic<int> busy{0}, most{0};
    gaitlab::run_concurrently(runs.size(), threads, [&](std::size_t k) {
      const int now = ++busy;
      for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      ++runs[k];
      --busy;
    });
    for (auto& r : runs) EXPECT_EQ(r.load(), 1) << threads;
    if (threads == 1) {
      EXPECT_EQ(most.load(), 1);
    }
    EXPECT_LE(
        most.load(),
        static_cast<int>(threads ? threads : std::max(1u, std::thread::hardware_concurrency())));
  }
  gaitlab::run_concurrently(0, 2, [](std::size_t) { FAIL() << "no task to run"; });
}

TEST(RunConcurrently, TheLowestNumberedFailureIsRethrownAndLaterTasksDoNotStart) {
  // Tasks 7 and 20 throw. Whatever the scheduling, 7's exception is the one seen (as in a loop),
  // every task before it ran, and once one has thrown no new task starts: far fewer than all
  // (the tasks after 20 take 1 ms each, so the bound leaves room for a thread's preemption).
  for (unsigned threads : {1u, 2u, 4u}) {
    std::vector<std::atomic<int>> runs(400);
    try {
      gaitlab::run_concurrently(runs.size(), threads, [&](std::size_t k) {
        ++runs[k];
        if (k > 20) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (k == 20) throw std::runtime_error("task 20");
        if (k == 7) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));  // 20 may throw first
          throw std::runtime_error("task 7");
        }
      });
      ADD_FAILURE() << "nothing thrown";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 7") << threads;
    }
    for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(runs[k].load(), 1) << k;
    int started = 0;
    for (auto& r : runs) started += r.load();
    EXPECT_LT(started, 200) << threads;
    if (threads == 1) {
      EXPECT_EQ(started, 8);
    }
  }
}
