/**
 * @file output_file.h
 * @brief Outputs that appear under their name only when complete (docs/reliability.md): each is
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
#include <utility>
#include <vector>

namespace sea_target_geolocation {

/// An output that could not be written: "PATH: reason (errno text)".
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * @brief One output file. Writes go to `.NAME.partial-PID` in the same directory;
 * commit() flushes, closes and renames it to NAME (through a symbolic link: the file it
 * names). A path that is no regular file (a terminal, a pipe, /dev/stdout) is written
 * in place. Destroyed without commit(), or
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
  /// Where the bytes are until commit() (empty for a path that is no regular file,
  /// such as /dev/stdout or a pipe: written in place).
  const std::string& temporaryPath() const { return temporary_; }

 private:
  class Buffer;
  void fail(const std::string& what, int error) const;
  std::string path_, target_, temporary_;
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

/// Whether @p a and @p b name the same file: the same inode when both exist (hard and
/// symbolic links included), else the same absolute path once `.`, `..` and the
/// symbolic links of its folders are resolved.
bool sameFile(const std::string& a, const std::string& b);

/**
 * @brief What one run reads and writes, checked before anything is written: an output
 * that is one of the run's inputs, or another of its outputs, would destroy it.
 */
class RunPaths {
 public:
  /// @p what names the path in messages (an option: "--truth").
  RunPaths& input(const std::string& what, const std::string& path);
  RunPaths& output(const std::string& what, const std::string& path);
  /// Empty, or "--out D/tracks.csv is the input --truth D/tracks.csv" for the first clash.
  std::string clash() const;

 private:
  std::vector<std::pair<std::string, std::string>> inputs_, outputs_;
};

/**
 * @brief A folder a command writes several files into under names of its own
 * (`process`, `simulate`, `convert --to-csv`, `analyze montecarlo`), and the manifest
 * it keeps there, `seageo-manifest.txt`: the names of the files seageo wrote in it. A
 * run replaces or removes only files a manifest lists; a file under one of its names
 * that no manifest lists (a user's, an older version's) is never touched: a run that
 * would replace it does not start (refusal()), one that would only remove it keeps it
 * (kept()).
 */
class OutputFolder {
 public:
  static constexpr const char* kManifest = "seageo-manifest.txt";
  /// Creates @p dir if needed and reads its manifest. @p names: every file the command
  /// can write there; @p writes: those this run writes (a subset).
  OutputFolder(std::string dir, std::vector<std::string> names, std::vector<std::string> writes);
  /// Empty, or why the run must not start: files it would replace that are not seageo's.
  std::string refusal() const;
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  const std::string& dir() const { return dir_; }
  /// Before the files are written: the manifest lists them (an interrupted run leaves
  /// nothing a later run would take for someone else's).
  void begin();
  /// After the files are written: removes the files of an earlier run (listed, among
  /// `names`, not written now), and rewrites the manifest with @p written.
  void finish(const std::vector<std::string>& written);
  /// Files another program wrote afterwards (the plots): listed too, those that exist.
  void record(const std::vector<std::string>& more);
  /// What finish() removed, and the files under our names that it kept (not ours).
  const std::vector<std::string>& removed() const { return removed_; }
  const std::vector<std::string>& kept() const { return kept_; }

 private:
  void writeManifest() const;
  std::string dir_;
  std::vector<std::string> names_, writes_;
  std::vector<std::string> listed_;  ///< the manifest's names (kept sorted)
  std::vector<std::string> removed_, kept_;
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
