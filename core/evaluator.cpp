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
#include <unordered_map>

#include "core/error.hpp"

namespace gaitlab {

namespace {

// Bitwise identity of decision vectors: 0.0 and -0.0 differ (a problem may tell them apart), and
// a NaN gene equals itself.
struct BitHash {
  std::size_t operator()(const Vector& x) const {
    std::uint64_t h = 0xcbf29ce484222325ull ^ x.size();
    for (double v : x) {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      h = (h ^ b) * 0x100000001b3ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};
struct BitEqual {
  bool operator()(const Vector& a, const Vector& b) const {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  }
};

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

}  // namespace

struct Evaluator::Cache {
  struct Entry {
    Evaluation eval;
    std::size_t pending = kNone;  // index in the current batch that will fill `eval`
  };
  // Held for a whole cached batch: a pending index means something only within its own batch.
  std::mutex mutex;
  const Problem* problem = nullptr;
  std::unordered_map<Vector, Entry, BitHash, BitEqual> entries;
};

Evaluator::Evaluator(unsigned threads)
    : threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())) {}

Evaluator::~Evaluator() = default;

std::size_t Evaluator::remaining() const {
  if (limit_ == 0) return std::numeric_limits<std::size_t>::max();
  const std::size_t n = count();
  return n < limit_ ? limit_ - n : 0;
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
  std::vector<Cache::Entry*> fill;   // cache entry of todo[k]
  std::vector<std::size_t> copy_of;  // earlier index in the batch holding the same point
  const bool cached = cache_on_ && problem.deterministic();
  std::unique_lock<std::mutex> lock;
  if (cached) {
    lock = std::unique_lock<std::mutex>(cache_->mutex);
    if (cache_->problem && cache_->problem != &problem)
      throw std::logic_error("Evaluator: the cache serves one problem per run; call set_cache");
    cache_->problem = &problem;
    auto& entries = cache_->entries;
    if (entries.size() + batch.size() > cache_capacity) entries.clear();
    copy_of.assign(batch.size(), kNone);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      auto [it, inserted] = entries.try_emplace(batch[i]);
      if (inserted) {
        it->second.pending = i;
        todo.push_back(i);
        fill.push_back(&it->second);
      } else {
        ++hits_;
        if (it->second.pending != kNone)
          copy_of[i] = it->second.pending;
        else
          out[i] = it->second.eval;
      }
    }
  } else {
    todo.resize(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) todo[i] = i;
  }

  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < todo.size();) {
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
    }
  };
  const unsigned n = std::min<std::size_t>(threads_, std::max<std::size_t>(1, todo.size()));
  if (n <= 1) {
    work();
  } else {
    std::vector<std::jthread> pool;
    for (unsigned t = 0; t < n; ++t) pool.emplace_back(work);
  }

  if (cached) {
    for (std::size_t k = 0; k < todo.size(); ++k) {
      fill[k]->eval = out[todo[k]];
      fill[k]->pending = kNone;
    }
    for (std::size_t i = 0; i < batch.size(); ++i)
      if (copy_of[i] != kNone) out[i] = out[copy_of[i]];
  }
  count_ += batch.size();
  return out;
}

}  // namespace gaitlab
