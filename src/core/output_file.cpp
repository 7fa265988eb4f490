#include "sea_target_geolocation/output_file.h"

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

OutputFile::OutputFile(std::string path) : path_(std::move(path)), temporary_(temporaryFor(path_)) {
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
    ::unlink(temporary_.c_str());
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
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) fail("cannot rename into place", errno);
  committed_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  OutputFile file(path);
  file.write(content);
  file.commit();
}

OutputPath::OutputPath(std::string path) : path_(std::move(path)), temporary_(temporaryFor(path_)) {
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

}  // namespace sea_target_geolocation
