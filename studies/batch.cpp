#include "studies/batch.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/evaluator.hpp"
#include "core/mpi.hpp"
#include "core/progress.hpp"

namespace gaitlab {

std::vector<BatchDone> run_batch(const std::vector<BatchItem>& items, const BatchOptions& o,
                                 const BatchFn& run,
                                 const std::function<void(std::size_t, const BatchDone&)>& done) {
  std::vector<BatchDone> reports(items.size());
  if (items.empty()) return reports;
  ProgressOptions po;
  po.label = o.label;
  po.total = items.size();
  po.quiet = o.quiet;
  po.out = o.log;
  Progress progress(po);
  std::mutex mutex;  // the runs report from their own threads
  std::size_t finished = 0, evaluations = 0;
  std::vector<double> running(items.size(), 0.0);      // done fraction of each run under way
  auto end = [&](std::size_t k, const BatchDone& d) {  // with `mutex` held
    running[k] = 0;
    reports[k] = d;
    evaluations += d.evaluations;
    progress.report(++finished, evaluations,
                    items[k].what + (d.resumed ? " (resumed)" : "") +
                        (d.summary.empty() ? "" : ": " + d.summary));
    if (done) done(k, d);
  };

  const bool on_workers =
      mpi::active() && items.size() > 1 &&
      std::all_of(items.begin(), items.end(), [](const BatchItem& i) { return !i.task.empty(); });
  if (on_workers) {
    std::vector<std::string> tasks;
    for (const BatchItem& i : items) tasks.push_back(i.task);
    mpi::run_tasks(tasks, [&](std::size_t k, const std::string& reply) {
      std::lock_guard lock(mutex);
      end(k, parse_batch_reply(reply));
    });
    return reports;
  }
  // Side by side, one share of the threads each; under mpirun one at a time, each run's
  // batches spread over the ranks (the MPI layer serves one caller at a time).
  const unsigned total = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const unsigned side = !o.side_by_side || mpi::active()
                            ? 1u
                            : static_cast<unsigned>(std::min<std::size_t>(total, items.size()));
  const unsigned each = side > 1 ? std::max(1u, total / side) : o.threads;
  run_concurrently(items.size(), side, [&](std::size_t k) {
    const BatchItem& item = items[k];
    const InRun in_run = [&, k](std::size_t g, std::size_t e) {
      const double f = item.generations   ? double(g) / double(item.generations)
                       : item.evaluations ? double(e) / double(item.evaluations)
                                          : 0.0;
      std::lock_guard lock(mutex);
      running[k] = std::min(1.0, f);
      double sum = 0;
      for (double r : running) sum += r;
      std::string line = "in " + item.what + ": generation ";
      line.append(std::to_string(g));
      if (item.generations) line.append("/").append(std::to_string(item.generations));
      progress.report_partial(finished, sum, evaluations + e, line);
    };
    const BatchDone d = run(k, each, in_run);
    std::lock_guard lock(mutex);
    end(k, d);
  });
  return reports;
}

std::string batch_reply(const BatchDone& d) {
  toml::table r;
  r.insert("resumed", d.resumed);
  r.insert("evaluations", static_cast<std::int64_t>(d.evaluations));
  r.insert("summary", d.summary);
  r.insert("rank", static_cast<std::int64_t>(mpi::rank()));
  std::ostringstream s;
  s << toml::toml_formatter(r, toml::format_flags::none);
  return s.str();
}

BatchDone parse_batch_reply(const std::string& reply) {
  const toml::table r = toml::parse(reply);
  BatchDone d;
  d.resumed = r["resumed"].value_or(false);
  d.evaluations = static_cast<std::size_t>(r["evaluations"].value_or(std::int64_t{0}));
  d.summary = r["summary"].value_or(std::string());
  d.rank = static_cast<std::size_t>(r["rank"].value_or(std::int64_t{0}));
  return d;
}

bool in_shard(std::size_t i, std::size_t index, std::size_t count) {
  return count == 0 || i % count == index - 1;
}

}  // namespace gaitlab
