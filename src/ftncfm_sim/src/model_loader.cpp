#include "ftncfm_sim/model_loader.h"

#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "ftncfm_sim/mujoco_errors.h"

namespace ftncfm {
namespace sim {

mjModel* compileMjcf(const std::string& xml, const std::string& origin) {
  installMujocoErrorHandlers();
  // mjVFS is about 2 MB: keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error(origin + ": cannot create the in-memory MJCF file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = nullptr;
  try {
    model = mj_loadXML(name, vfs.get(), error, sizeof(error));
  } catch (const MujocoError& e) {
    mj_deleteVFS(vfs.get());
    throw std::invalid_argument(origin + ": " + e.what());
  }
  mj_deleteVFS(vfs.get());
  if (!model) throw std::invalid_argument(origin + ": malformed MJCF: " + error);
  return model;
}

mjModel* loadMjcfFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open MJCF file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return compileMjcf(ss.str(), path);
}

}  // namespace sim
}  // namespace ftncfm
