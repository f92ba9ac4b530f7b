#include "studies/study_task.hpp"

#include <toml++/toml.h>

#include "studies/experiment.hpp"
#include "studies/thesis_table.hpp"

namespace gaitlab {

std::string study_task(const std::string& task) {
  const toml::table t = toml::parse(task);
  if (t["study"].value_or(std::string()) == "table") return table_task(task);
  return experiment_task(task);
}

}  // namespace gaitlab
