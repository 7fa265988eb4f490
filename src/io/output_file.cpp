#include "sea_target_geolocation/io/output_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <streambuf>
#include <vector>

namespace sea_target_geolocation {

namespace {

// Temporary paths of the outputs being written, for the signal handler: a fixed table
// of C strings (the handler may only call async-signal-safe functions like unlink).
constexpr int kSlots = 256;
std::array<std::atomic<char*>, kSlots> partial_paths{};

int registerPartial(const std::string& path) {
  char* copy = ::strdup(path.c_str());
  for (int i = 0; i < kSlots; ++i) {
    char* expected = nullptr;
    if (partial_paths[i].compare_exchange_strong(expected, copy)) return i;
  }
  std::free(copy);  // more than kSlots open at once: still removed by the destructor
  return -1;
}

void unregisterPartial(int slot) {
  if (slot >= 0) std::free(partial_paths[slot].exchange(nullptr));
}

extern "C" void removePartialsAndDie(int signal_number) {
  for (auto& slot : partial_paths) {
    if (const char* path = slot.load()) ::unlink(path);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

/// ".NAME.partial-PID" beside NAME.
std::string temporaryFor(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + name + ".partial-" + std::to_string(::getpid());
}

std::string reason(int error) { return std::strerror(error); }

}  // namespace

/// A streambuf over a file descriptor that remembers the first errno.
class OutputFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd), data_(1 << 20) { setp(data_.data(), data_.data() + data_.size()); }
  ~Buffer() override {
    if (fd_ >= 0) ::close(fd_);
  }
  int error() const { return error_; }
  /// Flushes and closes; false (and error()) on failure.
  bool close() {
    const bool flushed = drain();
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && error_ == 0) error_ = errno;
    return flushed && error_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n > epptr() - pptr()) {
      if (!drain()) return 0;
      if (n > epptr() - pptr()) return writeAll(s, static_cast<std::size_t>(n)) ? n : 0;
    }
    std::memcpy(pptr(), s, static_cast<std::size_t>(n));
    pbump(static_cast<int>(n));
    return n;
  }

 private:
  bool writeAll(const char* p, std::size_t n) {
    if (error_ != 0) return false;
    while (n > 0) {
      const ssize_t written = ::write(fd_, p, n);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {
        error_ = written < 0 ? errno : ENOSPC;
        return false;
      }
      p += written;
      n -= static_cast<std::size_t>(written);
    }
    return true;
  }
  bool drain() {
    const bool ok = writeAll(pbase(), static_cast<std::size_t>(pptr() - pbase()));
    setp(data_.data(), data_.data() + data_.size());
    return ok;
  }
  int fd_;
  int error_ = 0;
  std::vector<char> data_;
};

namespace {

/// Where an output's bytes go: a symbolic link is followed (the file it names is
/// replaced, not the link). Sets @p direct for a path that is no regular file (a
/// terminal, a pipe, /dev/stdout): written in place, never renamed over.
std::string outputTarget(const std::string& path, bool& direct) {
  struct stat info {};
  direct = ::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode);
  if (direct) return path;
  char* resolved = ::realpath(path.c_str(), nullptr);
  if (!resolved) return path;  // (does not exist yet)
  std::string target = resolved;
  std::free(resolved);
  return target;
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  bool direct = false;
  const std::string target = outputTarget(path_, direct);
  if (direct) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) throw OutputError(path_ + ": cannot write: " + reason(errno));
    buffer_ = std::make_unique<Buffer>(fd);
    stream_ = std::make_unique<std::ostream>(buffer_.get());
    return;
  }
  target_ = target;
  temporary_ = temporaryFor(target_);
  slot_ = registerPartial(temporary_);
  const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    unregisterPartial(slot_);
    slot_ = -1;
    throw OutputError(path_ + ": cannot write: " + reason(error));
  }
  buffer_ = std::make_unique<Buffer>(fd);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

OutputFile::~OutputFile() {
  if (!committed_) {
    stream_.reset();
    buffer_.reset();  // closes
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
  }
  unregisterPartial(slot_);
}

void OutputFile::fail(const std::string& what, int error) const {
  throw OutputError(path_ + ": " + what + ": " + reason(error));
}

void OutputFile::write(std::string_view bytes) {
  stream_->write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!*stream_) fail("write failed", buffer_->error() ? buffer_->error() : EIO);
}

std::ostream& OutputFile::stream() { return *stream_; }

void OutputFile::commit() {
  if (committed_) return;
  stream_->flush();
  if (!buffer_->close()) fail("write failed", buffer_->error() ? buffer_->error() : EIO);
  if (!temporary_.empty() && ::rename(temporary_.c_str(), target_.c_str()) != 0) fail("cannot rename into place", errno);
  committed_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  OutputFile file(path);
  file.write(content);
  file.commit();
}

OutputPath::OutputPath(std::string path) : path_(std::move(path)) {
  bool direct = false;
  path_ = outputTarget(path_, direct);
  temporary_ = temporaryFor(path_);
  slot_ = registerPartial(temporary_);
}

OutputPath::~OutputPath() {
  if (!committed_) ::unlink(temporary_.c_str());
  unregisterPartial(slot_);
}

void OutputPath::commit() {
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    throw OutputError(path_ + ": cannot rename into place: " + reason(errno));
  }
  committed_ = true;
}

void removePartialOutputsOnSignal() {
  struct sigaction action {};
  action.sa_handler = removePartialsAndDie;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &action, nullptr);
}

std::size_t removeAbandonedPartials(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  std::size_t removed = 0;
  while (const dirent* entry = ::readdir(d)) {
    const std::string name = entry->d_name;
    const std::size_t mark = name.rfind(".partial-");
    if (name.empty() || name[0] != '.' || mark == std::string::npos) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + mark + 9, &end, 10);
    if (*end != '\0' || pid <= 0) continue;
    // Alive (or not ours to judge): leave it.
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (::unlink((dir + "/" + name).c_str()) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

// --- what a run reads and writes ---------------------------------------------------

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;  // one exists, the other not: different files
  std::error_code error;
  const auto ca = std::filesystem::weakly_canonical(a, error);
  const auto cb = std::filesystem::weakly_canonical(b, error);
  return !error && ca == cb;
}

RunPaths& RunPaths::input(const std::string& what, const std::string& path) {
  if (!path.empty()) inputs_.emplace_back(what, path);
  return *this;
}

RunPaths& RunPaths::output(const std::string& what, const std::string& path) {
  if (!path.empty()) outputs_.emplace_back(what, path);
  return *this;
}

std::string RunPaths::clash() const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const auto& [what, path] = outputs_[i];
    struct stat info {};
    // Writing to a terminal, a pipe or a device replaces nothing.
    if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) continue;
    for (const auto& [input_what, input] : inputs_) {
      if (sameFile(path, input)) return what + " " + path + " is the input " + input_what + " " + input;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (sameFile(path, outputs_[j].second)) {
        return what + " " + path + " is also the output " + outputs_[j].first + " " + outputs_[j].second;
      }
    }
  }
  return "";
}

// --- folders of outputs and their manifest -------------------------------------------

namespace {

constexpr const char* kManifestHeader =
    "# seageo-manifest: the files seageo wrote in this folder. A later seageo run replaces or\n"
    "# removes only the files listed here; take a name out to keep that file from it.\n";

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool exists(const std::string& path) {
  struct stat info {};
  return ::lstat(path.c_str(), &info) == 0;
}

}  // namespace

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> names, std::vector<std::string> writes)
    : dir_(std::move(dir)), names_(std::move(names)), writes_(std::move(writes)) {
  std::filesystem::create_directories(dir_);
  removeAbandonedPartials(dir_);
  std::ifstream manifest(path(kManifest));
  for (std::string line; std::getline(manifest, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // A name, never a path: a manifest cannot make a run touch another folder.
    if (line.empty() || line[0] == '#' || line.find('/') != std::string::npos || line == "." || line == "..") continue;
    if (!contains(listed_, line)) listed_.push_back(line);
  }
  std::sort(listed_.begin(), listed_.end());
}

std::string OutputFolder::refusal() const {
  std::string foreign;
  for (const std::string& name : writes_) {
    if (exists(path(name)) && !contains(listed_, name)) foreign += (foreign.empty() ? "" : ", ") + name;
  }
  if (foreign.empty()) return "";
  return dir_ + " holds " + foreign + " that no " + kManifest +
         " lists (not written by seageo, or by an older version): they would be replaced. Move them away, or "
         "write into another folder";
}

void OutputFolder::begin() {
  for (const std::string& name : writes_) {
    if (!contains(listed_, name)) listed_.push_back(name);
  }
  std::sort(listed_.begin(), listed_.end());
  writeManifest();
}

void OutputFolder::finish(const std::vector<std::string>& written) {
  for (const std::string& name : names_) {
    if (contains(written, name) || !exists(path(name))) continue;
    if (!contains(listed_, name)) {
      kept_.push_back(name);  // someone else's: never ours to remove
      continue;
    }
    if (std::remove(path(name).c_str()) != 0 && errno != ENOENT) {
      throw OutputError(path(name) + ": cannot remove the file of an earlier run: " + reason(errno));
    }
    removed_.push_back(name);
  }
  std::vector<std::string> listed;
  for (const std::string& name : listed_) {
    if (contains(written, name) || (!contains(names_, name) && exists(path(name)))) listed.push_back(name);
  }
  listed_ = std::move(listed);
  record(written);
}

void OutputFolder::record(const std::vector<std::string>& more) {
  for (const std::string& name : more) {
    if (exists(path(name)) && !contains(listed_, name)) listed_.push_back(name);
  }
  std::sort(listed_.begin(), listed_.end());
  writeManifest();
}

void OutputFolder::writeManifest() const {
  std::string text = kManifestHeader;
  for (const std::string& name : listed_) text += name + "\n";
  writeFileAtomically(path(kManifest), text);
}

}  // namespace sea_target_geolocation
