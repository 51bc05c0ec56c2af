#include "core/base/subprocess.h"

#include <gtest/gtest.h>

#include <csignal>

namespace kinevo::core {
namespace {

TEST(RunProcess, CapturesOutputAndExitCode) {
  auto r = RunProcess({"/bin/sh", "-c", "printf out; printf err >&2; exit 3"});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->exit_code, 3);
  EXPECT_EQ(r->signal, 0);
  EXPECT_FALSE(r->timed_out);
  EXPECT_EQ(r->out, "out");
  EXPECT_EQ(r->err, "err");
}

TEST(RunProcess, PassesArgumentsAsTheyAre) {
  auto r = RunProcess({"/bin/sh", "-c", "printf '%s|' \"$@\"", "sh", "a b", "", "c'd"});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->out, "a b||c'd|");
}

TEST(RunProcess, LargeOutputOnBothStreamsDoesNotDeadlock) {
  // More than a pipe holds on each stream at once.
  auto r = RunProcess({"/bin/sh", "-c", "head -c 300000 /dev/zero; head -c 200000 /dev/zero >&2"});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->exit_code, 0);
  EXPECT_EQ(r->out.size(), 300000u);
  EXPECT_EQ(r->err.size(), 200000u);
}

TEST(RunProcess, ACrashIsAResult) {
  auto r = RunProcess({"/bin/sh", "-c", "kill -ABRT $$"});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->signal, SIGABRT);
  EXPECT_EQ(r->exit_code, -1);
  EXPECT_EQ(SignalName(r->signal), "SIGABRT");
  EXPECT_EQ(SignalName(SIGSEGV), "SIGSEGV");
  EXPECT_EQ(SignalName(64), "signal 64");
}

TEST(RunProcess, TheDeadlineKillsTheChild) {
  RunProcessOptions options;
  options.timeout_seconds = 0.2;
  auto r = RunProcess({"/bin/sleep", "20"}, options);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_TRUE(r->timed_out);
  EXPECT_EQ(r->signal, SIGKILL);
}

TEST(RunProcess, TooMuchOutputStopsTheChild) {
  RunProcessOptions options;
  options.max_output_bytes = 1000;
  auto r = RunProcess({"/bin/sh", "-c", "head -c 100000 /dev/zero; sleep 20"}, options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "/bin/sh: wrote more than 1000 bytes; stopped it");
}

TEST(RunProcess, AMissingProgramIsAnError) {
  auto r = RunProcess({"/nonexistent/kinevo-import", "x.fbx"});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("/nonexistent/kinevo-import: cannot start it: ", 0), 0u)
      << r.message();
  EXPECT_FALSE(RunProcess({}).ok());
}

TEST(ExecutableBeside, FindsOnlyExecutableFilesInTheProgramsFolder) {
  EXPECT_NE(ExecutableBeside("core_subprocess_test"), "");
  EXPECT_EQ(ExecutableBeside("core_subprocess_test")
                .substr(ExecutableBeside("core_subprocess_test").size() - 21),
            "/core_subprocess_test");
  EXPECT_EQ(ExecutableBeside("no-such-program"), "");
  EXPECT_EQ(ExecutableBeside("CMakeFiles"), "");  // a folder, not a program
}

}  // namespace
}  // namespace kinevo::core
