// ingest_fuzz_seeds DIR: writes the decode fuzzers' seed inputs (decode_fuzz.h) as DIR/seed_NN,
// the start of `make fuzz`'s corpus.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "decode_fuzz.h"
#include "ftncfm_core/help_request.h"

int main(int argc, char** argv) {
  const char* usage = "usage: ingest_fuzz_seeds DIR (writes DIR/seed_NN)\n";
  if (ftncfm::printUsageIfHelpRequested(argc, argv, usage)) return 0;
  if (argc != 2) {
    std::cerr << usage;
    return 2;
  }
  const auto seeds = ftncfm::ingest::fuzzSeedInputs();
  for (size_t i = 0; i < seeds.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/seed_%02zu", i);
    std::ofstream out(std::string(argv[1]) + name, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(seeds[i].data()),
              static_cast<std::streamsize>(seeds[i].size()));
    if (!out) {
      std::cerr << "ingest_fuzz_seeds: cannot write " << argv[1] << name << "\n";
      return 1;
    }
  }
  std::cout << seeds.size() << " seeds -> " << argv[1] << "\n";
  return 0;
}
