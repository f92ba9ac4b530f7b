#pragma once
// MPI ranks behind the Evaluator (core/evaluator.hpp), with no mpi.h here: only core/mpi.cpp is
// compiled against MPI, and only when CMake found it (GAITLAB_HAVE_MPI on that one file).
//
// Under `mpirun -np N gaitlab ...` (or srun) rank 0 runs the command; ranks 1..N-1 call serve()
// and evaluate what rank 0 hands them until it says stop (Session's destructor, on every exit of
// main). A batch reaches the workers only for a problem registered with a descriptor
// (Evaluator::set_remote): a text from which every rank builds the same problem. Work goes out
// dynamically, a chunk of the worker's thread count at a time to whichever worker is free, and
// comes back by batch index, so results never depend on the rank count. Without a launcher (no
// OMPI_/PMI_/PMIX_ rank variables) or in a build without MPI, nothing here starts MPI and every
// batch runs on local threads.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab::mpi {

// True when this build has MPI (CMake found it).
bool compiled();
// The running session's rank and size: 0 and 1 without one.
int rank();
int size();
// True on rank 0 of a session with workers: registered batches go to them.
bool active();

// The problem a descriptor names; the worker side of Evaluator::set_remote.
using Factory = std::function<std::unique_ptr<Problem>(const std::string& descriptor)>;
// Whole tasks (an experiment's runs, run_tasks below): the text of a task in, its reply out. An
// InputError it throws reaches rank 0 as an InputError, anything else as std::runtime_error.
using TaskHandler = std::function<std::string(const std::string& task)>;

// One per process, first thing in main. Starts MPI when launched by mpirun or srun (size > 1
// gives workers); the destructor on rank 0 tells every worker to stop, then finalises.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  bool worker() const { return rank() > 0; }
  // Non-empty when this process cannot take part: a build without MPI started as one of several
  // ranks (each would run the whole command into the same files). main exits 2, rank 0 saying
  // this; `silent` on the other ranks, so the message appears once.
  const std::string& error() const { return error_; }
  bool silent() const { return silent_; }
  // Worker ranks: evaluate requests with problems built by `factory` until rank 0 says stop;
  // the exit code (0, or 1 after an internal failure).
  int serve(const Factory& factory, const TaskHandler& tasks = {});

 private:
  bool started_ = false;
  std::string error_;
  bool silent_ = false;
};

// Rank 0 with workers: evaluates batch[todo[k]] into out[todo[k]] on the workers (each point
// that throws there comes back infeasible with the reason). `threads` is the per-rank request
// (0: the CPUs each rank may use). Throws std::runtime_error when a worker cannot build the
// problem: the ranks would not evaluate the same one.
void evaluate_remote(const std::string& descriptor, unsigned threads,
                     const std::vector<Vector>& batch, const std::vector<std::size_t>& todo,
                     std::vector<Evaluation>& out);

// Rank 0 with workers: runs every task on a worker with the workers' TaskHandler, one task per
// worker at a time, the next to whichever worker is free; the replies by index. `done(k, reply)`
// is called on rank 0 as each reply arrives. When a task fails, no further task is handed out,
// those under way are waited for, and the first failure is thrown (InputError or
// std::runtime_error, as the worker's handler threw it).
std::vector<std::string> run_tasks(
    const std::vector<std::string>& tasks,
    const std::function<void(std::size_t, const std::string&)>& done = {});

// The wire format of evaluations (exposed for its round-trip test): bit-exact doubles.
void pack(const Evaluation& e, std::string& buf);
// Reads one evaluation from buf at pos (advanced); std::runtime_error when truncated.
Evaluation unpack(const std::string& buf, std::size_t& pos);

// Cumulative master-side figures of this process, for `gaitlab bench`: chunks sent, points
// sent, and the seconds rank 0 spent packing, sending, receiving and unpacking (not waiting).
struct Stats {
  std::size_t chunks = 0;
  std::size_t points = 0;
  double message_s = 0.0;
};
Stats stats();

}  // namespace gaitlab::mpi
