#pragma once
// Progress reporting for long jobs, e.g.
//   generation 3/50  evaluations 400  best speed 0.12 m/s  elapsed 12.3 s  ETA 45.6 s
// On a terminal (stderr a tty) it is one line redrawn in place (carriage return, erase to the end
// of the line, cut to the terminal's width) and ended with a newline by the last report or
// finish(); elsewhere (a log file, a pipe, a test's stream) every report is its own line.
// The ETA is the mean wall time per step reported in this session times the steps left, so a
// resumed job does not count the steps it inherited; the job's last report has ETA 0 whether it
// reached `total` or stopped early (an optimiser's own stopping rule). Reports within a step
// (report_partial: a run inside an experiment) count its done fraction. The clock is injectable
// so tests check the arithmetic without timing anything.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

namespace gaitlab {

enum class ProgressMode {
  automatic,  // overwrite when writing to std::cerr and stderr is a terminal, else lines
  overwrite,  // one line redrawn in place
  lines,      // one line per report
};

struct ProgressOptions {
  std::string label = "generation";  // default "generation": word before "k/G"
  std::size_t total = 0;             // default 0: G, the step count at the end; must be > 0
  // default 0: the step the job stands at before this session's first report (a resumed run's
  // checkpoint generation); a fresh run reports step 0 (its initial population) as a step.
  std::size_t start = 0;
  // default false: true when one report may advance several steps (steps are evaluations, say):
  // the ETA is then the wall time per step since `start`, not per report, times the steps left.
  bool steps_per_report_vary = false;
  bool quiet = false;             // default false: true prints nothing
  std::ostream* out = nullptr;    // default nullptr: std::cerr
  std::function<double()> clock;  // default empty: monotonic seconds from std::chrono::steady_clock
  ProgressMode mode = ProgressMode::automatic;  // default automatic: see ProgressMode
  // default 10 s: in lines mode, report_partial prints at most one line per this many seconds
  // (a log gets a sign of life, not a line per generation of every run); must be >= 0.
  double partial_interval_s = 10.0;
  // default 0: every report() prints. Else the reports that take their summary as a function
  // print at most one line per this many seconds (redrawn lines: per the lesser of this and
  // 0.1 s), the first and the last always; the others count for the ETA unprinted, and their
  // summary is never built (a front's hypervolume each generation cost a fast run more than its
  // optimiser did). Must be >= 0.
  double min_interval_s = 0.0;
  std::size_t width = 0;  // default 0: the terminal's width (overwrite mode cuts lines to it)
  bool show_evaluations = true;  // default true: false leaves "evaluations N" out (bench stages)
};

// Throws InputError naming the violated field.
void validate(const ProgressOptions& options);

class Progress {
 public:
  explicit Progress(ProgressOptions options);
  ~Progress();  // finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Report that the job now stands at `step` after `evaluations` evaluations in total; prints
  // the line unless quiet and returns it (without the newline) either way. `last`: the job ends
  // here (ETA 0, the overwritten line is ended), also when it stopped before `total`.
  std::string report(std::size_t step, std::size_t evaluations, const std::string& summary = "",
                     bool last = false);
  // The same, rate-limited by min_interval_s: `summary` is called only for a line that prints.
  // Returns the line, or "" when none printed.
  std::string report(std::size_t step, std::size_t evaluations,
                     const std::function<std::string()>& summary, bool last);
  // Report from inside the step after `step`: `fraction` (clamped to 0..1) of it is done. The
  // line shows `step` and the ETA counts the fraction; it is not a step (reports() unchanged).
  std::string report_partial(std::size_t step, double fraction, std::size_t evaluations,
                             const std::string& summary = "");
  // Ends an overwritten line with a newline (so later output starts on its own line); no-op
  // otherwise and when called again.
  void finish();

  // Seconds since construction.
  double elapsed() const;
  // Mean seconds per report so far times (total - step); negative when nothing reported yet.
  double eta(std::size_t step) const;
  std::size_t reports() const { return reports_; }
  bool overwrites() const { return overwrite_; }

  // The line for the given figures (pure; exposed for tests).
  static std::string format_line(const std::string& label, std::size_t step, std::size_t total,
                                 std::size_t evaluations, const std::string& summary,
                                 double elapsed_s, double eta_s);

 private:
  void print(const std::string& line, bool last);
  std::string format(std::size_t step, std::size_t evaluations, const std::string& summary,
                     double elapsed_s, double eta_s) const;
  // Steps done this session before the current report (fraction not included).
  double done_steps(std::size_t step) const;

  ProgressOptions options_;
  double t0_ = 0.0;
  std::size_t reports_ = 0;
  bool overwrite_ = false;
  bool pending_ = false;  // an overwritten line not yet ended
  double last_partial_ = -1e300;
  double last_line_ = -1e300;  // elapsed() of the last rate-limited line printed
};

}  // namespace gaitlab
