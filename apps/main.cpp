// gaitlab: one program, one subcommand per task. Exit codes: 0 success, 2 usage or input error,
// 1 internal failure. Every error is one line on stderr, whatever produced it.
#include <glog/logging.h>

#include <algorithm>
#include <iostream>

#include "apps/command.hpp"
#include "core/error.hpp"
#include "core/mpi.hpp"
#include "driver/optimise_job.hpp"
#include "studies/study_task.hpp"

namespace gaitlab::cli {

std::vector<Command>& commands() {
  static std::vector<Command> list;
  return list;
}

}  // namespace gaitlab::cli

namespace {

// One line, printable, bounded: a message may quote a file's bytes (a binary CSV) or list
// several problems on lines of their own.
std::string one_line(const std::string& what) {
  std::string flat;
  for (char c : what) {
    if (c == '\n') {
      if (!flat.empty() && flat.back() != ' ') flat += ';';
      flat += ' ';
    } else {
      flat += c;
    }
  }
  while (!flat.empty() && (flat.back() == ' ' || flat.back() == ';')) flat.pop_back();
  return gaitlab::cli::excerpt(flat, 2000);
}

int fail(int code, const std::string& kind, const std::string& what) {
  std::cerr << "gaitlab: " << kind << ": " << one_line(what) << "\n";
  return code;
}

// An argument no option took, in the subcommand or at the top: CLI11 checks required options
// before it reports extras, so `optimise --bogus` would say "--out is required" otherwise.
std::string unknown_argument(const CLI::App& app) {
  for (const auto* sub : app.get_subcommands())
    for (auto& r : sub->remaining()) return r;
  for (auto& r : app.remaining()) return r;
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres logs solver warnings through glog; the commands report their own results.
  FLAGS_minloglevel = google::GLOG_FATAL;
  // Under mpirun/srun: rank 0 runs the command below, the other ranks evaluate its batches until
  // it returns, by whatever path (the session's destructor stops them), so an exit 2 stays 2.
  gaitlab::mpi::Session mpi(argc, argv);
  if (!mpi.error().empty()) return mpi.silent() ? 2 : fail(2, "error", mpi.error());
  if (mpi.worker()) return mpi.serve(gaitlab::descriptor_problem, gaitlab::study_task);
  CLI::App app{
      "gaitlab: multi-objective optimisation of legged-robot gaits (STEVE, an octopod).\n"
      "Units are SI inside (m, s, rad); degrees only where an option says DEG."};
  app.set_version_flag("--version", std::string("gaitlab ") + GAITLAB_VERSION);
  app.require_subcommand(1);
  auto& list = gaitlab::cli::commands();
  std::sort(list.begin(), list.end(), [](auto& a, auto& b) { return a.name < b.name; });
  try {
    // Inside the try: option defaults read the data root (core/paths.hpp), and a GAITLAB_DATA
    // without gaitlab's data is the user's error, exit 2.
    for (auto& c : list) c.setup(*app.add_subcommand(c.name, c.description));
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    const std::string extra = unknown_argument(app);
    if (!extra.empty() && dynamic_cast<const CLI::RequiredError*>(&e))
      return fail(2, "error", "unknown argument '" + extra + "' (see --help)");
    return fail(2, "error", e.what());
  } catch (const gaitlab::InputError& e) {
    return fail(2, "error", e.what());
  } catch (const std::exception& e) {
    return fail(1, "internal error", e.what());
  }
  return 0;
}
