#include "studies/table_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/stats.hpp"
#include "core/csv.hpp"

namespace gaitlab {

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string physics_flags(const PhysicsOptions& physics) {
  const PhysicsOptions d;
  std::string out;
  // Appended piece by piece: `" --kp " + text` trips GCC 12's false -Wrestrict here.
  if (physics.engine != d.engine) out.append(" --engine ").append(engine_name(physics.engine));
  if (physics.substeps != d.substeps)
    out.append(" --substeps ").append(std::to_string(physics.substeps));
  if (physics.servo != d.servo) out.append(" --servo ").append(servo_name(physics.servo));
  if (physics.kp != d.kp) out.append(" --kp ").append(format_double(physics.kp));
  if (physics.kd != d.kd) out.append(" --kd ").append(format_double(physics.kd));
  return out;
}

CsvTable outcomes_csv(const TableResult& result) {
  CsvTable marks;
  marks.comments = {"gaitlab table: the table's outcomes (thesis protocol, then honest rows)",
                    "units: speed m/s; lateral m (|drift|); rotation deg; gyro deg"};
  marks.columns = {"name", "speed", "lateral", "rotation", "gyro"};
  for (auto& r : result.rows)
    marks.rows.push_back({r.outcome, format_double(r.speed_mps),
                          format_double(std::abs(r.lateral_m)), format_double(r.rotation_deg),
                          format_double(r.gyro_deg)});
  return marks;
}

CsvTable front_csv(const std::string& gait, const std::vector<FrontPoint>& front) {
  CsvTable csv;
  csv.comments = {
      "gaitlab table: NSGA-II fronts (feasible, non-dominated) on gait " + gait + ", every seed",
      "objectives: speed:max,lateral:min,rotation:min,gyro:min",
      "units: speed m/s; lateral m (|drift|); rotation deg; gyro deg; fitness "
      "eq. (19)"};
  csv.columns = {"seed", "speed", "lateral", "rotation", "gyro", "fitness", "slip_ratio"};
  for (const FrontPoint& p : front)
    csv.rows.push_back({std::to_string(p.seed), format_double(p.figures[0]),
                        format_double(p.figures[1]), format_double(p.figures[2]),
                        format_double(p.figures[3]), format_double(p.fitness),
                        format_double(p.slip_ratio)});
  return csv;
}

CsvTable table_csv(const TableResult& result, std::size_t seeds) {
  CsvTable csv;
  csv.comments = {
      "gaitlab table: the thesis's results table reproduced (5 s rollouts, fitness eq. 19)",
      "units: forward_m lateral_m m; rotation_deg gyro_deg deg; speed_mps m/s; "
      "ratios dimensionless; evaluations = rollouts per run",
      "trained rows: the GA run with the median best fitness over the seeds; honest rows: the "
      "fastest walk over the seeds whose NSGA-II run met every honesty constraint "
      "(feasible_seeds); best_trained rows: the GA run with the highest best fitness (the "
      "thesis reported one chosen run); *_q1/_q3 are quartiles over those seeds; speed_ci_lo/hi: "
      "trained rows' 95% percentile bootstrap interval of the median speed over the seeds "
      "(10000 resamples; m/s; nan for other rows)",
      "units: leg_contact_steps control steps; max_sector_deg deg (largest |hip yaw - psi|); "
      "torque_reversals count over 5 s; *_fine: the same walk at substeps_fine physics "
      "sub-steps (4x the table's; m/s, m, deg, 1); converged 1 when no figure moved past its "
      "tolerance (robots/steve/convergence.hpp), worst the figure that moved most",
      "*_other: the same walk on other_engine (m/s, deg, 1; nan without a second engine); "
      "transfer_ratio = speed_mps_other / speed_mps_own, speed_mps_own the walk re-run here "
      "(robust_* rows' figures are the worse engine's); engine_specific 1 when |transfer_ratio - "
      "1| "
      "> 0.25 or an honest-row constraint met here breaks there (broken_other)"};
  csv.columns = {"outcome",
                 "fitness",
                 "forward_m",
                 "lateral_m",
                 "rotation_deg",
                 "gyro_deg",
                 "speed_mps",
                 "fitness_q1",
                 "fitness_q3",
                 "speed_q1",
                 "speed_q3",
                 "speed_ci_lo",
                 "speed_ci_hi",
                 "slip_ratio",
                 "support_ratio",
                 "unreachable_updates",
                 "evaluations",
                 "seeds",
                 "seed",
                 "slides",
                 "leg_contact_steps",
                 "max_sector_deg",
                 "left_sector",
                 "feasible_seeds",
                 "torque_reversals",
                 "chatters",
                 "converged",
                 "worst",
                 "substeps_fine",
                 "speed_mps_fine",
                 "lateral_m_fine",
                 "rotation_deg_fine",
                 "gyro_deg_fine",
                 "slip_ratio_fine",
                 "max_sector_deg_fine",
                 "other_engine",
                 "speed_mps_other",
                 "rotation_deg_other",
                 "gyro_deg_other",
                 "slip_ratio_other",
                 "transfer_ratio",
                 "speed_mps_own",
                 "engine_specific",
                 "broken_other"};
  for (auto& r : result.rows)
    csv.rows.push_back({r.outcome,
                        format_double(r.fitness),
                        format_double(r.forward_m),
                        format_double(r.lateral_m),
                        format_double(r.rotation_deg),
                        format_double(r.gyro_deg),
                        format_double(r.speed_mps),
                        format_double(r.fitness_q1),
                        format_double(r.fitness_q3),
                        format_double(r.speed_q1),
                        format_double(r.speed_q3),
                        format_double(r.speed_ci_lo),
                        format_double(r.speed_ci_hi),
                        format_double(r.slip_ratio),
                        format_double(r.support_ratio),
                        format_double(r.unreachable_updates),
                        std::to_string(r.evaluations),
                        std::to_string(r.seed ? seeds : 0),
                        std::to_string(r.seed),
                        r.slides ? "1" : "0",
                        format_double(r.leg_contact_steps),
                        format_double(r.max_sector_deg),
                        r.left_sector ? "1" : "0",
                        std::to_string(r.feasible_seeds),
                        std::to_string(r.torque_reversals),
                        r.chatters ? "1" : "0",
                        r.converged ? "1" : "0",
                        r.worst,
                        std::to_string(r.substeps_fine),
                        format_double(r.speed_fine),
                        format_double(r.lateral_fine),
                        format_double(r.rotation_fine),
                        format_double(r.gyro_fine),
                        format_double(r.slip_fine),
                        format_double(r.sector_fine),
                        r.other_engine,
                        format_double(r.speed_other),
                        format_double(r.rotation_other),
                        format_double(r.gyro_other),
                        format_double(r.slip_other),
                        format_double(r.transfer),
                        format_double(r.speed_own),
                        r.engine_specific ? "1" : "0",
                        r.broken_other});
  return csv;
}

namespace {

// The row named `outcome`, or null.
const TableRow* find_row(const TableResult& result, const std::string& outcome) {
  for (const TableRow& r : result.rows)
    if (r.outcome == outcome) return &r;
  return nullptr;
}

// The trained rows against the thesis's: its speed and ratio inside our 95% interval of the
// median or not, and its one reported run beside our best of seeds (like with like).
std::string against_thesis(const TableResult& result, const std::vector<ThesisRow>& ref) {
  auto thesis = [&](const std::string& outcome) -> const ThesisRow* {
    for (const ThesisRow& r : ref)
      if (r.outcome == outcome) return &r;
    return nullptr;
  };
  const TableRow* basic = find_row(result, "basic");
  const ThesisRow* thesis_basic = thesis("basic");
  if (!basic || !thesis_basic) return "";
  std::ostringstream md;
  md << "\n### Against the thesis, with uncertainty\n\nThe thesis reports one chosen training "
        "run per gait (thesis.md lines 613–617), not a median, so its trained rows are set "
        "beside our median seed's 95% interval and beside our best seed. × Basic is each "
        "table's own ratio to its own untrained basic row (ours is one deterministic rollout, "
        "so the ratio's interval is the speed's divided by it).\n\n| Gait | Thesis speed (m/s; × "
        "Basic) | Our median (m/s; × Basic) | Our 95% CI (m/s; × Basic) | Thesis inside the CI: "
        "speed; × Basic | Our best of seeds (m/s; × Basic) |\n|---|---|---|---|---|---|\n";
  for (const char* gait : {"basic", "tripod"}) {
    const std::string name = std::string("trained_") + gait;
    const TableRow* r = find_row(result, name);
    const TableRow* b = find_row(result, "best_" + name);
    const ThesisRow* t = thesis(name);
    if (!r || !t || std::isnan(r->speed_ci_lo)) continue;
    const double tr = t->speed_mps / thesis_basic->speed_mps, s0 = basic->speed_mps;
    const Interval ratio{r->speed_ci_lo / s0, r->speed_ci_hi / s0};
    const Interval speed{r->speed_ci_lo, r->speed_ci_hi};
    auto where = [](const Interval& ci, double v) {
      return ci.contains(v) ? std::string("yes") : v < ci.lo ? "no (below)" : "no (above)";
    };
    md << "| " << gait << " | " << fmt(t->speed_mps, 4) << " (" << fmt(tr, 2) << "×) | "
       << fmt(r->speed_mps, 4) << " (" << fmt(r->speed_mps / s0, 2) << "×) | " << fmt(speed.lo, 4)
       << "–" << fmt(speed.hi, 4) << " (" << fmt(ratio.lo, 2) << "–" << fmt(ratio.hi, 2) << "×) | "
       << where(speed, t->speed_mps) << "; " << where(ratio, tr) << " | "
       << (b ? fmt(b->speed_mps, 4) + " (" + fmt(b->speed_mps / s0, 2) + "×, seed " +
                   std::to_string(b->seed) + ")"
             : std::string("–"))
       << " |\n";
  }
  return md.str();
}

// The robust rows against the honest ones: what scoring on both engines costs in speed, and
// what it buys in transfer.
std::string robust_section(const TableResult& result) {
  std::ostringstream md;
  bool any = false;
  for (const char* gait : {"basic", "tripod"}) {
    const TableRow* h = find_row(result, std::string("honest_") + gait);
    const TableRow* r = find_row(result, std::string("robust_") + gait);
    if (!h || !r) continue;
    if (!any) {
      md << "\n## Walks that transfer: honest rows trained on both engines\n\nThe robust rows "
            "are the honest rows' runs (same constraints, budget and seeds) with every point "
            "scored on both engines by the worse of the two, objectives and honesty metrics "
            "alike (`gaitlab optimise --engines bullet,mujoco`); their table figures are the "
            "worse engine's. Speeds in m/s; transfer = speed on the other engine / speed on "
            "this one.\n\n| Gait | Honest: here | Honest: other engine (transfer) | Robust: "
            "worse engine | Robust: here | Robust: other engine (transfer) | Robust gives up, "
            "here |\n|---|---|---|---|---|---|---|\n";
      any = true;
    }
    auto speed = [](const TableRow& row, double v) {
      return row.seed ? fmt(v, 4) : std::string("– (no seed met the constraints)");
    };
    md << "| " << gait << " | " << speed(*h, h->speed_mps) << " | "
       << (h->seed && !h->other_engine.empty()
               ? fmt(h->speed_other, 4) + " (" + fmt(h->transfer, 2) + "×)"
               : std::string("–"))
       << " | " << speed(*r, r->speed_mps) << " | " << speed(*r, r->speed_own) << " | "
       << (r->seed ? fmt(r->speed_other, 4) + " (" + fmt(r->transfer, 2) + "×)" : std::string("–"))
       << " | "
       << (h->seed && r->seed ? fmt(100.0 * (1.0 - r->speed_own / h->speed_mps), 1) + "%"
                              : std::string("–"))
       << " |\n";
  }
  return md.str();
}

}  // namespace

std::string table_markdown(const TableSetup& s, const TableResult& result,
                           const std::vector<ThesisRow>& ref) {
  auto row_of = [&](const std::string& outcome) -> const TableRow& {
    if (const TableRow* r = find_row(result, outcome)) return *r;
    throw std::logic_error("gaitlab table: no row " + outcome);
  };
  std::ostringstream md;
  md << "# STEVE: the thesis's results table, reproduced and extended\n\n";
  md << "Produced by `gaitlab table --seeds " << s.seeds
     << (s.first_seed != 1 ? " --first-seed " + std::to_string(s.first_seed) : "")
     << " --generations " << s.generations << physics_flags(s.physics)
     << (s.honest ? " --honest-population " + std::to_string(s.honest_population) +
                        " --honest-generations " + std::to_string(s.honest_generations)
                  : std::string(" --no-honest"))
     << "` in " << fmt(result.seconds, 1) << " s of wall time on " << s.hardware << ": "
     << result.evaluations << " rollouts of 5 s (" << fmt(result.evaluations * 5.0 / 60.0, 0)
     << " min of simulated walking; the thesis ran every rollout in real time in Webots)";
  if (result.resumed_jobs)
    md << ", " << result.resumed_jobs << " of its optimisation jobs resumed from `--work` (their "
       << "own run time, summed over sessions: " << fmt(result.job_seconds, 0) << " s)";
  md << ".\n\n";
  md << "Protocol: rollouts of 5 s, fitness eq. (19) = 1000·Y − (10·X)² − rotation − gyro/2; GA "
        "population 10 with 40% elites, "
     << s.generations << " generations (" << s.ga_evaluations << " rollouts per run), seeds "
     << s.first_seed << ".." << s.first_seed + s.seeds - 1
     << ". Trained rows show the run with the median best fitness, with the 95% bootstrap "
        "interval of the median speed over the seeds (percentile method, 10,000 resamples); "
        "best_trained rows show the run with the highest best fitness, as the thesis reported "
        "one chosen run; the IQR columns give the spread over seeds. Angles in degrees.\n\n";
  const double basic_speed = result.rows[0].speed_mps;
  md << "## Ours\n\n| Outcome | Fitness | Forward Distance (m) | Lateral Distance (m) | Rotation "
        "(degrees) | Orientation (degrees) | Speed (m/s) | × Basic | Speed 95% CI (m/s; × Basic) | "
        "Fitness IQR | Speed IQR (m/s) "
        "| Slip | Support | Leg contacts | Sector (degrees) | Servo reversals | Converged: at 4× "
        "finer steps, speed, slip, rotation, orientation | Other engine: speed (transfer), slip, "
        "rotation, orientation | Rollouts "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (auto& r : result.rows) {
    md << "| " << r.outcome << (r.slides ? " ⚠ slides" : "")
       << (r.left_sector ? " ⚠ leaves sector" : "") << (r.chatters ? " ⚠ chatters" : "")
       << (r.converged ? "" : " ⚠ not converged") << (r.engine_specific ? " ⚠ engine-specific" : "")
       << " | " << fmt(r.fitness, 2) << " | " << fmt(r.forward_m, 4) << " | " << fmt(r.lateral_m, 5)
       << " | " << fmt(r.rotation_deg, 4) << " | " << fmt(r.gyro_deg, 4) << " | "
       << fmt(r.speed_mps, 5) << " | " << fmt(r.speed_mps / basic_speed, 2) << "× | ";
    if (!std::isnan(r.speed_ci_lo))
      md << fmt(r.speed_ci_lo, 4) << "–" << fmt(r.speed_ci_hi, 4) << " ("
         << fmt(r.speed_ci_lo / basic_speed, 2) << "–" << fmt(r.speed_ci_hi / basic_speed, 2)
         << "×) | ";
    else
      md << "– | ";
    if (r.seed)
      md << fmt(r.fitness_q1, 1) << "–" << fmt(r.fitness_q3, 1) << " | " << fmt(r.speed_q1, 4)
         << "–" << fmt(r.speed_q3, 4);
    else
      md << "– | –";
    md << " | " << fmt(r.slip_ratio, 3) << " | " << fmt(r.support_ratio, 3) << " | "
       << fmt(r.leg_contact_steps, 0) << " | " << fmt(r.max_sector_deg, 2) << " | "
       << r.torque_reversals << " | " << (r.converged ? "yes" : "no (" + r.worst + ")") << ": "
       << fmt(r.speed_fine, 4) << ", " << fmt(r.slip_fine, 3) << ", " << fmt(r.rotation_fine, 1)
       << ", " << fmt(r.gyro_fine, 1) << " | ";
    if (r.other_engine.empty())
      md << "– | ";
    else
      md << fmt(r.speed_other, 4) << " (" << fmt(r.transfer, 2) << "×), " << fmt(r.slip_other, 3)
         << ", " << fmt(r.rotation_other, 1) << ", " << fmt(r.gyro_other, 1)
         << (r.broken_other.empty() ? "" : "; breaks " + r.broken_other) << " | ";
    md << r.evaluations << " |\n";
  }
  if (!ref.empty()) {
    md << "\n## The thesis (Webots), for comparison\n\n| Outcome | Fitness | Forward Distance (m) "
          "| Lateral Distance (m) | Rotation (degrees) | Orientation (degrees) | Speed (m/s) | × "
          "Basic |\n|---|---|---|---|---|---|---|---|\n";
    for (auto& r : ref)
      md << "| " << r.outcome << " | " << fmt(r.fitness, 2) << " | " << fmt(r.forward_m, 4) << " | "
         << fmt(r.lateral_m, 5) << " | " << fmt(r.rotation_deg, 4) << " | " << fmt(r.gyro_deg, 4)
         << " | " << fmt(r.speed_mps, 5) << " | " << fmt(r.speed_mps / ref[0].speed_mps, 2)
         << "× |\n";
    md << against_thesis(result, ref);
  }
  md << "\nBoth presets command 0.05 m/s: the thesis gives no commanded speed for its tripod (its "
        "tripod row is the speed it measured), so what the tripod gait itself adds is measured "
        "here, not put in. Slip is the feet's summed horizontal travel in stance contact over "
        "the travel of the body points they stood under (0: planted, 1: dragged along); a row "
        "over 0.1 is flagged ⚠: it gains distance partly by sliding its feet, as the thesis's "
        "trained walk once slid on its back legs. Support is the share of control steps with the "
        "centre of mass over the support polygon. Leg contacts: control steps in which links of "
        "two legs touch. Sector: the largest measured |hip yaw − ψ|; over 22.5° a leg left its "
        "own 45° sector (the thesis's self-collision avoidance) and the row is flagged. Servo "
        "reversals: physics steps in which a servo's torque jumped from beyond +0.5 to beyond "
        "−0.5 N·m or back (an integrator chattering); over "
     << kChatterReversals
     << " the row is flagged ⚠ chatters. Converged: the same walk re-run at 2× and 4× finer "
        "physics steps (`gaitlab converge`); a row whose speed, slip or lateral distance moves "
        "more than 5% (lateral at least 5 mm, slip at least 0.01), or rotation, orientation or "
        "sector more than 5% or 1°, whichever is larger, is flagged ⚠ not converged: part of "
        "its figure was made by the integrator. Other engine: the same walk on the other physics "
        "engine (Bullet or MuJoCo, `--engine`); transfer is its speed there over its speed here, "
        "and a row whose transfer is off 1 by more than 25%, or that breaks there an honest-row "
        "constraint it met here, is flagged ⚠ engine-specific: its figure belongs to one "
        "simulator. Physics: "
     << (s.physics.engine == PhysicsOptions::Engine::bullet ? std::string()
                                                            : s.physics.engine_description() + ", ")
     << s.physics.substeps << " sub-steps per control step, servo " << s.physics.servo_description()
     << ", solver " << s.physics.solver_description() << ".\n";
  if (!result.honest.empty()) {
    md << "\n## Honest rows: as fast as a walk can go without sliding, rolling or leaving its "
          "sectors\n\nSpeed, maximised by NSGA-II (constraint-domination: feasible first, then "
          "by violation), population "
       << s.honest_population << ", " << s.honest_generations << " generations ("
       << s.honest_population * (1 + s.honest_generations)
       << " rollouts per seed), the same seeds, under: slip ≤ 0.2, no leg–leg contact, every hip "
          "yaw inside its sector, support ≥ 0.95, and rotation and gyro no worse than the "
          "thesis's trained row of the gait. The row is the fastest such walk over the seeds (its "
          "fitness is eq. (19) of that walk); the speed IQR and every seed's best are shown, "
          "since the search, not the physics, decides most seeds. Target "
          "(issue 12): the honest basic at ≥ 2× "
          "the untrained basic's speed, the honest tripod at ≥ 3× the untrained tripod's.\n\n"
          "| Gait | Constraints | Speed (m/s) | Target (m/s) | Reached | Seeds with an honest "
          "walk | Best speed per seed (m/s) |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t g = 0; g < result.honest.size(); ++g) {
      const auto& h = result.honest[g];
      const TableRow& r = row_of("honest_" + h.gait);
      std::string cs;
      for (auto& c : h.constraints) cs += (cs.empty() ? "" : ", ") + c;
      const double target = h.target_factor * h.untrained_speed;
      md << "| " << h.gait << " | " << cs << " | " << fmt(h.speed_mps, 4) << " ("
         << fmt(h.speed_mps / h.untrained_speed, 2) << "× untrained) | " << fmt(target, 4) << " ("
         << fmt(h.target_factor, 0) << "×) | "
         << (r.feasible_seeds == 0   ? "no honest walk"
             : h.speed_mps >= target ? "yes"
                                     : "no, " + fmt(100.0 * h.speed_mps / target, 0) + "%")
         << " | " << r.feasible_seeds << "/" << s.seeds << " | ";
      for (std::size_t i = 0; i < h.seed_speeds.size(); ++i)
        md << (i ? ", " : "")
           << (std::isnan(h.seed_speeds[i]) ? std::string("none") : fmt(h.seed_speeds[i], 4));
      md << " |\n";
    }
    md << "\nWhat binds: the honest row's walk re-run with only its commanded speed raised "
          "(everything else as trained). The first constraint to break is the one that stops the "
          "optimiser.\n\n| Gait | Commanded (m/s) | Reached (m/s) | × untrained | Constraints "
          "broken |\n|---|---|---|---|---|\n";
    for (const auto& h : result.honest)
      for (const auto& step : h.ladder) {
        std::string broken;
        for (auto& b : step.broken) broken += (broken.empty() ? "" : "; ") + b;
        md << "| " << h.gait << " | " << fmt(step.commanded_mps, 4) << " | "
           << fmt(step.achieved_mps, 4) << " | " << fmt(step.achieved_mps / h.untrained_speed, 2)
           << "× | " << (broken.empty() ? "none" : broken) << " |\n";
      }
  }
  md << "\n## Past the thesis: NSGA-II on (speed, lateral, rotation, gyro), same budget\n\n"
        "Population 10, "
     << s.nsga2_generations
     << " generations per seed (the last one cut to the GA's rollout budget). Hypervolume in the "
        "minimised space (−speed, |lateral|, rotation, "
        "gyro) against the reference point r = nadir of (NSGA-II front ∪ GA final population) + "
        "10% of its range, per seed; medians over seeds. Eq. (19) rises with speed and falls "
        "with |lateral|, rotation and gyro, so a front point that dominates the median GA row is "
        "also at least as fit: the second count bounds the first.\n\n";
  md << "| Gait | Rollouts/run | HV NSGA-II | HV GA population | r (median seed) | Front "
        "dominates or equals the median GA row | Front holds a point at least as fit (eq. 19) | "
        "Knee point (speed, lateral, rotation, gyro) | Fastest no worse in rotation and gyro "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  auto vec = [](const std::vector<double>& v) {
    if (v.empty()) return std::string("none");
    std::string text = "(";
    text.append(fmt(v[0], 4)).append(", ").append(fmt(v[1], 4)).append(", ");
    return text.append(fmt(v[2], 2)).append(", ").append(fmt(v[3], 2)).append(")");
  };
  for (auto& p : result.pareto)
    md << "| " << p.gait << " | " << p.evaluations << " | " << fmt(p.hv_nsga2, 4) << " | "
       << fmt(p.hv_ga, 4) << " | (" << fmt(p.reference[0], 3) << ", " << fmt(p.reference[1], 3)
       << ", " << fmt(p.reference[2], 1) << ", " << fmt(p.reference[3], 1) << ") | "
       << p.dominating_seeds << "/" << s.seeds << " seeds | " << p.fitter_seeds << "/" << s.seeds
       << " seeds | " << vec(p.knee) << " | " << vec(p.fastest) << " |\n";
  md << robust_section(result);
  md << "\n## BOBYQA refinement of the trained basic walk\n\n`nlopt:LN_BOBYQA` from "
        "`params/trained_basic.toml` (fitness "
     << fmt(result.refine_start, 2) << "): " << result.refine_evaluations
     << " extra rollouts, fitness gain " << fmt(result.refine_gain, 2) << ".\n";
  // Relative to this folder, so the text does not depend on where --out is.
  md << "\n![NSGA-II fronts with the table's outcomes](front.png)\n\nReplay any row from this "
        "folder: `gaitlab walk --params params/<outcome>.toml`.\n";
  return md.str();
}

}  // namespace gaitlab
