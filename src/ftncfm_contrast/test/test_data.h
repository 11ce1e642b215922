// Shared helpers of the ftncfm_contrast tests: the committed cases file and the default lexicon.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "ftncfm_contrast/data_dir.h"
#include "ftncfm_contrast/instruction_parser.h"
#include "ftncfm_contrast/lexicon.h"

namespace ftncfm {
namespace contrast {
namespace testing {

inline nlohmann::json loadParseCases() {
  const std::string path = std::string(FTNCFM_CONTRAST_TEST_DATA_DIR) + "/parse_cases.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

inline const InstructionParser& defaultParser() {
  static const InstructionParser parser(Lexicon::load(defaultDataDir()));
  return parser;
}

}  // namespace testing
}  // namespace contrast
}  // namespace ftncfm
