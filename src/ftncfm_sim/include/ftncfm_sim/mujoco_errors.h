// MuJoCo's default error handler prints "Press Enter to exit" and waits on stdin; ours throws.
#pragma once

#include <stdexcept>
#include <string>

namespace ftncfm {
namespace sim {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs mju_user_error (throws MujocoError) and mju_user_warning (keeps the last warning, see
// lastMujocoWarning). Idempotent; every SimEnv calls it.
void installMujocoErrorHandlers();
std::string lastMujocoWarning();

}  // namespace sim
}  // namespace ftncfm
