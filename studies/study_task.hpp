#pragma once
// The MPI worker's side of every study: a task text from run_batch (studies/batch.hpp) run by the
// study that made it ("study" = "table": table_task; else the experiment's experiment_task).
#include <string>

namespace gaitlab {

std::string study_task(const std::string& task);

}  // namespace gaitlab
