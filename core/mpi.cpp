#include "core/mpi.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <stdexcept>
#include <thread>

#include "core/error.hpp"
#include "core/evaluator.hpp"

#ifndef GAITLAB_HAVE_MPI
#define GAITLAB_HAVE_MPI 0  // CMake defines it (1) for this file when it found MPI
#endif
#if GAITLAB_HAVE_MPI
#include <mpi.h>
#include <sched.h>
#endif

namespace gaitlab::mpi {

namespace {

int g_rank = 0;
int g_size = 1;
Stats g_stats;

void put_u64(std::string& buf, std::uint64_t v) {
  buf.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_str(std::string& buf, const std::string& s) {
  put_u64(buf, s.size());
  buf += s;
}
void put_doubles(std::string& buf, const Vector& v) {
  put_u64(buf, v.size());
  buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}
void need(const std::string& buf, std::size_t pos, std::size_t n) {
  if (n > buf.size() || pos > buf.size() - n)
    throw std::runtime_error("MPI message truncated at byte " + std::to_string(pos));
}
std::uint64_t get_u64(const std::string& buf, std::size_t& pos) {
  need(buf, pos, sizeof(std::uint64_t));
  std::uint64_t v;
  std::memcpy(&v, buf.data() + pos, sizeof v);
  pos += sizeof v;
  return v;
}
std::string get_str(const std::string& buf, std::size_t& pos) {
  const std::uint64_t n = get_u64(buf, pos);
  need(buf, pos, n);
  std::string s = buf.substr(pos, n);
  pos += n;
  return s;
}
Vector get_doubles(const std::string& buf, std::size_t& pos) {
  const std::uint64_t n = get_u64(buf, pos);
  if (n > buf.size() / sizeof(double)) need(buf, pos, buf.size() + 1);
  need(buf, pos, n * sizeof(double));
  Vector v(n);
  if (n) std::memcpy(v.data(), buf.data() + pos, n * sizeof(double));
  pos += n * sizeof(double);
  return v;
}

}  // namespace

void pack(const Evaluation& e, std::string& buf) {
  put_doubles(buf, e.objectives);
  put_u64(buf, e.feasible ? 1 : 0);
  put_str(buf, e.reason);
  put_doubles(buf, Vector{e.violation});
  put_doubles(buf, e.metrics);
}

Evaluation unpack(const std::string& buf, std::size_t& pos) {
  Evaluation e;
  e.objectives = get_doubles(buf, pos);
  e.feasible = get_u64(buf, pos) != 0;
  e.reason = get_str(buf, pos);
  const Vector v = get_doubles(buf, pos);
  if (v.size() != 1) throw std::runtime_error("MPI message: violation is not one number");
  e.violation = v[0];
  e.metrics = get_doubles(buf, pos);
  return e;
}

bool compiled() {
  return GAITLAB_HAVE_MPI != 0;
}
int rank() {
  return g_rank;
}
int size() {
  return g_size;
}
bool active() {
  return g_rank == 0 && g_size > 1;
}
Stats stats() {
  return g_stats;
}

#if GAITLAB_HAVE_MPI

namespace {

enum Tag : int { kWork = 1, kResult = 2, kStop = 3, kTask = 4, kTaskResult = 5 };
// A task reply's status.
enum TaskStatus : std::uint64_t { kTaskOk = 0, kTaskInputError = 1, kTaskFailed = 2 };

// A launcher's rank variables: mpirun (OpenMPI), srun (PMI-2, PMIx). Without one, MPI_Init would
// start a singleton run, slower to start and of no use.
bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// Polling, not a blocking receive: OpenMPI's blocking calls spin, and an idle rank spinning takes
// a core from the ranks that simulate. The sleep grows while nothing arrives (at most 0.32 ms
// late against rollouts of ~100 ms) and restarts at 10 us after each message.
void idle(unsigned& rounds) {
  const auto us = std::chrono::microseconds(10 << std::min(rounds, 5u));
  ++rounds;
  std::this_thread::sleep_for(us);
}

// Blocks (by polling) until a message from `source` (or any) with `tag` (or any) arrives and
// returns its bytes, source and tag.
std::string receive(int source, int tag, int& from, int& got_tag) {
  MPI_Status st;
  int flag = 0;
  for (unsigned rounds = 0;;) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    idle(rounds);
  }
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::string buf(static_cast<std::size_t>(n), '\0');
  MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  from = st.MPI_SOURCE;
  got_tag = st.MPI_TAG;
  return buf;
}

void send(const std::string& buf, int to, int tag) {
  MPI_Send(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// Threads a worker runs for a request of `threads`: 0 means the CPUs this rank may use (its
// affinity mask, which mpirun and srun set per rank), not every core of the node.
unsigned worker_threads(unsigned threads) {
  if (threads) return threads;
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  if (!launched()) return;
  int provided = 0;
  // Only each rank's main thread calls MPI; the Evaluator's threads only simulate.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  started_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
}

Session::~Session() {
  if (!started_) return;
  if (g_rank == 0)
    for (int w = 1; w < g_size; ++w) send({}, w, kStop);
  MPI_Finalize();
}

int Session::serve(const Factory& factory, const TaskHandler& tasks) {
  std::string held;  // the descriptor of `problem`
  std::unique_ptr<Problem> problem;
  try {
    for (;;) {
      int from = 0, tag = 0;
      const std::string msg = receive(0, MPI_ANY_TAG, from, tag);
      if (tag == kStop) return 0;
      std::size_t pos = 0;
      if (tag == kTask) {
        std::string reply;
        put_u64(reply, get_u64(msg, pos));
        const std::string task = get_str(msg, pos);
        try {
          if (!tasks) throw std::runtime_error("this program runs no tasks");
          const std::string text = tasks(task);
          put_u64(reply, kTaskOk);
          put_str(reply, text);
        } catch (const InputError& e) {
          put_u64(reply, kTaskInputError);
          put_str(reply, e.what());
        } catch (const std::exception& e) {
          put_u64(reply, kTaskFailed);
          put_str(reply, "rank " + std::to_string(g_rank) + ": " + e.what());
        }
        send(reply, 0, kTaskResult);
        continue;
      }
      const std::uint64_t chunk = get_u64(msg, pos);
      const auto threads = static_cast<unsigned>(get_u64(msg, pos));
      const std::string descriptor = get_str(msg, pos);
      const std::uint64_t n = get_u64(msg, pos);
      std::vector<Vector> points;
      for (std::uint64_t k = 0; k < n; ++k) points.push_back(get_doubles(msg, pos));
      std::string reply;
      put_u64(reply, chunk);
      const unsigned used = worker_threads(threads);
      put_u64(reply, used);
      try {
        if (!problem || descriptor != held) {
          problem.reset();
          problem = factory(descriptor);
          held = descriptor;
        }
      } catch (const std::exception& e) {
        problem.reset();
        put_u64(reply, 0);
        put_str(reply,
                "rank " + std::to_string(g_rank) + " could not build the problem: " + e.what());
        send(reply, 0, kResult);
        continue;
      }
      // The threads backend: a point that throws comes back infeasible with its reason.
      const Evaluator local(used);
      const std::vector<Evaluation> out = local.evaluate(*problem, points);
      put_u64(reply, 1);
      for (const Evaluation& e : out) pack(e, reply);
      send(reply, 0, kResult);
    }
  } catch (const std::exception& e) {
    // Rank 0 would wait for this rank's results for ever: end the job (its checkpoint stands).
    std::fprintf(stderr, "gaitlab: internal error: MPI rank %d: %s\n", g_rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return 1;
}

void evaluate_remote(const std::string& descriptor, unsigned threads,
                     const std::vector<Vector>& batch, const std::vector<std::size_t>& todo,
                     std::vector<Evaluation>& out) {
  const int workers = g_size - 1;
  // A worker's chunk is its thread count, learnt from its first reply (one point until then).
  // Each worker holds two chunks, so its next one is there when it finishes one: the round trip
  // through rank 0 is hidden behind the rollouts rather than added to each.
  constexpr int kDepth = 2;
  std::vector<std::size_t> chunk_size(g_size, 1);
  std::map<std::uint64_t, std::pair<std::size_t, std::size_t>> in_flight;  // todo[] range
  // Sends do not block (a worker may be sending its results at the same time); each buffer
  // lives until its send completes, at the latest when the batch is done.
  std::vector<std::unique_ptr<std::string>> buffers;
  std::vector<MPI_Request> requests;
  std::size_t next = 0;
  std::uint64_t serial = 0;
  std::string failure;
  auto dispatch = [&](int w) {
    const double t0 = now_s();
    const std::size_t n = std::min(chunk_size[w], todo.size() - next);
    auto msg = std::make_unique<std::string>();
    put_u64(*msg, serial);
    put_u64(*msg, threads);
    put_str(*msg, descriptor);
    put_u64(*msg, n);
    for (std::size_t k = next; k < next + n; ++k) put_doubles(*msg, batch[todo[k]]);
    requests.emplace_back();
    MPI_Isend(msg->data(), static_cast<int>(msg->size()), MPI_BYTE, w, kWork, MPI_COMM_WORLD,
              &requests.back());
    buffers.push_back(std::move(msg));
    in_flight[serial++] = {next, n};
    next += n;
    ++g_stats.chunks;
    g_stats.points += n;
    g_stats.message_s += now_s() - t0;
  };
  for (int d = 0; d < kDepth; ++d)
    for (int w = 1; w <= workers && next < todo.size(); ++w) dispatch(w);
  // Every chunk sent is received, even after a failure, so no reply is left for a later batch.
  while (!in_flight.empty()) {
    int w = 0, tag = 0;
    const std::string msg = receive(MPI_ANY_SOURCE, kResult, w, tag);
    const double t0 = now_s();
    try {
      std::size_t pos = 0;
      const auto it = in_flight.find(get_u64(msg, pos));
      if (it == in_flight.end()) throw std::runtime_error("a reply to no chunk of this batch");
      const auto [first, count] = it->second;
      in_flight.erase(it);
      chunk_size[w] = std::max<std::uint64_t>(1, get_u64(msg, pos));
      if (get_u64(msg, pos) == 0) {
        if (failure.empty()) failure = get_str(msg, pos);
      } else {
        for (std::size_t k = first; k < first + count; ++k) out[todo[k]] = unpack(msg, pos);
      }
    } catch (const std::exception& e) {
      // Unreadable: the chunk cannot be matched, so stop waiting for the rest (internal error).
      MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
      throw std::runtime_error("rank " + std::to_string(w) + ": " + e.what());
    }
    g_stats.message_s += now_s() - t0;
    if (failure.empty() && next < todo.size()) dispatch(w);
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  if (!failure.empty()) throw std::runtime_error(failure);
}

std::vector<std::string> run_tasks(
    const std::vector<std::string>& tasks,
    const std::function<void(std::size_t, const std::string&)>& done) {
  std::vector<std::string> replies(tasks.size());
  std::size_t next = 0, outstanding = 0;
  std::uint64_t status = kTaskOk;
  std::string failure;
  auto dispatch = [&](int w) {
    std::string msg;
    put_u64(msg, next);
    put_str(msg, tasks[next++]);
    send(msg, w, kTask);  // a worker takes a task only when idle: nothing can block both ways
    ++outstanding;
  };
  for (int w = 1; w < g_size && next < tasks.size(); ++w) dispatch(w);
  while (outstanding) {
    int w = 0, tag = 0;
    const std::string msg = receive(MPI_ANY_SOURCE, kTaskResult, w, tag);
    --outstanding;
    std::size_t pos = 0;
    const std::uint64_t k = get_u64(msg, pos);
    const std::uint64_t st = get_u64(msg, pos);
    std::string text = get_str(msg, pos);
    if (k >= tasks.size()) throw std::runtime_error("MPI: a reply to no task");
    if (st != kTaskOk) {
      if (failure.empty()) {
        status = st;
        failure = text;
      }
      continue;
    }
    replies[k] = std::move(text);
    if (done) done(k, replies[k]);
    if (failure.empty() && next < tasks.size()) dispatch(w);
  }
  if (status == kTaskInputError) throw InputError(failure);
  if (!failure.empty()) throw std::runtime_error(failure);
  return replies;
}

#else  // no MPI in this build: one rank, nothing to start

Session::Session(int&, char**&) {
  auto number = [](const char* name) {
    const char* v = std::getenv(name);
    return v ? std::atol(v) : -1L;
  };
  const long size = std::max(number("OMPI_COMM_WORLD_SIZE"), number("PMI_SIZE"));
  if (size <= 1) return;
  const long rank =
      std::max({number("OMPI_COMM_WORLD_RANK"), number("PMI_RANK"), number("PMIX_RANK"), 0L});
  silent_ = rank > 0;
  error_ = "this build has no MPI (CMake did not find it) but was started as " +
           std::to_string(size) +
           " ranks, each of which would run the whole command; start one process (--threads), or "
           "rebuild with MPI (libopenmpi-dev)";
}
Session::~Session() = default;
int Session::serve(const Factory&, const TaskHandler&) {
  return 0;
}
std::vector<std::string> run_tasks(const std::vector<std::string>&,
                                   const std::function<void(std::size_t, const std::string&)>&) {
  throw std::logic_error("run_tasks: this build has no MPI");
}
void evaluate_remote(const std::string&, unsigned, const std::vector<Vector>&,
                     const std::vector<std::size_t>&, std::vector<Evaluation>&) {
  throw std::logic_error("evaluate_remote: this build has no MPI");
}

#endif

}  // namespace gaitlab::mpi
