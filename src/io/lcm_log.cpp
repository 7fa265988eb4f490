#include "sea_target_geolocation/io/lcm_log.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation {

namespace {

std::uint32_t be32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return (std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) | (std::uint32_t(b[2]) << 8) | std::uint32_t(b[3]);
}
std::int64_t be64(const char* p) { return static_cast<std::int64_t>((std::uint64_t(be32(p)) << 32) | be32(p + 4)); }
void putBe32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xFF));
}
void putBe64(std::string& out, std::int64_t v) {
  putBe32(out, static_cast<std::uint32_t>(static_cast<std::uint64_t>(v) >> 32));
  putBe32(out, static_cast<std::uint32_t>(static_cast<std::uint64_t>(v) & 0xFFFFFFFFu));
}

constexpr std::uint32_t kSync = 0xEDA1DA01u;
constexpr std::size_t kHeader = 28;

}  // namespace

// ---------------------------------------------------------------------------------
// The file format.

namespace {

/// What a file that is not an LCM log looks like, for the message.
std::string whatItLooksLike(std::string_view head) {
  if (head.substr(0, 8) == "#ROSBAG ") return "it is a rosbag (use --bag)";
  if (head.size() >= 2 && static_cast<unsigned char>(head[0]) == 0x1f && static_cast<unsigned char>(head[1]) == 0x8b) {
    return "it is gzip-compressed (decompress it first)";
  }
  std::size_t text = 0;
  for (const char c : head) text += (c >= 0x20 && c < 0x7F) || c == '\n' || c == '\r' || c == '\t';
  if (!head.empty() && text == head.size()) return "it is text (a CSV? use --ins --pod --detections)";
  return "no LCM event header found in its first " + std::to_string(head.size()) + " bytes";
}

}  // namespace

LcmLogReader::LcmLogReader(const std::string& path) : path_(path), buffer_(1 << 16) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path + ": cannot open LCM log: " + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd_, &info) == 0 && S_ISDIR(info.st_mode)) {
    ::close(fd_);
    throw InputError(path + ": is a directory, not an LCM log");
  }
  seekable_ = S_ISREG(info.st_mode);
  file_size_ = seekable_ ? static_cast<std::uint64_t>(info.st_size) : 0;
  if (!fill(kHeader)) {
    const bool empty = end_ == 0;
    ::close(fd_);
    throw InputError(path + (empty ? ": empty file, not an LCM log" : ": too short to be an LCM log"));
  }
  std::size_t length = 0;
  if (check(length) == Header::kDamaged) {
    // A damaged first event: the log may still start a little later (within 1 MiB).
    const std::string head(buffer_.data() + begin_, std::min<std::size_t>(end_ - begin_, 4096));
    if (!resync(0, 1u << 20)) {
      ::close(fd_);
      throw InputError(path + ": not an LCM log: " + whatItLooksLike(head));
    }
    resynced_ = true;
    skipped_from_ = 0;
  }
}

LcmLogReader::~LcmLogReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool LcmLogReader::fill(std::size_t bytes) {
  if (end_ - begin_ >= bytes) return true;
  if (begin_ > 0) {  // keep what is unread at the front
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    buffer_offset_ += begin_;
    end_ -= begin_;
    begin_ = 0;
  }
  if (buffer_.size() < bytes) buffer_.resize(bytes);
  while (end_ < bytes && !eof_) {
    const ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path_ + ": read error: " + std::strerror(errno));
    if (n == 0) {
      eof_ = true;
      break;
    }
    end_ += static_cast<std::size_t>(n);
  }
  return end_ - begin_ >= bytes;
}

LcmLogReader::Header LcmLogReader::check(std::size_t& length) {
  if (!fill(kHeader)) {
    return end_ - begin_ >= 4 && be32(buffer_.data() + begin_) == kSync ? Header::kTruncated : Header::kDamaged;
  }
  const char* h = buffer_.data() + begin_;
  const std::uint32_t channel = be32(h + 20), data = be32(h + 24);
  if (be32(h) != kSync || channel == 0 || channel > kMaxChannel || data > kMaxData) return Header::kDamaged;
  length = kHeader + channel + data;
  if (!fill(kHeader + channel)) return Header::kTruncated;
  for (std::size_t i = 0; i < channel; ++i) {
    const char c = buffer_[begin_ + kHeader + i];
    if (c < 0x20 || c >= 0x7F) return Header::kDamaged;
  }
  return fill(length) ? Header::kEvent : Header::kTruncated;
}

bool LcmLogReader::plausibleAt(std::size_t& length) {
  // Resynchronising: a whole event, followed by another or by the end.
  if (check(length) != Header::kEvent) return false;
  if (fill(length + 4)) return be32(buffer_.data() + begin_ + length) == kSync;
  return true;
}

bool LcmLogReader::resync(std::uint64_t from_offset, std::uint64_t limit) {
  // Search from one past the damaged place; begin_ walks the buffer.
  std::size_t length = 0;
  const std::uint64_t last = limit > UINT64_MAX - from_offset ? UINT64_MAX : from_offset + limit;
  if (buffer_offset_ + begin_ < from_offset + 1) ++begin_;
  for (;;) {
    if (buffer_offset_ + begin_ > last) return false;
    if (!fill(4)) return false;
    const char* p = buffer_.data() + begin_;
    const char* end = buffer_.data() + end_;
    const char sync[4] = {'\xED', '\xA1', '\xDA', '\x01'};
    const char* found = std::search(p, end, sync, sync + 4);
    if (found == end) {  // keep the last three bytes: a sync word may straddle the refill
      begin_ = std::max(begin_, end_ - std::min<std::size_t>(3, end_ - begin_));
      if (eof_) return false;
      if (!fill(end_ - begin_ + 1)) return false;
      continue;
    }
    begin_ = static_cast<std::size_t>(found - buffer_.data());
    if (buffer_offset_ + begin_ > last) return false;
    if (plausibleAt(length)) return true;
    ++begin_;
  }
}

LcmLogReader::Header LcmLogReader::readHeader(LcmLogEvent& event, std::size_t& length) {
  if (!fill(1)) return Header::kEnd;
  if (const Header h = check(length); h != Header::kEvent) return h;
  const char* h = buffer_.data() + begin_;
  event.number = be64(h + 4);
  event.timestamp = be64(h + 12);
  const std::uint32_t channel = be32(h + 20);
  event.channel = std::string_view(h + kHeader, channel);
  event.data = std::string_view(h + kHeader + channel, length - kHeader - channel);
  event.offset = buffer_offset_ + begin_;
  return Header::kEvent;
}

bool LcmLogReader::next(LcmLogEvent& event) {
  for (;;) {
    std::size_t length = 0;
    const std::uint64_t here = buffer_offset_ + begin_;
    const Header header = readHeader(event, length);
    if (header == Header::kEnd) return false;
    if (header == Header::kEvent) {
      if (resynced_) {
        // Reading resumed here: how much was skipped, and which events it held.
        const std::uint64_t skipped = here - skipped_from_;
        damage_.skipped_bytes += skipped;
        ++damage_.resyncs;
        std::string lost;
        // (lcm-logger numbers events from 0: damage at the start lost those before)
        // (numbers are the file's: any int64, so the gap is taken in unsigned arithmetic)
        const std::uint64_t gap =
            event.number > last_number_
                ? static_cast<std::uint64_t>(event.number) - static_cast<std::uint64_t>(last_number_) - 1
                : 0;
        if (gap > 0 && gap <= skipped / kHeader + 1) {
          const std::uint64_t n = gap;
          damage_.lost_events += n;
          lost = ", " + std::to_string(n) + " event" + (n == 1 ? "" : "s") + " lost (numbers " +
                 std::to_string(last_number_ + 1) + (n > 1 ? "–" + std::to_string(event.number - 1) : "") + ")";
        }
        damage_.note(path_ + ": bytes " + std::to_string(skipped_from_) + "–" + std::to_string(here - 1) +
                     " are not LCM events: skipped" + lost);
        resynced_ = false;
      }
      begin_ += length;  // (the views stay valid: only the next fill() moves the buffer)
      last_number_ = event.number;
      event.index = index_++;
      return true;
    }
    if (!resynced_) skipped_from_ = here;
    if (resync(here, std::numeric_limits<std::uint64_t>::max())) {
      resynced_ = true;
      continue;
    }
    // Nothing more that is an event: the rest of the file.
    // (resync() read to the end of the file)
    const std::uint64_t rest = buffer_offset_ + end_ - skipped_from_;
    if (header == Header::kTruncated && skipped_from_ == here) {
      damage_.truncated_bytes += rest;
      damage_.note(path_ + ": the last event is cut short (" + std::to_string(rest) + " bytes from offset " +
                   std::to_string(skipped_from_) + "): not read");
    } else {
      damage_.skipped_bytes += rest;
      damage_.note(path_ + ": the last " + std::to_string(rest) + " bytes (from offset " +
                   std::to_string(skipped_from_) + ") are not LCM events: skipped");
    }
    resynced_ = false;
    begin_ = end_;
    return false;
  }
}

bool LcmLogReader::rewind() {
  if (!seekable_ || ::lseek(fd_, 0, SEEK_SET) != 0) return false;
  begin_ = end_ = 0;
  buffer_offset_ = 0;
  eof_ = false;
  index_ = 0;
  last_number_ = -1;
  resynced_ = false;
  damage_ = InputDamage();
  return true;
}

double LcmLogReader::progress() const {
  return file_size_ ? static_cast<double>(buffer_offset_ + begin_) / static_cast<double>(file_size_) : 0.0;
}

// ---------------------------------------------------------------------------------
// The log as a pipeline input.

namespace {

std::string where(const LcmLogReader& reader, const LcmLogEvent& e) {
  return reader.path() + ": log event " + std::to_string(e.index) + " (" + quotedForMessage(e.channel, 64) + ")";
}

/// The records one detections event gives: its detections, or one failed record.
void detectionRecords(const LcmLogEvent& e, std::vector<DetectionRecord>& out) {
  out.clear();
  const Maybe<DetectionImage> image = decodeDetections(e.data.data(), e.data.size());
  if (!image) {
    const std::string type = lcm_types::typeOf(e.data);
    const std::string why = image.why();
    const std::string detail = type == lcm_types::kDetections ? why : why + " (it is " + type + ")";
    out.push_back(failedDetection(e.index, detail, internText(detail)));
    return;
  }
  for (const Detection& d : image->detections) {
    DetectionRecord r;
    r.position = e.index;
    r.detection = d;
    out.push_back(std::move(r));
  }
}

/// The detections of one channel, a second pass over the file.
class LcmLogDetections : public DetectionSource {
 public:
  LcmLogDetections(const std::string& path, std::string channel) : reader_(path), channel_(std::move(channel)) {}
  const DetectionRecord* next() override {
    while (k_ >= records_.size()) {
      LcmLogEvent e;
      if (!reader_.next(e)) return nullptr;
      if (e.channel != channel_) continue;
      detectionRecords(e, records_);
      k_ = 0;
    }
    return &records_[k_++];
  }
  double progress() const override { return reader_.progress(); }

 private:
  LcmLogReader reader_;
  std::string channel_;
  std::vector<DetectionRecord> records_;
  std::size_t k_ = 0;
};

class LcmLogInput : public RecordedInput {
 public:
  std::string path, channel;
  bool held = false;  ///< detections read in the first pass (a pipe)
  std::unique_ptr<DetectionSource> detections() const override {
    if (held) return std::make_unique<DetectionList>(streams.detections);
    return std::make_unique<LcmLogDetections>(path, channel);
  }
};

/// What one channel held in the first pass: its INS and pod events decoded (refusals
/// counted), and where the first events of an unknown type were.
struct ChannelContents {
  RecordedStreams poses;
  std::vector<RejectedRow> unknown;
};

/// On the channel chosen for @p role, every event of another type is refused.
void refuseOtherTypes(const StreamCensus& census, const std::string& channel, const char* role,
                      const ChannelContents& contents, StreamRejections& into) {
  for (const auto& [type, n] : census.types(channel)) {
    if (type == role) continue;
    const std::string why = std::string("not a ") + role + " (" + type + ")";
    into.count += n;
    into.reasons[why] += n;
  }
  for (const auto& row : contents.unknown) {
    if (into.examples.size() < StreamRejections::kMaxExamples) into.examples.push_back(row);
  }
}

std::string selectionLine(const StreamCensus& census, const char* role, const std::string& channel,
                          const char* type) {
  return std::string(role) + " from '" + channel + "' (" + std::to_string(census.count(channel, type)) + " × " + type + ")";
}

/// The first pass over a log: which channels hold which types, their pose samples, and
/// (from a pipe, read once) every event that may hold detections.
struct LogScan {
  StreamCensus census;
  std::map<std::string, ChannelContents> channels;
  std::map<std::string, std::vector<DetectionRecord>> held;
};

LogScan scanLog(LcmLogReader& reader) {
  LogScan scan;
  std::vector<DetectionRecord> records;
  LcmLogEvent e;
  while (reader.next(e)) {
    const std::string type = lcm_types::typeOf(e.data);
    const std::string channel(e.channel);
    scan.census.add(channel, type);
    ChannelContents& c = scan.channels[channel];
    auto here = [&] { return where(reader, e); };
    if (type == lcm_types::kIns) {
      const Maybe<InsSample> s = decodeIns(e.data.data(), e.data.size());
      if (s) {
        c.poses.addIns(*s, here);
      } else {
        c.poses.rejected_ins.add(here(), s.why(), s.why());
      }
    } else if (type == lcm_types::kPod) {
      const Maybe<PodSample> s = decodePod(e.data.data(), e.data.size());
      if (s) {
        c.poses.addPod(*s, here);
      } else {
        c.poses.rejected_pod.add(here(), s.why(), s.why());
      }
    } else if (type != lcm_types::kDetections && c.unknown.size() < StreamRejections::kMaxExamples) {
      c.unknown.push_back({here(), "not one of our LCM types (" + type + ")"});
    }
    if (!reader.rewindable() && type != lcm_types::kIns && type != lcm_types::kPod) {
      detectionRecords(e, records);
      auto& list = scan.held[channel];
      list.insert(list.end(), records.begin(), records.end());
    }
  }
  return scan;
}

/// A log without valid INS or pod samples, or without detections, on the chosen channels
/// is an error naming what the log holds.
void requireStreams(const std::string& path, const RecordedStreams& s, const StreamCensus& census,
                    const std::string& ins, const std::string& pod, const std::string& det) {
  if (s.ins.empty() || s.pod.empty()) {
    const bool no_ins = s.ins.empty();
    const StreamRejections& r = no_ins ? s.rejected_ins : s.rejected_pod;
    throw InputError(path + ": no valid " + (no_ins ? "INS" : "pod") + " samples on channel '" + (no_ins ? ins : pod) +
                     "' (" + std::to_string(r.count) + " refused" +
                     (r.examples.empty() ? "" : ", the first: " + r.examples.front().why) + "); the log holds " +
                     census.describe());
  }
  if (census.count(det, lcm_types::kDetections) == 0) {
    throw InputError(path + ": no " + std::string(lcm_types::kDetections) + " messages on channel '" + det +
                     "'; the log holds " + census.describe());
  }
}

}  // namespace

std::unique_ptr<RecordedInput> openLcmLog(const std::string& path, const StreamNames& names) {
  LcmLogReader reader(path);
  LogScan scan = scanLog(reader);
  const StreamCensus& census = scan.census;
  auto& channels = scan.channels;
  const std::string ins = census.choose(lcm_types::kIns, names.ins, "channel", "--ins-channel", path);
  const std::string pod = census.choose(lcm_types::kPod, names.pod, "channel", "--pod-channel", path);
  const std::string det = census.choose(lcm_types::kDetections, names.detections, "channel", "--detections-channel", path);

  auto input = std::make_unique<LcmLogInput>();
  RecordedStreams& s = input->streams;
  s.ins = std::move(channels[ins].poses.ins);
  s.rejected_ins = std::move(channels[ins].poses.rejected_ins);
  refuseOtherTypes(census, ins, lcm_types::kIns, channels[ins], s.rejected_ins);
  s.pod = std::move(channels[pod].poses.pod);
  s.rejected_pod = std::move(channels[pod].poses.rejected_pod);
  refuseOtherTypes(census, pod, lcm_types::kPod, channels[pod], s.rejected_pod);
  requireStreams(path, s, census, ins, pod, det);
  s.detections_source = path;
  s.ins_source = path + " channel '" + ins + "'";
  s.pod_source = path + " channel '" + pod + "'";
  s.position_name = "log event";
  s.selection = "LCM channels: " + selectionLine(census, "INS", ins, lcm_types::kIns) + ", " +
                selectionLine(census, "pod", pod, lcm_types::kPod) + ", " +
                selectionLine(census, "detections", det, lcm_types::kDetections);
  s.damage = reader.damage();
  input->path = path;
  input->channel = det;
  if (!reader.rewindable()) {
    input->held = true;
    s.detections = std::move(scan.held[det]);
  }
  return input;
}

RecordedStreams readLcmLog(const std::string& path, const StreamNames& names) {
  auto input = openLcmLog(path, names);
  RecordedStreams streams = std::move(input->streams);
  if (streams.detections.empty()) {
    auto source = input->detections();
    while (const DetectionRecord* r = source->next()) streams.detections.push_back(*r);
  }
  return streams;
}

void writeLcmLog(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
                 const std::vector<Detection>& detections, const LcmChannels& channels) {
  // Every message encoded, then written in time order (stable: INS before POD before
  // DETECTIONS at equal times), as a logger would have received them.
  struct Pending {
    std::int64_t utime;
    int order;
    const std::string* channel;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Pending> pending;
  for (const auto& s : ins) pending.push_back({utimeFromSeconds(s.stamp), 0, &channels.ins, encodeIns(s)});
  for (const auto& s : pod) pending.push_back({utimeFromSeconds(s.stamp), 1, &channels.pod, encodePod(s)});
  // Detections of one image (same stamp and frame) travel as one message; a flight
  // whose pod ranges uses the ranged type throughout.
  const bool ranged = std::any_of(detections.begin(), detections.end(), [](const Detection& d) { return d.range_m.has_value(); });
  forEachImage(detections, [&](std::size_t first, std::size_t last) {
    const Detection& d = detections[first];
    pending.push_back({utimeFromSeconds(d.stamp), 2, &channels.detections,
                       encodeDetections(d.stamp, d.frame, &d, last - first, ranged)});
  });
  std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return a.utime != b.utime ? a.utime < b.utime : a.order < b.order;
  });
  OutputFile file(path);
  std::string event;
  std::int64_t number = 0;
  for (auto& p : pending) {
    event.clear();
    putBe32(event, kSync);
    putBe64(event, number++);
    putBe64(event, p.utime);
    putBe32(event, static_cast<std::uint32_t>(p.channel->size()));
    putBe32(event, static_cast<std::uint32_t>(p.bytes.size()));
    event += *p.channel;
    event.append(reinterpret_cast<const char*>(p.bytes.data()), p.bytes.size());
    file.write(event);
  }
  file.commit();
}

}  // namespace sea_target_geolocation
