// Issue 15: the ROS master restarted under a running stage-1 job. roscpp never registers again
// with a new master, so the workers can no longer find request_shard / submit_shard and the job
// would wait for ever; the coordinator ends the goal instead (ABORTED, the reason), and the client,
// whose action connection outlives the master, receives it. The test runs its own master (on a
// port of its own), the coordinator and one slow worker, and restarts the master mid-scoring.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

// A child process in a process group of its own, killed with its group when the object goes. The
// master is rosmaster itself, not roscore: roslaunch puts the master in a session of its own,
// which a kill of roscore's group leaves running.
class ChildGroup {
 public:
  explicit ChildGroup(std::vector<std::string> argv) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
  }
  ~ChildGroup() { kill(); }
  ChildGroup(const ChildGroup&) = delete;
  ChildGroup& operator=(const ChildGroup&) = delete;
  void kill() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

std::string masterPort() { return std::getenv("FTNCFM_TEST_MASTER_PORT"); }

TEST(InfluenceMasterRestart, AJobWhoseMasterRestartsIsAbortedWithTheReason) {
  test::TempDir dir("influence_master_restart");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.file("fixture"));
  auto master = std::make_unique<ChildGroup>(
      std::vector<std::string>{"rosmaster", "--core", "-p", masterPort()});
  ASSERT_TRUE(test::waitUntil([] { return ros::master::check(); }, 120.0)) << "no master";
  ros::start();

  const std::string ns = "/influence_coordinator/";
  ros::param::set(ns + "chunk_size", 4);
  ros::param::set(ns + "chunks_per_shard", 2);
  ros::param::set(ns + "heartbeat_timeout", 2.0);
  ros::param::set(ns + "no_worker_timeout", 120.0);  // the reason must be the restart, not this
  ros::param::set(ns + "retry_after", 0.2);
  ros::param::set(ns + "lissa/power_iterations", 5);
  ros::param::set(ns + "lissa/power_batch_size", 16);
  ChildGroup coordinator({COORDINATOR_BIN});
  // 12 chunks of one second: the job is still scoring when the master goes.
  ChildGroup worker({WORKER_BIN, "_work_dir:=" + dir.file("worker"), "_chunk_delay:=1.0",
                     "_heartbeat_rate:=10.0", "_poll_period:=0.2"});

  test::ScoreClient client(ns + "score_influence");
  ASSERT_TRUE(client.connect(120.0));
  const std::string output = dir.file("out/influence.json");
  client.send(test::tinyGoal(files, output));
  ASSERT_TRUE(client.waitForFeedback(
      [](const auto& feedback) {
        for (const auto& f : feedback) {
          if (f.progress.stage == "scoring") return true;
        }
        return false;
      },
      120.0));

  master->kill();
  ASSERT_TRUE(test::waitUntil([] { return !ros::master::check(); }, 30.0));
  master = std::make_unique<ChildGroup>(
      std::vector<std::string>{"rosmaster", "--core", "-p", masterPort()});
  ASSERT_TRUE(test::waitUntil([] { return ros::master::check(); }, 120.0)) << "no new master";

  ASSERT_TRUE(client.wait(120.0)) << "the job neither finished nor reported the restart";
  EXPECT_EQ(client.state(), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client.result()->error.find("the ROS master at http://127.0.0.1:" + masterPort() +
                                        " was restarted under this node (it no longer knows "
                                        "/influence_coordinator/request_shard"),
            std::string::npos)
      << client.result()->error;
  EXPECT_FALSE(fs::exists(output));
}

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  // A master of this test's own, on a port from its pid, so it never meets another test's.
  const std::string port = std::to_string(20000 + ::getpid() % 20000);
  ::setenv("FTNCFM_TEST_MASTER_PORT", port.c_str(), 1);
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + port).c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::unsetenv("ROS_HOSTNAME");
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_influence_master_restart", ros::init_options::NoRosout);
  const int status = RUN_ALL_TESTS();
  ros::shutdown();
  return status;
}
