// Numbers from option texts (the option tables that nodes and command-line tools share): the whole
// text must be the number, finite; throws std::invalid_argument("not a number" / "not an
// integer") so the table can name the option.
#pragma once

#include <string>

namespace ftncfm {

double parseNumber(const std::string& text);
long long parseInteger(const std::string& text);
// "true"/"1" or "false"/"0"; throws std::invalid_argument("expected true or false, got '...'").
bool parseBoolean(const std::string& text);

}  // namespace ftncfm
