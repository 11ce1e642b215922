#include "ftncfm_core/text_numbers.h"

#include <cmath>
#include <stdexcept>

namespace ftncfm {

double parseNumber(const std::string& text) {
  size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(text, &used);
  } catch (const std::logic_error&) {
  }
  if (used != text.size() || !std::isfinite(value)) throw std::invalid_argument("not a number");
  return value;
}

long long parseInteger(const std::string& text) {
  size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument("not an integer");
  return value;
}

bool parseBoolean(const std::string& text) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw std::invalid_argument("expected true or false, got '" + text + "'");
}

}  // namespace ftncfm
