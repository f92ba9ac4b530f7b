#include "core/evaluator.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/mpi.hpp"

namespace gaitlab {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// Bitwise identity of decision vectors: 0.0 and -0.0 differ (a problem may tell them apart), and
// a NaN gene equals itself.
std::uint64_t bit_hash(const Vector& x) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (double v : x) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    h = (h ^ b) * 0x9e3779b97f4a7c15ull;
  }
  h ^= h >> 32;  // the index takes the low bits: fold the well-mixed high ones in
  return h * 0xd6e8feb86659fd93ull ^ (h >> 29);
}

}  // namespace

// Flat and allocation-light (a cheap problem must not pay more for the cache than it saves):
// points in one array, an open-addressing index over them, emptied as a whole when full.
struct Evaluator::Cache {
  // Held for a whole cached batch: a pending index means something only within its own batch.
  std::mutex mutex;
  const Problem* problem = nullptr;
  std::size_t dim = 0;
  std::vector<double> points;         // entry k's point at [k * dim, (k + 1) * dim)
  std::vector<std::uint64_t> hashes;  // entry k's bit_hash
  std::vector<Evaluation> evals;      // entry k's result, once evaluated
  std::vector<std::size_t> pending;   // entry k: kNone, or the batch index that will fill it
  std::vector<std::uint32_t> slots;   // entry index + 1, 0 = empty; linear probing

  Cache() : slots(2 * cache_capacity, 0) {}
  std::size_t size() const { return hashes.size(); }
  void clear() {
    points.clear();
    hashes.clear();
    evals.clear();
    pending.clear();
    std::fill(slots.begin(), slots.end(), 0);
  }
  // The entry of x, or a new one (then `added`); kNone when x does not fit (size) or it is full.
  std::size_t find_or_add(const Vector& x, bool& added) {
    added = false;
    if (x.size() != dim) return kNone;
    const std::uint64_t h = bit_hash(x);
    const std::size_t mask = slots.size() - 1;
    std::size_t s = static_cast<std::size_t>(h) & mask;
    for (; slots[s] != 0; s = (s + 1) & mask) {
      const std::size_t k = slots[s] - 1;
      if (hashes[k] == h &&
          (dim == 0 || std::memcmp(points.data() + k * dim, x.data(), dim * sizeof(double)) == 0))
        return k;
    }
    if (size() >= cache_capacity) return kNone;
    const std::size_t k = size();
    points.insert(points.end(), x.begin(), x.end());
    hashes.push_back(h);
    evals.emplace_back();
    pending.push_back(kNone);
    slots[s] = static_cast<std::uint32_t>(k + 1);
    added = true;
    return k;
  }
};

Evaluator::Evaluator(unsigned threads)
    : threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())),
      requested_threads_(threads) {}

Evaluator::~Evaluator() = default;

std::size_t Evaluator::remaining() const {
  if (limit_ == 0) return std::numeric_limits<std::size_t>::max();
  const std::size_t n = count();
  return n < limit_ ? limit_ - n : 0;
}

void Evaluator::set_remote(const Problem* problem, std::string descriptor) {
  remote_ = problem;
  descriptor_ = problem ? std::move(descriptor) : std::string();
}

void Evaluator::set_cache(bool on) {
  cache_on_ = on;
  hits_ = 0;
  cache_.reset();
  if (on) cache_ = std::make_unique<Cache>();
}

std::vector<Evaluation> Evaluator::evaluate(const Problem& problem,
                                            const std::vector<Vector>& batch) const {
  if (batch.size() > remaining())
    throw InputError("the evaluation budget of " + std::to_string(limit_) + " (" +
                     std::to_string(count()) + " spent) cannot hold a batch of " +
                     std::to_string(batch.size()) + " evaluations (e.g. the initial population)");
  std::vector<Evaluation> out(batch.size());

  // Which points run: every one, or with the cache, the first occurrence of each point it lacks.
  // Decided in batch order on this thread, so the hits never depend on the thread count.
  std::vector<std::size_t> todo;
  std::vector<std::size_t> fill;     // cache entry of todo[k], or kNone
  std::vector<std::size_t> copy_of;  // earlier index in the batch holding the same point
  const bool cached = cache_on_ && problem.deterministic();
  std::unique_lock<std::mutex> lock;
  if (cached) {
    lock = std::unique_lock<std::mutex>(cache_->mutex);
    Cache& c = *cache_;
    if (c.problem && c.problem != &problem)
      throw std::logic_error("Evaluator: the cache serves one problem per run; call set_cache");
    if (!c.problem) {
      c.problem = &problem;
      c.dim = problem.dimension();
      // Address space only: pages are touched as entries arrive, and nothing is moved on growth.
      c.points.reserve(cache_capacity * c.dim);
      c.hashes.reserve(cache_capacity);
      c.evals.reserve(cache_capacity);
      c.pending.reserve(cache_capacity);
    }
    if (c.size() + batch.size() > cache_capacity) c.clear();
    copy_of.assign(batch.size(), kNone);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      bool added = false;
      const std::size_t k = c.find_or_add(batch[i], added);
      if (k == kNone || added) {
        if (added) c.pending[k] = i;
        todo.push_back(i);
        fill.push_back(k);
      } else {
        ++hits_;
        if (c.pending[k] != kNone)
          copy_of[i] = c.pending[k];
        else
          out[i] = c.evals[k];
      }
    }
  } else {
    todo.resize(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) todo[i] = i;
  }

  auto work = [&](std::size_t k) {
    const std::size_t i = todo[k];
    try {
      out[i] = problem.evaluate(batch[i]);
    } catch (const std::exception& e) {
      out[i] = Evaluation{};
      out[i].objectives.assign(problem.objectives().size(), 0.0);
      out[i].feasible = false;
      out[i].reason = e.what();
      out[i].violation = 1.0;
    }
  };
  // A batched problem: the points to evaluate in one call, on this thread.
  auto run_batch = [&] {
    std::vector<Vector> points;
    points.reserve(todo.size());
    for (std::size_t i : todo) points.push_back(batch[i]);
    std::vector<Evaluation> evals;
    try {
      evals = problem.evaluate_batch(points);
      if (evals.size() != points.size())
        throw InputError("problem '" + problem.name() + "': evaluate_batch gave " +
                         std::to_string(evals.size()) + " evaluations for " +
                         std::to_string(points.size()) + " points");
    } catch (...) {
      if (cached) cache_->clear();  // its pending entries would never be filled
      throw;
    }
    for (std::size_t k = 0; k < todo.size(); ++k) out[todo[k]] = std::move(evals[k]);
  };
  // A batched (e.g. Python) problem stays on this rank: its workers could not rebuild it.
  if (problem.batched()) {
    if (!todo.empty()) run_batch();
  } else if (remote_ == &problem && mpi::active()) {
    if (!todo.empty()) mpi::evaluate_remote(descriptor_, requested_threads_, batch, todo, out);
  } else {
    run_concurrently(todo.size(), threads_, work);
  }

  if (cached) {
    for (std::size_t k = 0; k < todo.size(); ++k)
      if (fill[k] != kNone) {
        cache_->evals[fill[k]] = out[todo[k]];
        cache_->pending[fill[k]] = kNone;
      }
    for (std::size_t i = 0; i < batch.size(); ++i)
      if (copy_of[i] != kNone) out[i] = out[copy_of[i]];
  }
  count_ += batch.size();
  return out;
}

void run_concurrently(std::size_t n, unsigned threads,
                      const std::function<void(std::size_t)>& task) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const unsigned t = static_cast<unsigned>(std::min<std::size_t>(threads, n));
  if (t <= 1) {
    for (std::size_t k = 0; k < n; ++k) task(k);
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  {
    std::vector<std::jthread> pool;
    for (unsigned i = 0; i < t; ++i)
      pool.emplace_back([&] {
        for (std::size_t k; !failed.load() && (k = next.fetch_add(1)) < n;) try {
            task(k);
          } catch (...) {
            errors[k] = std::current_exception();
            failed.store(true);
          }
      });
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace gaitlab
