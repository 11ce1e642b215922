// ingest_bench: ingest throughput (MB/s of bag file) and peak RSS at several bag sizes.
// Each size is generated, then ingested in a fresh child process (exec of this binary) so peaks
// do not carry over; the child's ru_maxrss comes from wait4(). Writes
// docs/results/ingest_bench.json.
//   ingest_bench [--sizes 0.25,1,2] [--width 640] [--height 480] [--dir /tmp]
//                [--out docs/results/ingest_bench.json]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace {

namespace fs = std::filesystem;

constexpr uint32_t kStepsPerEpisode = 100;

// Episodes of the recorder's layout, split by markers, until the bag reaches `bytes`.
void generate(const std::string& path, uint64_t bytes, int width, int height) {
  ftncfm::ingest::SyntheticBagWriter writer(path);
  ftncfm::ingest::SyntheticEpisode e;
  e.steps = kStepsPerEpisode;
  e.width = width;
  e.height = height;
  e.markers = true;
  e.task = "push";
  e.scene_spec = R"({"objects": [], "seed": 0})";
  for (uint32_t i = 0; writer.bytes() < bytes; ++i) {
    e.index = i;
    e.start_s = 1.0 + i * (kStepsPerEpisode / e.rate_hz + 1.0);
    e.instruction = i % 2 ? "push the red cube left of the bowl" : "pick the ball";
    writer.write(e);
  }
  writer.close();
}

// Child: ingest one bag, print "seconds samples dataset_bytes".
int ingestChild(const std::string& path) {
  ftncfm::ingest::IngestParams params;
  params.bag_paths = {path};
  params.segmentation = ftncfm::ingest::Segmentation::kMarkers;
  const auto start = std::chrono::steady_clock::now();
  const ftncfm::ingest::IngestResult result = ftncfm::ingest::ingestBags(params);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  uint64_t dataset_bytes = 0;
  for (const auto& s : result.dataset.samples) {
    dataset_bytes += s.obs.image.rgb.size() + 4 * (s.obs.state.size() + s.action.size());
  }
  std::printf("%.6f %zu %llu\n", seconds, result.dataset.samples.size(),
              static_cast<unsigned long long>(dataset_bytes));
  return 0;
}

struct ChildResult {
  std::string output;
  double peak_rss_mb = 0;
};

ChildResult runChild(const std::vector<std::string>& args) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipe_fd[1], STDOUT_FILENO);
    close(pipe_fd[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  close(pipe_fd[1]);
  ChildResult result;
  char buffer[256];
  ssize_t n;
  while ((n = read(pipe_fd[0], buffer, sizeof(buffer))) > 0) result.output.append(buffer, n);
  close(pipe_fd[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("child " + args[1] + " failed (status " + std::to_string(status) +
                             ")");
  }
  result.peak_rss_mb = usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc == 3 && std::string(argv[1]) == "--child-ingest") return ingestChild(argv[2]);
    if (argc == 6 && std::string(argv[1]) == "--child-generate") {
      generate(argv[2], std::stoull(argv[3]), std::stoi(argv[4]), std::stoi(argv[5]));
      return 0;
    }
    const std::string usage =
        "usage: ingest_bench [--sizes 0.25,1,2 (GB)] [--width 640] [--height 480] [--dir /tmp]\n"
        "                    [--out docs/results/ingest_bench.json]\n"
        "Writes synthetic bags of each size under --dir, times ingesting each in a child process\n"
        "(throughput, peak RSS) and writes the rows to --out.\n";
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::cout << usage;  // and nothing else: no bag written, no results touched
        return 0;
      }
    }
    if ((argc - 1) % 2 != 0) {
      std::cerr << "ingest_bench: every option takes a value\n" << usage;
      return 2;
    }
    std::vector<double> sizes = {0.25, 1.0, 2.0};
    int width = 640, height = 480;
    std::string dir = "/tmp", out = "docs/results/ingest_bench.json";
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string arg = argv[i], value = argv[i + 1];
      if (arg == "--sizes") {
        sizes.clear();
        std::stringstream list(value);
        for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stod(item));
      } else if (arg == "--width") {
        width = std::stoi(value);
      } else if (arg == "--height") {
        height = std::stoi(value);
      } else if (arg == "--dir") {
        dir = value;
      } else if (arg == "--out") {
        out = value;
      } else {
        std::cerr << "ingest_bench: unknown option " << arg << "\n" << usage;
        return 2;
      }
    }
    nlohmann::json doc = {{"train_samples_per_second", nullptr}};
    if (std::ifstream existing(out); existing) {
      try {
        doc = nlohmann::json::parse(existing);  // keep what others filled in
      } catch (const std::exception&) {
      }
    }
    nlohmann::json rows = nlohmann::json::array();
    for (double gb : sizes) {
      const std::string path = dir + "/ftncfm_ingest_bench_" + std::to_string(getpid()) + ".bag";
      const auto bytes = static_cast<uint64_t>(gb * (1ull << 30));
      runChild({"ingest_bench", "--child-generate", path, std::to_string(bytes),
                std::to_string(width), std::to_string(height)});
      const double file_mb = fs::file_size(path) / 1e6;
      ChildResult child;
      try {
        child = runChild({"ingest_bench", "--child-ingest", path});
      } catch (...) {
        fs::remove(path);
        throw;
      }
      fs::remove(path);
      double seconds = 0;
      unsigned long long samples = 0, dataset_bytes = 0;
      std::sscanf(child.output.c_str(), "%lf %llu %llu", &seconds, &samples, &dataset_bytes);
      const nlohmann::json row = {{"bag_gb", gb},
                                  {"bag_mb", file_mb},
                                  {"mb_per_second", file_mb / seconds},
                                  {"peak_rss_mb", child.peak_rss_mb},
                                  {"samples", samples},
                                  {"dataset_mb", dataset_bytes / 1e6}};
      std::cout << row.dump() << std::endl;
      rows.push_back(row);
    }
    doc["ingest"] = rows;
    doc["ingest_setup"] =
        "synthetic bags in the recorder's layout, uncompressed, " + std::to_string(width) + "x" +
        std::to_string(height) +
        " rgb8 images resized to 64x64, 100-step episodes split by "
        "markers; one fresh process per size; dataset_mb = the kept samples' own bytes";
    fs::create_directories(fs::path(out).parent_path());
    std::ofstream(out) << doc.dump(2) << "\n";
    std::cout << "wrote " << out << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ingest_bench: " << e.what() << "\n";
    return 1;
  }
}
