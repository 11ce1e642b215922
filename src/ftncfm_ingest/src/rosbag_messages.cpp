#include "rosbag_messages.h"

#include <console_bridge/console.h>

#include <cctype>
#include <map>
#include <mutex>
#include <thread>

namespace ftncfm::ingest {
namespace {

// Blank runs (the header parser's message spans lines) folded to one space, ends trimmed.
std::string foldBlanks(const std::string& text) {
  std::string folded;
  for (char c : text) {
    const bool blank = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (blank && (folded.empty() || folded.back() == ' ')) continue;
    folded += blank ? ' ' : c;
  }
  while (!folded.empty() && folded.back() == ' ') folded.pop_back();
  return folded;
}

class Router : public console_bridge::OutputHandler {
 public:
  // console_bridge calls log() holding its own lock, and log() takes mutex_: so mutex_ is never
  // held while console_bridge is called (that order would deadlock); install_mutex_ orders the
  // installs.
  void attach() {
    std::lock_guard<std::mutex> install(install_mutex_);
    bool first = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      first = captures_.empty();
      ++captures_[std::this_thread::get_id()].depth;
    }
    if (first) {
      console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        previous_ = previous;
      }
      console_bridge::useOutputHandler(this);
    }
  }
  void detach() {
    std::lock_guard<std::mutex> install(install_mutex_);
    console_bridge::OutputHandler* previous = nullptr;
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = captures_.find(std::this_thread::get_id());
      if (it != captures_.end() && --it->second.depth == 0) captures_.erase(it);
      last = captures_.empty();
      previous = previous_;
    }
    if (last) console_bridge::useOutputHandler(previous);
  }
  std::vector<std::string> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> taken;
    const auto it = captures_.find(std::this_thread::get_id());
    if (it != captures_.end()) taken.swap(it->second.lines);
    return taken;
  }
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = captures_.find(std::this_thread::get_id());
    if (it == captures_.end()) {
      if (previous_) previous_->log(text, level, filename, line);
      return;
    }
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    std::string folded = foldBlanks(text);
    if (!folded.empty()) it->second.lines.push_back(std::move(folded));
  }

 private:
  struct Capture {
    int depth = 0;
    std::vector<std::string> lines;
  };
  std::mutex install_mutex_;
  std::mutex mutex_;
  std::map<std::thread::id, Capture> captures_;
  console_bridge::OutputHandler* previous_ = nullptr;
};

Router& router() {
  static Router instance;  // never destroyed before exit: console_bridge may point at it till then
  return instance;
}

}  // namespace

RosbagMessages::RosbagMessages() { router().attach(); }

RosbagMessages::~RosbagMessages() { router().detach(); }

std::vector<std::string> RosbagMessages::take() { return router().take(); }

std::string RosbagMessages::takeAsSuffix() {
  std::string joined;
  for (const auto& line : take()) joined += (joined.empty() ? "" : "; ") + line;
  return joined.empty() ? "" : " (rosbag: " + joined + ")";
}

}  // namespace ftncfm::ingest
