/**
 * @file output_file.h
 * @brief Outputs that appear under their name only when complete (SPEC §10): each is
 * written to a hidden temporary name beside it and renamed into place at the end; a
 * failed write names the file and the system's reason; an interrupted run leaves no
 * partial file under the real name.
 */
#pragma once

#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sea_target_geolocation {

/// An output that could not be written: "PATH: reason (errno text)".
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * @brief One output file. Writes go to `.NAME.partial-PID` in the same directory;
 * commit() flushes, closes and renames it to NAME. Destroyed without commit(), or
 * when the process is interrupted (SIGINT, SIGTERM, SIGHUP: see
 * removePartialOutputsOnSignal), the temporary file is removed. Throws OutputError on
 * any failure, naming the file and errno (a full disk is "No space left on device").
 */
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Buffered; a write error surfaces here or at commit().
  void write(std::string_view bytes);
  /// The same file as a std::ostream (for writers that take one).
  std::ostream& stream();
  /// Everything written, the file closed and renamed into place.
  void commit();
  bool committed() const { return committed_; }
  const std::string& path() const { return path_; }
  /// Where the bytes are until commit() (for tools that write the file themselves).
  const std::string& temporaryPath() const { return temporary_; }

 private:
  class Buffer;
  void fail(const std::string& what, int error) const;
  std::string path_, temporary_;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
  bool committed_ = false;
  int slot_ = -1;  ///< in the table of partial files removed on a signal
};

/// Writes @p content to @p path through an OutputFile.
void writeFileAtomically(const std::string& path, std::string_view content);

/**
 * @brief For a tool that writes a file by name (rosbag): a temporary path beside
 * @p path, registered like an OutputFile's, renamed into place by commit().
 */
class OutputPath {
 public:
  explicit OutputPath(std::string path);
  ~OutputPath();
  OutputPath(const OutputPath&) = delete;
  OutputPath& operator=(const OutputPath&) = delete;
  const std::string& temporaryPath() const { return temporary_; }
  void commit();

 private:
  std::string path_, temporary_;
  bool committed_ = false;
  int slot_ = -1;
};

/**
 * @brief Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every partial
 * output still open, then end the process as the signal would have. Called once by
 * the command line; harmless to call again.
 */
void removePartialOutputsOnSignal();

/**
 * @brief Removes `.NAME.partial-PID` files in @p dir left by runs that no longer
 * exist (killed with SIGKILL, a power cut). Returns how many.
 */
std::size_t removeAbandonedPartials(const std::string& dir);

}  // namespace sea_target_geolocation
