// ingest_bench: ingest throughput (MB/s of bag file) and peak RSS at several bag sizes, each beside
// the raw read speed of the same file in the same run (warm cache), the ceiling ingest can reach.
// Each size is generated, then ingested in a fresh child process (exec of this binary) so peaks
// do not carry over; the child's ru_maxrss comes from wait4(). lz4 and bz2 bags are extra rows.
// Writes docs/results/ingest_bench.json; options: see the usage in main.
#include <fcntl.h>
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

#include "ftncfm_core/load_average.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace {

namespace fs = std::filesystem;

constexpr uint32_t kStepsPerEpisode = 100;

// Episodes of the recorder's layout, split by markers, until the bag reaches `bytes`; a
// compressed bag until its images alone hold `bytes` before compression (its file is smaller).
void generate(const std::string& path, uint64_t bytes, int width, int height,
              const std::string& compression) {
  ftncfm::ingest::SyntheticBagWriter writer(path, compression);
  ftncfm::ingest::SyntheticEpisode e;
  e.steps = kStepsPerEpisode;
  e.width = width;
  e.height = height;
  e.markers = true;
  e.task = "push";
  e.scene_spec = R"({"objects": [], "seed": 0})";
  const uint64_t episode_image_bytes = uint64_t{kStepsPerEpisode} * width * height * 3;
  uint64_t image_bytes = 0;
  for (uint32_t i = 0; (compression == "none" ? writer.bytes() : image_bytes) < bytes; ++i) {
    image_bytes += episode_image_bytes;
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

// MB/s of reading the whole file into nothing, as `cat file > /dev/null` does, after one read that
// puts it in the page cache: what ingest could reach if decoding cost nothing.
double readCeilingMbPerSecond(const std::string& path) {
  std::vector<char> block(1 << 20);
  double seconds = 0;
  uint64_t total = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const int fd = open(path.c_str(), O_RDONLY);
    if (fd < 0) throw std::runtime_error("cannot open " + path + " to time reading it");
    const auto start = std::chrono::steady_clock::now();
    total = 0;
    for (ssize_t n; (n = read(fd, block.data(), block.size())) > 0;) total += n;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    close(fd);
  }
  return total / 1e6 / seconds;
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
    if (argc == 7 && std::string(argv[1]) == "--child-generate") {
      generate(argv[2], std::stoull(argv[3]), std::stoi(argv[4]), std::stoi(argv[5]), argv[6]);
      return 0;
    }
    const std::string usage =
        "usage: ingest_bench [--sizes 0.25,1,2,4 (GB)] [--compressed-sizes 0.25 (GB; lz4 and bz2\n"
        "                    bags, reported, not goals; 0 = none)] [--width 640] [--height 480]\n"
        "                    [--dir /tmp] [--out docs/results/ingest_bench.json]\n"
        "Writes synthetic bags of each size under --dir, times reading each (warm cache, the\n"
        "ceiling) and ingesting it in a child process (throughput, peak RSS), and writes the rows\n"
        "to --out.\n";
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
    std::vector<double> sizes = {0.25, 1.0, 2.0, 4.0}, compressed_sizes = {0.25};
    const auto parseSizes = [](const std::string& text) {
      std::vector<double> list;
      std::stringstream in(text);
      for (std::string item; std::getline(in, item, ',');) {
        if (std::stod(item) > 0) list.push_back(std::stod(item));
      }
      return list;
    };
    int width = 640, height = 480;
    std::string dir = "/tmp", out = "docs/results/ingest_bench.json";
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string arg = argv[i], value = argv[i + 1];
      if (arg == "--sizes") {
        sizes = parseSizes(value);
      } else if (arg == "--compressed-sizes") {
        compressed_sizes = parseSizes(value);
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
    // The bags' folder is made here (the default BENCH_DIR of `make bench` does not exist on a
    // fresh machine); one that cannot be made is an error naming it, before any work.
    std::error_code dir_error;
    fs::create_directories(dir, dir_error);
    if (dir_error || !fs::is_directory(dir)) {
      std::cerr << "ingest_bench: cannot make the bag folder --dir " << dir << ": "
                << (dir_error ? dir_error.message() : "not a folder") << "\n";
      return 1;
    }
    nlohmann::json doc = {{"train_samples_per_second", nullptr}};
    if (std::ifstream existing(out); existing) {
      try {
        doc = nlohmann::json::parse(existing);  // keep what others filled in
      } catch (const std::exception&) {
      }
    }
    std::vector<std::pair<double, std::string>> bags;  // size in GB, compression
    for (double gb : sizes) bags.emplace_back(gb, "none");
    for (const char* compression : {"lz4", "bz2"}) {
      for (double gb : compressed_sizes) bags.emplace_back(gb, compression);
    }
    nlohmann::json rows = nlohmann::json::array(), compressed_rows = nlohmann::json::array();
    const double load_at_start = ftncfm::loadAverage1Min();
    for (const auto& [gb, compression] : bags) {
      const std::string path = dir + "/ftncfm_ingest_bench_" + std::to_string(getpid()) + ".bag";
      const auto bytes = static_cast<uint64_t>(gb * (1ull << 30));
      runChild({"ingest_bench", "--child-generate", path, std::to_string(bytes),
                std::to_string(width), std::to_string(height), compression});
      const double file_mb = fs::file_size(path) / 1e6;
      ChildResult child;
      double ceiling = 0;
      try {
        ceiling = readCeilingMbPerSecond(path);
        child = runChild({"ingest_bench", "--child-ingest", path});
      } catch (...) {
        fs::remove(path);
        throw;
      }
      fs::remove(path);
      double seconds = 0;
      unsigned long long samples = 0, dataset_bytes = 0;
      std::sscanf(child.output.c_str(), "%lf %llu %llu", &seconds, &samples, &dataset_bytes);
      // bag_gb is the size asked for; a compressed bag holds that much before compression.
      const nlohmann::json row = {{"bag_gb", gb},
                                  {"compression", compression},
                                  {"bag_mb", file_mb},
                                  {"mb_per_second", file_mb / seconds},
                                  {"read_ceiling_mb_per_second", ceiling},
                                  {"fraction_of_ceiling", file_mb / seconds / ceiling},
                                  {"peak_rss_mb", child.peak_rss_mb},
                                  {"samples", samples},
                                  {"samples_per_second", samples / seconds},
                                  {"dataset_mb", dataset_bytes / 1e6},
                                  {"load_average_1min", ftncfm::loadAverage1Min()}};
      std::cout << row.dump() << std::endl;
      (compression == "none" ? rows : compressed_rows).push_back(row);
    }
    doc["ingest"] = rows;
    doc["ingest_compressed"] = compressed_rows;
    doc["ingest_load_average_1min_at_start"] = load_at_start;
    doc["ingest_setup"] =
        "synthetic bags in the recorder's layout, uncompressed (ingest_compressed: lz4, bz2), " +
        std::to_string(width) + "x" +
        std::to_string(height) +
        " rgb8 images resized to 64x64, 100-step episodes split by "
        "markers; one fresh process per size; dataset_mb = the kept samples' own bytes; "
        "read_ceiling_mb_per_second = reading the same file in the same run after one warming "
        "read (as cat FILE > /dev/null), 1 MiB blocks";
    fs::create_directories(fs::path(out).parent_path());
    std::ofstream(out) << doc.dump(2) << "\n";
    std::cout << "wrote " << out << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ingest_bench: " << e.what() << "\n";
    return 1;
  }
}
