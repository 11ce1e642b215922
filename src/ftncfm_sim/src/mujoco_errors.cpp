#include "ftncfm_sim/mujoco_errors.h"

#include <mutex>

#include <mujoco/mujoco.h>

namespace ftncfm {
namespace sim {

namespace {

std::mutex warning_mutex;
std::string last_warning;

void throwingError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }

void recordingWarning(const char* msg) {
  std::lock_guard<std::mutex> lock(warning_mutex);
  last_warning = msg;
}

}  // namespace

void installMujocoErrorHandlers() {
  mju_user_error = &throwingError;
  mju_user_warning = &recordingWarning;
}

std::string lastMujocoWarning() {
  std::lock_guard<std::mutex> lock(warning_mutex);
  return last_warning;
}

}  // namespace sim
}  // namespace ftncfm
