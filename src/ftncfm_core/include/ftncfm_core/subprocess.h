// Running another program without a shell (issue 15: no parameter reaches a shell): the arguments
// go to the program as they are, so a path with spaces, quotes or ';' is a path, not a command.
// Used by the benches that time the Python references.
#pragma once

#include <string>
#include <vector>

namespace ftncfm {

struct ProcessResult {
  int exit_code = -1;  // the program's exit status; 128 + N when signal N ended it
  std::string output;  // stdout and stderr together, when captured
};

// Runs argv[0] (looked up in PATH when it has no '/') with argv, this process's environment plus
// `extra_env` ("NAME=value", overriding), and waits. capture_output: stdout and stderr are read
// into the result instead of passing through. Throws std::runtime_error when the program cannot
// be started at all.
ProcessResult runProcess(const std::vector<std::string>& argv,
                         const std::vector<std::string>& extra_env = {},
                         bool capture_output = false);

}  // namespace ftncfm
