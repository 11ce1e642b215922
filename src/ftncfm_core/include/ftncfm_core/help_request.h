#pragma once
// Every tool answers --help (or -h) with its usage on stdout and exit status 0, before it reads,
// trains, renders or writes anything (scripts/check_tool_help.py runs every tool so in `make test`).
#include <cstring>
#include <iostream>

namespace ftncfm {

// True if argv holds --help or -h anywhere; `usage` has then been printed to stdout, and the
// caller returns 0 at once.
inline bool printUsageIfHelpRequested(int argc, char** argv, const char* usage) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::cout << usage << std::flush;
      return true;
    }
  }
  return false;
}

}  // namespace ftncfm
