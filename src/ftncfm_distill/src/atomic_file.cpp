#include "ftncfm_distill/atomic_file.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "ftncfm_core/job_files.h"

namespace ftncfm {
namespace distill {

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  ftncfm::writeFileAtomically(path, bytes);
}

std::string readFile(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error("cannot open '" + path + "'");
  std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (stream.bad()) throw std::runtime_error("cannot read '" + path + "'");
  return bytes;
}

}  // namespace distill
}  // namespace ftncfm
