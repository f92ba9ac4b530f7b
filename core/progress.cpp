#include "core/progress.hpp"

#include <chrono>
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
}  // namespace

void validate(const ProgressOptions& options) {
  if (options.total == 0) throw InputError("progress: total must be > 0 (got 0)");
  if (options.start > options.total)
    throw InputError("progress: start (" + std::to_string(options.start) +
                     ") must not exceed total (" + std::to_string(options.total) + ")");
  if (options.label.empty()) throw InputError("progress: label must not be empty");
}

Progress::Progress(ProgressOptions options) : options_(std::move(options)) {
  validate(options_);
  if (!options_.clock) options_.clock = steady_seconds;
  t0_ = options_.clock();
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

std::string Progress::report(std::size_t step, std::size_t evaluations,
                             const std::string& summary) {
  ++reports_;
  // One clock read so elapsed and ETA agree with each other.
  const double el = elapsed();
  const std::size_t left = step < options_.total ? options_.total - step : 0;
  const double done = options_.steps_per_report_vary
                          ? static_cast<double>(step > options_.start ? step - options_.start : 0)
                          : static_cast<double>(reports_);
  const double eta_s = done > 0 ? el / done * static_cast<double>(left) : -1.0;
  std::string line =
      format_line(options_.label, step, options_.total, evaluations, summary, el, eta_s);
  if (!options_.quiet) {
    std::ostream& out = options_.out ? *options_.out : std::cerr;
    out << line << '\n';
    out.flush();
  }
  return line;
}

}  // namespace gaitlab
