#pragma once
// Running a helper program (tools/plot_front.py under Python) without a shell: the arguments
// reach it as they are, so a path holding a quote, a space or `$(...)` is only a path.
#include <string>
#include <vector>

namespace gaitlab {

// Runs argv[0] (looked up on PATH when it has no '/') with argv, waits, and returns its exit
// code; -1 when it could not be started or did not exit normally. quiet_stdout / quiet_stderr
// send that stream to /dev/null.
int run_program(const std::vector<std::string>& argv, bool quiet_stdout = true,
                bool quiet_stderr = false);

}  // namespace gaitlab
