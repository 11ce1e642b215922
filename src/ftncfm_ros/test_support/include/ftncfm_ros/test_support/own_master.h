// For tests that restart the ROS master under running nodes (issue 15): processes started in a
// process group of their own and killed with it, and a master of the test's own on a port from
// its pid. Header-only, test use only (not installed).
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <ros/master.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_ros/test_support/action_test_client.h"

namespace ftncfm::test {

// A child process in a process group of its own, killed with its group when the object goes.
// `output_path` not empty: the child's stdout and stderr go to that file.
class ChildGroup {
 public:
  explicit ChildGroup(std::vector<std::string> argv, const std::string& output_path = "") {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      if (!output_path.empty()) {
        const int fd = ::open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) ::_exit(126);
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
      }
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    group_ = pid_;
  }
  ~ChildGroup() { kill(); }
  ChildGroup(const ChildGroup&) = delete;
  ChildGroup& operator=(const ChildGroup&) = delete;
  void kill() {
    if (group_ > 0) ::kill(-group_, SIGKILL);  // what the child started too, after it exited
    group_ = -1;
    if (pid_ <= 0) return;
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  // Sends `sig` to the child's group (SIGSTOP / SIGCONT: a process that is away, not gone).
  void signal(int sig) {
    if (group_ > 0) ::kill(-group_, sig);
  }
  // The child's exit status once it has exited by itself within timeout_s (128 + N: killed by
  // signal N, as a shell says), nullopt while it still runs.
  std::optional<int> waitExit(double timeout_s) {
    if (pid_ <= 0) return exit_status_;
    int status = 0;
    if (!waitUntil([&] { return ::waitpid(pid_, &status, WNOHANG) == pid_; }, timeout_s)) {
      return std::nullopt;
    }
    pid_ = -1;
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return exit_status_;
  }

 private:
  pid_t pid_ = -1;
  pid_t group_ = -1;
  std::optional<int> exit_status_;
};

// Call in main() before ros::init: ROS_MASTER_URI becomes http://127.0.0.1:<port from the pid>
// (20000-31999, below the kernel's ephemeral ports), so the test's master never meets another's.
inline void useOwnMasterPort() {
  const std::string port = std::to_string(20000 + ::getpid() % 12000);
  ::setenv("FTNCFM_TEST_MASTER_PORT", port.c_str(), 1);
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + port).c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::unsetenv("ROS_HOSTNAME");
}

inline std::string ownMasterPort() { return std::getenv("FTNCFM_TEST_MASTER_PORT"); }

// The master itself, not roscore: roslaunch puts the master in a session of its own, which a
// kill of roscore's group leaves running.
inline std::vector<std::string> ownMasterCommand() {
  return {"rosmaster", "--core", "-p", ownMasterPort()};
}

// Starts the test's master; null when it does not answer within timeout_s.
inline std::unique_ptr<ChildGroup> startOwnMaster(double timeout_s) {
  auto master = std::make_unique<ChildGroup>(ownMasterCommand());
  if (!waitUntil([] { return ros::master::check(); }, timeout_s)) return nullptr;
  return master;
}

// Kills `master`, waits until it no longer answers and starts a new one on the same port: a
// master restarted under running nodes, as they see it. False when either wait times out.
inline bool restartOwnMaster(std::unique_ptr<ChildGroup>& master, double timeout_s) {
  master->kill();
  if (!waitUntil([] { return !ros::master::check(); }, timeout_s)) return false;
  master = startOwnMaster(timeout_s);
  return master != nullptr;
}

// The main() of such a test: the port set before ros::init (which reads ROS_MASTER_URI), no
// rosout (the master is started by the test itself), then every test.
inline int runOwnMasterTests(int argc, char** argv, const std::string& name) {
  useOwnMasterPort();
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, name, ros::init_options::NoRosout);
  const int status = RUN_ALL_TESTS();
  ros::shutdown();
  return status;
}

}  // namespace ftncfm::test
