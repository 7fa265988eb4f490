#include "child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

extern char** environ;

namespace sea_target_geolocation::cli {

ChildProcess::ChildProcess(std::vector<std::string> argv, bool pipe_stdin) : argv_(std::move(argv)) {
  if (argv_.empty()) return;
  int fds[2] = {-1, -1};
  if (pipe_stdin && ::pipe2(fds, O_CLOEXEC) != 0) return;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pipe_stdin) posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  std::vector<char*> words;
  for (std::string& w : argv_) words.push_back(w.data());
  words.push_back(nullptr);
  pid_t pid = -1;
  const int error = ::posix_spawn(&pid, argv_[0].c_str(), &actions, nullptr, words.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (pipe_stdin) ::close(fds[0]);
  if (error != 0) {
    if (pipe_stdin) ::close(fds[1]);
    return;
  }
  pid_ = pid;
  stdin_fd_ = pipe_stdin ? fds[1] : -1;
}

ChildProcess::~ChildProcess() { finish(); }

bool ChildProcess::write(std::string_view bytes) {
  if (stdin_fd_ < 0) return false;
  // A child that died early must not end seageo by SIGPIPE: the write fails instead.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, &previous);
  bool ok = true;
  while (!bytes.empty()) {
    const ssize_t n = ::write(stdin_fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  ::sigaction(SIGPIPE, &previous, nullptr);
  return ok;
}

bool ChildProcess::finish() {
  if (finished_ || pid_ <= 0) return succeeded_;
  finished_ = true;
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) return false;
  }
  succeeded_ = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return succeeded_;
}

std::string ChildProcess::describe() const {
  std::string out;
  for (const std::string& w : argv_) {
    if (!out.empty()) out += ' ';
    out += '\'';
    for (char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace sea_target_geolocation::cli
