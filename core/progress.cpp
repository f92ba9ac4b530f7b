#include "core/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/error.hpp"

namespace gaitlab {

namespace {
double steady_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string fixed1(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::size_t terminal_width() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 80;
}
}  // namespace

void validate(const ProgressOptions& options) {
  if (options.total == 0) throw InputError("progress: total must be > 0 (got 0)");
  if (options.start > options.total)
    throw InputError("progress: start (" + std::to_string(options.start) +
                     ") must not exceed total (" + std::to_string(options.total) + ")");
  if (options.label.empty()) throw InputError("progress: label must not be empty");
  if (!(options.min_interval_s >= 0))
    throw InputError("progress: min_interval_s must be >= 0 (got " +
                     std::to_string(options.min_interval_s) + ")");
  if (!(options.partial_interval_s >= 0))
    throw InputError("progress: partial_interval_s must be >= 0 (got " +
                     std::to_string(options.partial_interval_s) + ")");
}

Progress::Progress(ProgressOptions options) : options_(std::move(options)) {
  validate(options_);
  if (!options_.clock) options_.clock = steady_seconds;
  t0_ = options_.clock();
  overwrite_ = options_.mode == ProgressMode::overwrite ||
               (options_.mode == ProgressMode::automatic && options_.out == nullptr &&
                isatty(STDERR_FILENO));
  if (overwrite_ && options_.width == 0) options_.width = terminal_width();
}

Progress::~Progress() {
  finish();
}

double Progress::elapsed() const {
  return options_.clock() - t0_;
}

double Progress::eta(std::size_t step) const {
  if (reports_ == 0) return -1.0;
  const double per_step = elapsed() / static_cast<double>(reports_);
  const std::size_t left = step < options_.total ? options_.total - step : 0;
  return per_step * static_cast<double>(left);
}

std::string Progress::format_line(const std::string& label, std::size_t step, std::size_t total,
                                  std::size_t evaluations, const std::string& summary,
                                  double elapsed_s, double eta_s) {
  std::string line = label + " " + std::to_string(step) + "/" + std::to_string(total) +
                     "  evaluations " + std::to_string(evaluations);
  if (!summary.empty()) line += "  " + summary;
  line += "  elapsed " + fixed1(elapsed_s) + " s";
  line += eta_s < 0 ? std::string("  ETA ?") : "  ETA " + fixed1(eta_s) + " s";
  return line;
}

std::string Progress::format(std::size_t step, std::size_t evaluations, const std::string& summary,
                             double elapsed_s, double eta_s) const {
  std::string line =
      format_line(options_.label, step, options_.total, evaluations, summary, elapsed_s, eta_s);
  if (!options_.show_evaluations) {
    const std::string field = "  evaluations " + std::to_string(evaluations);
    line.erase(line.find(field), field.size());
  }
  return line;
}

double Progress::done_steps(std::size_t step) const {
  return options_.steps_per_report_vary
             ? static_cast<double>(step > options_.start ? step - options_.start : 0)
             : static_cast<double>(reports_);
}

void Progress::print(const std::string& line, bool last) {
  if (options_.quiet) return;
  std::ostream& out = options_.out ? *options_.out : std::cerr;
  if (overwrite_) {
    // A line longer than the terminal would wrap, and the carriage return would then redraw
    // only its last row.
    const std::size_t room = options_.width > 1 ? options_.width - 1 : line.size();
    out << '\r' << line.substr(0, room) << "\x1b[K";
    pending_ = !last;
    if (last) out << '\n';
  } else {
    out << line << '\n';
  }
  out.flush();
}

std::string Progress::report(std::size_t step, std::size_t evaluations, const std::string& summary,
                             bool last) {
  ++reports_;
  // One clock read so elapsed and ETA agree with each other.
  const double el = elapsed();
  const std::size_t left = step < options_.total ? options_.total - step : 0;
  const double done = done_steps(step);
  // The last report has nothing left, also when the job stopped before `total` (an NLopt run
  // converged, say): the steps not run are not time still to come.
  const double eta_s = last ? 0.0 : done > 0 ? el / done * static_cast<double>(left) : -1.0;
  std::string line = format(step, evaluations, summary, el, eta_s);
  print(line, last);
  return line;
}

std::string Progress::report(std::size_t step, std::size_t evaluations,
                             const std::function<std::string()>& summary, bool last) {
  const double interval =
      overwrite_ ? std::min(options_.min_interval_s, 0.1) : options_.min_interval_s;
  const double el = elapsed();
  if (!last && reports_ > 0 && el - last_line_ < interval) {
    ++reports_;  // a step all the same, for the ETA
    return "";
  }
  last_line_ = el;
  return report(step, evaluations, options_.quiet ? std::string() : summary(), last);
}

std::string Progress::report_partial(std::size_t step, double fraction, std::size_t evaluations,
                                     const std::string& summary) {
  fraction = std::isnan(fraction) ? 0.0 : std::clamp(fraction, 0.0, 1.0);
  const double el = elapsed();
  const double left =
      static_cast<double>(step < options_.total ? options_.total - step : 0) - fraction;
  const double done = done_steps(step) + fraction;
  const double eta_s = done > 0 ? el / done * std::max(left, 0.0) : -1.0;
  std::string line = format(step, evaluations, summary, el, eta_s);
  if (overwrite_ || el - last_partial_ >= options_.partial_interval_s) {
    last_partial_ = el;
    print(line, false);
  }
  return line;
}

void Progress::finish() {
  if (!pending_ || options_.quiet) return;
  std::ostream& out = options_.out ? *options_.out : std::cerr;
  out << '\n';
  out.flush();
  pending_ = false;
}

}  // namespace gaitlab
