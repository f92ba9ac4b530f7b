#pragma once
// Options several subcommands share, and the checks behind them, declared once: each limit is
// stated here, checked by a CLI11 validator before any command runs, and shown in --help.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace gaitlab::cli {

// Limits of the shared options (inclusive).
inline constexpr std::uint64_t kMaxSeed = 4294967295u;  // 2^32 - 1
inline constexpr std::uint64_t kMaxThreads = 1024;
inline constexpr std::uint64_t kMaxPopulation = 100000;
inline constexpr std::uint64_t kMaxGenerations = 1000000;
inline constexpr std::uint64_t kMaxEvaluations = 1000000000;
inline constexpr std::uint64_t kMaxSeeds = 1000;     // runs per cell / training seeds
inline constexpr std::uint64_t kMaxObjectives = 20;  // DTLZ objectives
inline constexpr std::uint64_t kMaxFrontPoints = 1000000;
inline constexpr std::uint64_t kMaxWfgParameter = 10000;  // WFG's k and l
inline constexpr double kMaxSimSeconds = 3600;            // simulated time of one rollout, s
inline constexpr double kMaxCoordinate = 10;              // |x|, |y|, |z| of a foot point, m
inline constexpr double kMaxAngle = 10;                   // |joint angle| given to fk / ik, rad
inline constexpr double kMaxWalkSpeed = 1;                // m/s, 4x the tripod space's upper bound
// The others section (0.7 kg in the URDF); 99 kg is the documented weight test.
inline constexpr double kMinOthersMass = 0.01, kMaxOthersMass = 100;  // kg

// A whole number in [lo, hi], written as plain decimal digits: no sign, fraction, exponent or
// hex, so "-6" is refused instead of wrapping to 2^64 - 6 and "1e23" instead of saturating.
CLI::Validator count_in(std::uint64_t lo, std::uint64_t hi);
// A finite decimal number in [lo, hi] (NaN and inf are refused); `unit` is shown with the range.
CLI::Validator real_in(double lo, double hi, const std::string& unit);
// An existing regular file: a folder, device or pipe (/dev/zero) is refused before it is read.
CLI::Validator regular_file();

// Unsigned options with their range (a lower bound of 0 needs no mention).
CLI::Option* add_count(CLI::App& app, const std::string& flag, std::size_t& value,
                       const std::string& help, std::uint64_t lo, std::uint64_t hi);
CLI::Option* add_seed(CLI::App& app, std::uint64_t& seed, const std::string& help = "Random seed");
// "K/N" with 1 <= K <= N (--shard of table and experiment); InputError naming --shard otherwise.
void parse_shard(const std::string& text, std::size_t& index, std::size_t& count);

CLI::Option* add_threads(CLI::App& app, unsigned& threads,
                         const std::string& help = "Worker threads (0: all cores)");
CLI::Option* add_json(CLI::App& app, bool& json,
                      const std::string& help = "Machine-readable output on stdout");
// --quiet: no progress line (core/progress.hpp), the one name in every long command.
CLI::Option* add_quiet(CLI::App& app, bool& quiet);
// --seconds of one rollout: at least one control period, at most kMaxSimSeconds.
CLI::Option* add_sim_seconds(CLI::App& app, double& seconds);
// --urdf, a robot description file.
CLI::Option* add_urdf(CLI::App& app, std::string& urdf);
// --out: required, or (required = false) with the variable's value shown as its default. An empty
// path is refused: it would mean the working folder.
CLI::Option* add_out(CLI::App& app, std::string& out, const std::string& help,
                     bool required = true);
// --position and --distance: WFG's k and l (0, not given: the problem's default k = 2(M - 1),
// l = 20), for the commands that take --problem.
void add_wfg_parameters(CLI::App& app, std::size_t& position, std::size_t& distance);
// --problem NAME[:M] of a benchmark command (truefront, evaluate, indicators; `purpose` starts its
// help), with the WFG --position/--distance beside it.
CLI::Option* add_benchmark_problem(CLI::App& app, std::string& problem, std::size_t& position,
                                   std::size_t& distance, const std::string& purpose);
// InputError naming the flag when --position or --distance is given for a problem that is not
// WFG (wfg1..wfg9); the library checks the values themselves (multiple of M - 1, even l).
void check_wfg_parameters(const std::string& problem, std::size_t position, std::size_t distance);
// A file the command reads (checked with regular_file()).
CLI::Option* add_input_file(CLI::App& app, const std::string& flag, std::string& path,
                            const std::string& help);

// "1.5,2,-3" -> {1.5, 2, -3}, strictly: each item a plain decimal number (no hex, no empty item,
// no trailing comma, no spaces), finite and within [lo, hi]; a wrong count (expected > 0) too.
std::vector<double> parse_list(const std::string& text, const std::string& what,
                               std::size_t expected = 0, double lo = -1e300, double hi = 1e300);
// "a,b" -> {"a", "b"}: no empty item and no name twice.
std::vector<std::string> parse_names(const std::string& text, const std::string& what);

// The optimisers' own settings for --help: "nsga2: eta_c (20), p_c (0.9), ...; moead: ...".
std::string settings_help();

// Text from a file or from the user, fit to quote in a one-line message: non-printable bytes
// as \xNN, cut after `limit` characters.
std::string excerpt(const std::string& text, std::size_t limit = 80);

}  // namespace gaitlab::cli
