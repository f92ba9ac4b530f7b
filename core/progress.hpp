#pragma once
// Progress reporting for long jobs: one line per step, e.g.
//   generation 3/50  evaluations 400  best speed 0.12 m/s  elapsed 12.3 s  ETA 45.6 s
// The ETA is the mean wall time per step reported in this session times the steps left, so a
// resumed job does not count the steps it inherited. The clock is injectable so tests check the
// arithmetic without timing anything.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

namespace gaitlab {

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
};

// Throws InputError naming the violated field.
void validate(const ProgressOptions& options);

class Progress {
 public:
  explicit Progress(ProgressOptions options);

  // Report that the job now stands at `step` after `evaluations` evaluations in total; prints
  // the line unless quiet and returns it (without the newline) either way.
  std::string report(std::size_t step, std::size_t evaluations, const std::string& summary = "");

  // Seconds since construction.
  double elapsed() const;
  // Mean seconds per report so far times (total - step); negative when nothing reported yet.
  double eta(std::size_t step) const;
  std::size_t reports() const { return reports_; }

  // The line for the given figures (pure; exposed for tests).
  static std::string format_line(const std::string& label, std::size_t step, std::size_t total,
                                 std::size_t evaluations, const std::string& summary,
                                 double elapsed_s, double eta_s);

 private:
  ProgressOptions options_;
  double t0_ = 0.0;
  std::size_t reports_ = 0;
};

}  // namespace gaitlab
