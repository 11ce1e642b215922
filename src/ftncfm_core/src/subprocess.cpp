#include "ftncfm_core/subprocess.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>

extern char** environ;

namespace ftncfm {

ProcessResult runProcess(const std::vector<std::string>& argv,
                         const std::vector<std::string>& extra_env, bool capture_output) {
  if (argv.empty()) throw std::invalid_argument("runProcess: no program");
  // The environment: ours, with extra_env's names replaced.
  std::map<std::string, std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    env[entry.substr(0, entry.find('='))] = entry;
  }
  for (const std::string& entry : extra_env) env[entry.substr(0, entry.find('='))] = entry;
  std::vector<std::string> env_strings;
  for (const auto& [name, entry] : env) env_strings.push_back(entry);
  std::vector<char*> envp, args;
  for (std::string& entry : env_strings) envp.push_back(entry.data());
  envp.push_back(nullptr);
  std::vector<std::string> arg_strings = argv;
  for (std::string& arg : arg_strings) args.push_back(arg.data());
  args.push_back(nullptr);

  int pipe_fds[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (capture_output) {
    if (pipe(pipe_fds) != 0)
      throw std::runtime_error("runProcess: pipe: " + std::string(std::strerror(errno)));
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  }
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (capture_output) close(pipe_fds[1]);
  if (spawned != 0) {
    if (capture_output) close(pipe_fds[0]);
    throw std::runtime_error("cannot start '" + argv[0] + "': " + std::strerror(spawned));
  }
  ProcessResult result;
  if (capture_output) {
    char buffer[4096];
    ssize_t n = 0;
    while ((n = read(pipe_fds[0], buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR)) {
      if (n > 0) result.output.append(buffer, static_cast<size_t>(n));
    }
    close(pipe_fds[0]);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw std::runtime_error("runProcess: waitpid: " + std::string(std::strerror(errno)));
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

}  // namespace ftncfm
