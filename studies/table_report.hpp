#pragma once
// `gaitlab table`, stage 5 (render): table.md, table.csv, outcomes.csv and the NSGA-II front
// files as text and tables, from values alone (no options, no disk): testable on a made-up
// TableResult. The table's notes (what each column means) live here once; README.md and
// docs/results.md link to the rendered table.md.
#include <cstddef>
#include <string>
#include <vector>

#include "core/csv.hpp"
#include "core/physics.hpp"
#include "studies/table_analysis.hpp"
#include "studies/thesis_table.hpp"

namespace gaitlab {

// What the report says about how the table was made.
struct TableSetup {
  std::size_t seeds = 0, first_seed = 0, generations = 0;
  std::size_t ga_evaluations = 0, nsga2_generations = 0;  // studies/table_plan.hpp
  bool honest = true;
  std::size_t honest_population = 0, honest_generations = 0;
  PhysicsOptions physics;
  std::string hardware;  // "2 threads", "4 MPI worker ranks (all of each rank's CPUs)"
};

// One row of the thesis's own table (data/reference/thesis_table.csv).
struct ThesisRow {
  std::string outcome;
  double fitness, forward_m, lateral_m, rotation_deg, gyro_deg, speed_mps;
};

// "%.*f" of v.
std::string fmt(double v, int digits);
// The CLI flags that give `physics` where it is not the default (" --kp 14.3"): "Produced by".
std::string physics_flags(const PhysicsOptions& physics);

CsvTable table_csv(const TableResult& result, std::size_t seeds);
CsvTable outcomes_csv(const TableResult& result);  // the marks on front.png
CsvTable front_csv(const std::string& gait, const std::vector<FrontPoint>& front);
// `ref` empty: no comparison section. Rows are result.rows in the table's order.
std::string table_markdown(const TableSetup& setup, const TableResult& result,
                           const std::vector<ThesisRow>& ref);

}  // namespace gaitlab
