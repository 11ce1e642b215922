// What rosbag (and the cpp_common header parser under it) says through console_bridge while a bag
// is read, kept instead of printed: a corrupt connection header otherwise printed two bare
// "Error: Received an invalid TCPROS header ... at line 89 in header.cpp" lines before our own
// error, which names the bag. The kept lines go into that error (or, for a bag that reads, into
// the report's warnings). Private to this library's sources.
#pragma once

#include <string>
#include <vector>

namespace ftncfm::ingest {

// Keeps the console_bridge warnings and errors of the thread that made it, for its lifetime. One
// process-wide handler routes each line by thread (console_bridge has one handler for the whole
// process, and a node may read bags on a worker thread while others log): lines of threads
// without a capture go on to the handler that was there before, as if nothing had changed. It
// is installed while any capture lives and the previous one is put back after the last.
class RosbagMessages {
 public:
  RosbagMessages();
  ~RosbagMessages();
  RosbagMessages(const RosbagMessages&) = delete;
  RosbagMessages& operator=(const RosbagMessages&) = delete;

  // The lines so far, each with runs of blanks folded to one space, and forgets them.
  std::vector<std::string> take();
  // take() joined: " (rosbag: LINE; LINE)", or "" when there is none.
  std::string takeAsSuffix();
};

}  // namespace ftncfm::ingest
