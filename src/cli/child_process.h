// Programs seageo starts (the plotting scripts): always by an argument vector with
// posix_spawn, never through a shell, so that no path or name is ever read as a
// command (a folder named "x'$(rm -rf ~)'" is only a folder).
#pragma once

#include <sys/types.h>

#include <string>
#include <string_view>
#include <vector>

namespace sea_target_geolocation::cli {

class ChildProcess {
 public:
  /// Starts the program at @p argv[0] (a path, not looked up on PATH) with @p argv;
  /// with @p pipe_stdin its standard input is a pipe that write() fills.
  ChildProcess(std::vector<std::string> argv, bool pipe_stdin);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  /// Writes to the child's standard input; false when it cannot (the child ended, or
  /// it was started without a pipe). A child that dies never takes seageo with it.
  bool write(std::string_view bytes);
  /// Closes the child's standard input and waits for it: true when it exited with 0.
  bool finish();
  /// The command as a person would type it (each word quoted), for messages.
  std::string describe() const;

 private:
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  bool finished_ = false;
  bool succeeded_ = false;
};

}  // namespace sea_target_geolocation::cli
