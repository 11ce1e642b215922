// runProcess: arguments reach the program verbatim (no shell: ';' and quotes stay text), the
// environment additions apply, exit codes and signals come back, a missing program is an error.
#include "ftncfm_core/subprocess.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ftncfm {
namespace {

TEST(RunProcess, ArgumentsReachTheProgramVerbatimWithoutAShell) {
  const ProcessResult r =
      runProcess({"/usr/bin/printf", "%s|", "a b", "x; touch /tmp/ftncfm_never", "'q'"}, {}, true);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "a b|x; touch /tmp/ftncfm_never|'q'|");
}

TEST(RunProcess, EnvironmentExitCodesAndMissingPrograms) {
  const ProcessResult env = runProcess({"/bin/sh", "-c", "printf %s \"$FTNCFM_TEST_VALUE\""},
                                       {"FTNCFM_TEST_VALUE=42"}, true);
  EXPECT_EQ(env.output, "42");
  EXPECT_EQ(runProcess({"/bin/sh", "-c", "exit 7"}).exit_code, 7);
  EXPECT_EQ(runProcess({"/bin/sh", "-c", "kill -9 $$"}).exit_code, 128 + 9);
  EXPECT_THROW(runProcess({"/nonexistent/program"}), std::runtime_error);
  EXPECT_THROW(runProcess({}), std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm
