// Whole-file writes that never leave a half-written file at the destination.
#pragma once

#include <string>

namespace ftncfm {
namespace distill {

// Writes bytes to a temporary file beside path, fsyncs it, renames it over path and fsyncs the
// directory, so a reader sees the old file or the new one, never a mix. Creates missing parent
// directories. Throws std::runtime_error with the path and reason on failure (the temporary is
// removed).
void writeFileAtomically(const std::string& path, const std::string& bytes);

// The whole file; throws std::runtime_error when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace distill
}  // namespace ftncfm
