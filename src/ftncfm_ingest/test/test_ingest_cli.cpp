// The ftncfm_ingest command's faults (issue 15 item 6): an output that cannot be written, a full
// disk over a previous cache, a run killed midway and the same command again; and ingest_node's
// job (ingestToCache) refusing an unwritable cache_path before the bags.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ftncfm_core/test_support/file_bytes.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/ingest_node.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace ftncfm::ingest {
namespace {

namespace fs = std::filesystem;

using ftncfm::test::fileBytes;

class IngestCliTest : public ::testing::Test {
 protected:
  // Enough one-episode bags that the progress lines (about 150 bytes a bag) overfill a pipe of
  // one page: a run whose stderr nobody reads stops in the middle of the bags.
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("ingest_cli");
    SyntheticEpisode episode;
    episode.steps = 4;
    episode.width = episode.height = 16;
    episode.markers = true;
    bags_ = writeOneEpisodeBags(dir_->file("bags"), 80, episode);
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::vector<std::string> arguments(const std::string& output) {
    std::vector<std::string> args = {INGEST_CLI, "-o", output};
    args.insert(args.end(), bags_.begin(), bags_.end());
    return args;
  }

  // Exit status (128 + N for signal N) and output; `prefix` goes before the command.
  static std::pair<int, std::string> run(const std::string& output, const std::string& extra = "",
                                         const std::string& prefix = "") {
    std::string command = prefix;
    for (const auto& a : arguments(output)) command += a + " ";
    const std::string log = dir_->file("cli.log");
    command += extra + " > " + log + " 2>&1";
    const int raw = std::system(command.c_str());
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    return {status, fileBytes(log)};
  }

  static test::TempDir* dir_;
  static std::vector<std::string> bags_;
};
test::TempDir* IngestCliTest::dir_ = nullptr;
std::vector<std::string> IngestCliTest::bags_;

// Refused at start, exit 2, before any bag is read (they failed after the whole ingest, and a
// FIFO, standing in for /dev/full, was replaced by the cache: exit 0).
TEST_F(IngestCliTest, AnOutputThatCannotBeWrittenIsRefusedBeforeReadingABag) {
  std::ofstream(dir_->file("a_file")) << "x";
  ASSERT_EQ(::mkfifo(dir_->file("a_fifo").c_str(), 0644), 0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {dir_->file("a_file/c.ftds"), "-o '" + dir_->file("a_file/c.ftds") + "' cannot be written (" +
                                        dir_->file("a_file") + " is not a folder)"},
      {dir_->file("bags"), "-o '" + dir_->file("bags") + "' cannot be written (it is a folder)"},
      {dir_->file("a_fifo"),
       "-o '" + dir_->file("a_fifo") + "' cannot be written (not a regular file)"},
  };
  for (const auto& [output, reason] : bad) {
    SCOPED_TRACE(output);
    const auto [status, text] = run(output);
    EXPECT_EQ(status, 2) << text;
    EXPECT_NE(text.find("ftncfm_ingest: " + reason), std::string::npos) << text;
    EXPECT_EQ(text.find("[ingest] bag"), std::string::npos) << text;
  }
  EXPECT_EQ(fs::status(dir_->file("a_fifo")).type(), fs::file_type::fifo);
}

// Past the file-size limit (SIGXFSZ ignored: it killed the run without a word, a partial
// temporary left): the error names the cache, exit 1, the previous cache byte for byte as it was.
TEST_F(IngestCliTest, AFullDiskLeavesThePreviousCacheWhole) {
  const std::string cache = dir_->file("full/data.ftds");
  ASSERT_EQ(run(cache).first, 0);
  const std::string previous = fileBytes(cache);
  const auto [status, text] =
      run(cache, "--seed 5", "prlimit --fsize=" + std::to_string(previous.size() / 2) + " ");
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("ftncfm_ingest: data set cache '" + cache +
                      "': cannot write: write failed: "
                      "File too large"),
            std::string::npos)
      << text;
  EXPECT_EQ(fileBytes(cache), previous);
  for (const auto& entry : fs::directory_iterator(dir_->file("full"))) {
    EXPECT_EQ(entry.path().filename().string(), "data.ftds");
  }
}

// SIGKILL in the middle of the bags: nothing is written; the same command again gives the cache
// of an uninterrupted run byte for byte (the ingest starts over: it has no resume).
TEST_F(IngestCliTest, KilledMidIngestTheSameCommandGivesTheSameCache) {
  const std::string whole = dir_->file("whole/data.ftds");
  ASSERT_EQ(run(whole).first, 0);
  const std::string cache = dir_->file("killed/data.ftds");

  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  ASSERT_GT(::fcntl(pipe_fds[0], F_SETPIPE_SZ, 4096), 0);
  std::vector<std::string> args = arguments(cache);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::close(pipe_fds[0]);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ASSERT_GT(child, 0);
  ::close(pipe_fds[1]);
  // The pipe fills while the bags are read; a full pipe holds the child mid-ingest.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int queued = 0;
  while (::ioctl(pipe_fds[0], FIONREAD, &queued) == 0 && queued < 4096 - 256 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GE(queued, 4096 - 256) << "the ingest printed too little to stop it midway";
  ::kill(child, SIGKILL);
  int raw = 0;
  ASSERT_EQ(::waitpid(child, &raw, 0), child);
  ::close(pipe_fds[0]);
  ASSERT_TRUE(WIFSIGNALED(raw) && WTERMSIG(raw) == SIGKILL);
  EXPECT_FALSE(fs::exists(cache));
  if (fs::exists(dir_->file("killed"))) {
    EXPECT_TRUE(fs::is_empty(dir_->file("killed")));
  }

  const auto [status, text] = run(cache);
  ASSERT_EQ(status, 0) << text;
  EXPECT_EQ(fileBytes(cache), fileBytes(whole));
}

// Issue 15: a folder was refused as "bag file does not exist", and with every bag skipped the
// error was glued to the progress line. A folder now stands for its bags (the same cache as
// naming them), and the error starts a line of its own, every bag's reason under it.
TEST_F(IngestCliTest, AFolderStandsForItsBagsAndAFailureStartsALineOfItsOwn) {
  // The folder's bags named one by one (bags_ is in name order).
  const std::string listed = dir_->file("listed/data.ftds");
  ASSERT_EQ(run(listed).first, 0);
  const std::string log = dir_->file("folder.log");
  const std::string from_folder = dir_->file("folder/data.ftds");
  const std::string command = std::string(INGEST_CLI) + " -o " + from_folder + " " +
                              dir_->file("bags") + " > " + log + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << fileBytes(log);
  EXPECT_TRUE(fileBytes(from_folder) == fileBytes(listed)) << "the folder's cache differs";

  fs::create_directories(dir_->file("bad"));
  for (const std::string name : {"a", "b"})
    std::ofstream(dir_->file("bad/" + name + ".bag")) << "x";
  const std::string failed = dir_->file("failed.log");
  const std::string bad_command = std::string(INGEST_CLI) + " -o " + dir_->file("bad.ftds") +
                                  " --on_bad_episode skip " + dir_->file("bad") + " > " + failed +
                                  " 2>&1";
  const int raw = std::system(bad_command.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string text = fileBytes(failed);
  EXPECT_NE(text.find(" MB \nftncfm_ingest: no samples: 2 bags, 0 episodes (0 kept, 2 skipped"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n  skipped a/*: bag '" + dir_->file("bad/a.bag") + "': cannot read"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n  skipped b/*: bag '" + dir_->file("bad/b.bag") + "': cannot read"),
            std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(dir_->file("bad.ftds")));
}

// The node's goals and its run-once mode go through ingestToCache: a cache_path that cannot be
// written is refused naming it before any bag is opened (here the bags do not even exist).
// ingest_bench makes its bag folder (`make bench`'s default /tmp/ftncfm_bench did not exist on a
// fresh machine: "Error opening file: .../ftncfm_ingest_bench_PID.bag", exit 1), and names one it
// cannot make before any bag is written.
TEST(IngestBench, MakesItsBagFolderAndNamesOneItCannotMake) {
  test::TempDir tmp("ingest_bench_dir", test::TempDir::kPerTest);
  const auto run = [&](const std::string& dir, const std::string& out) {
    const std::string log = tmp.file("bench.log");
    const std::string command =
        std::string(INGEST_BENCH) +
        " --sizes 0.002 --compressed-sizes 0 --width 32 --height 24 --dir '" + dir + "' --out '" +
        out + "' > '" + log + "' 2>&1";
    const int raw = std::system(command.c_str());
    return std::pair{WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw), fileBytes(log)};
  };
  const std::string out = tmp.file("results/ingest_bench.json");
  const auto [status, text] = run(tmp.file("not/yet/made"), out);
  EXPECT_EQ(status, 0) << text;
  EXPECT_TRUE(fs::is_directory(tmp.file("not/yet/made")));
  EXPECT_NE(fileBytes(out).find("\"mb_per_second\""), std::string::npos) << text;

  std::ofstream(tmp.file("a_file")) << "x";
  const auto [refused, reason] = run(tmp.file("a_file/bags"), tmp.file("other.json"));
  EXPECT_EQ(refused, 1) << reason;
  EXPECT_NE(
      reason.find("ingest_bench: cannot make the bag folder --dir " + tmp.file("a_file/bags")),
      std::string::npos)
      << reason;
  EXPECT_FALSE(fs::exists(tmp.file("other.json")));
}

TEST(IngestNodeJob, AnUnwritableCachePathIsRefusedBeforeTheBags) {
  test::TempDir dir("ingest_node_job");
  std::ofstream(dir.file("a_file")) << "x";
  IngestParams params;
  params.bag_paths = {dir.file("no_such.bag")};
  try {
    ingestToCache(
        params, dir.file("a_file/data.ftds"), [](const Progress&, const std::string&) {},
        CancelToken());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()), "cache_path '" + dir.file("a_file/data.ftds") +
                                             "' cannot be written (" + dir.file("a_file") +
                                             " is not a folder)");
  }
}

}  // namespace
}  // namespace ftncfm::ingest
