#include "sea_target_geolocation/bag/bag_io.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <roslz4/lz4s.h>
#include <bzlib.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <stdexcept>

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation {

namespace {

using ros::message_traits::DataType;
using ros::message_traits::MD5Sum;

/**
 * Checks the lengths a serialized message declares against the bytes there are,
 * before anything is allocated from them: a header (seq, stamp, frame_id string),
 * then @p fixed bytes, then, for arrays, a uint32 count of @p element bytes each.
 * Null when the sizes agree exactly, else why not.
 */
const char* layoutProblem(const std::vector<std::uint8_t>& bytes, std::size_t fixed, std::size_t element) {
  auto u32 = [&bytes](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);  // (ROS serializes little-endian, as this machine)
    return v;
  };
  constexpr std::size_t kHeaderFixed = 12;  // seq, stamp.sec, stamp.nsec
  if (bytes.size() < kHeaderFixed + 4) return "shorter than a message header";
  const std::uint64_t frame_id = u32(kHeaderFixed);
  std::uint64_t at = kHeaderFixed + 4 + frame_id + fixed;
  if (at > bytes.size()) return "declares more bytes than the message has";
  if (element > 0) {
    if (at + 4 > bytes.size()) return "declares more bytes than the message has";
    const std::uint64_t count = u32(static_cast<std::size_t>(at));
    if (count * element > bytes.size() - at - 4) return "declares more array elements than the message has bytes for";
    at += 4 + count * element;
  }
  return at == bytes.size() ? nullptr : "has bytes left over after its fields";
}

template <typename Message>
const char* layoutOf(const std::vector<std::uint8_t>& bytes);
template <>
const char* layoutOf<InsSolution>(const std::vector<std::uint8_t>& bytes) { return layoutProblem(bytes, 6 * 8, 0); }
template <>
const char* layoutOf<PodState>(const std::vector<std::uint8_t>& bytes) { return layoutProblem(bytes, 4 * 8, 0); }

/// PodState before the gimbal roll (docs/frames.md): header, pan, tilt, focal. Its bags are
/// still read, the roll 0.
constexpr const char* kTwoAxisPodStateMd5 = "8a940c020987089a74f0c901878d6c78";

const char* deserializeTwoAxis(const std::vector<std::uint8_t>& bytes, PodState& out) {
  if (const char* why = layoutProblem(bytes, 3 * 8, 0)) return why;
  ros::serialization::IStream in(const_cast<std::uint8_t*>(bytes.data()), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, out.header);
  ros::serialization::deserialize(in, out.pan_deg);
  ros::serialization::deserialize(in, out.tilt_deg);
  ros::serialization::deserialize(in, out.focal_mm);
  out.roll_deg = 0.0;
  return nullptr;
}
template <>
const char* layoutOf<DetectionArray>(const std::vector<std::uint8_t>& bytes) { return layoutProblem(bytes, 8, 32); }

/// DetectionArray before the laser range: header, frame, detections of (target_id, u,
/// v). Its bags are still read, as not ranged.
constexpr const char* kUnrangedDetectionArrayMd5 = "3cf58f0dc2a6431b56097c8f79b8e38c";

const char* deserializeUnranged(const std::vector<std::uint8_t>& bytes, DetectionArray& out) {
  if (const char* why = layoutProblem(bytes, 8, 24)) return why;
  ros::serialization::IStream in(const_cast<std::uint8_t*>(bytes.data()), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, out.header);
  ros::serialization::deserialize(in, out.frame);
  std::uint32_t count = 0;
  ros::serialization::deserialize(in, count);
  out.detections.resize(count);
  for (TargetDetection& d : out.detections) {
    ros::serialization::deserialize(in, d.target_id);
    ros::serialization::deserialize(in, d.u_px);
    ros::serialization::deserialize(in, d.v_px);
    d.range_m = 0.0;
  }
  return nullptr;
}

/// One message as the bag holds it: its connection's type and definition, its bytes.
struct RawMessage {
  std::uint64_t position = 0;  ///< 0, 1, 2 … over the topics read
  std::string topic, datatype, md5sum;
  std::vector<std::uint8_t> bytes;
};

/// A message of the bag as @p Message, or why not (static or interned text).
template <typename Message>
const char* deserialize(const RawMessage& m, Message& out) {
  if (m.datatype != DataType<Message>::value()) {
    return internText("not a " + std::string(DataType<Message>::value()) + " (" + m.datatype + ")");
  }
  if constexpr (std::is_same_v<Message, PodState>) {
    if (m.md5sum == kTwoAxisPodStateMd5) return deserializeTwoAxis(m.bytes, out);
  }
  if constexpr (std::is_same_v<Message, DetectionArray>) {
    if (m.md5sum == kUnrangedDetectionArrayMd5) return deserializeUnranged(m.bytes, out);
  }
  if (m.md5sum != MD5Sum<Message>::value()) {
    return internText("a " + m.datatype + " of another definition (md5 " + m.md5sum + ")");
  }
  if (const char* why = layoutOf<Message>(m.bytes)) return why;
  ros::serialization::IStream in(const_cast<std::uint8_t*>(m.bytes.data()), static_cast<std::uint32_t>(m.bytes.size()));
  ros::serialization::deserialize(in, out);
  return nullptr;
}

/// The chosen topics, and what each message of them becomes.
struct BagStreams {
  template <typename Message, typename Add, typename Where>
  static void pose(const RawMessage& m, StreamRejections& rejected, const Add& add, const Where& where) {
    Message msg;
    if (const char* why = deserialize(m, msg)) {
      rejected.add(where(), why, why);
    } else {
      add(msg);
    }
  }
  std::string path, ins, pod, det;
  RecordedStreams* streams;
  void add(const RawMessage& m) const {
    RecordedStreams& s = *streams;
    auto where = [&] { return path + ": message " + std::to_string(m.position) + " (" + m.topic + ")"; };
    if (m.topic == ins) {
      pose<InsSolution>(m, s.rejected_ins, [&](const InsSolution& msg) { s.addIns(insSample(msg), where); }, where);
    } else if (m.topic == pod) {
      pose<PodState>(m, s.rejected_pod, [&](const PodState& msg) { s.addPod(podSample(msg), where); }, where);
    } else if (m.topic == det) {
      DetectionArray msg;
      if (const char* why = deserialize(m, msg)) {
        // The message's detections cannot be counted: one record stands for them.
        s.detections.push_back(failedDetection(m.position, why, why));
        return;
      }
      for (const auto& d : msg.detections) {
        DetectionRecord r;
        r.position = m.position;
        r.detection = {seconds(msg.header.stamp), msg.frame, d.target_id, {d.u_px, d.v_px}};
        if (d.range_m != 0.0) r.detection.range_m = d.range_m;  // 0: not ranged
        s.detections.push_back(std::move(r));
      }
    }
  }
};

// --- A bag read front to back, without its index ------------------------------------
//
// rosbag needs the index at the end of the file; a recording cut short (power loss, a
// killed recorder, a copy that stopped) has none. The format (ROS wiki, Bags/Format/2.0)
// is a series of records — header length, header fields "name=value", data length,
// data — and the messages are in chunk records (compressed or not) with connection
// records that name their topic and type: enough to read what is there.

class SequentialBag {
 public:
  static constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
  explicit SequentialBag(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    file_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  bool isBag() const { return std::string_view(file_).substr(0, kMagic.size()) == kMagic; }

  /// Calls @p message(connection, bytes) for every whole message, in file order, and
  /// @p connection(id, topic, type, md5) for every connection record.
  template <typename OnConnection, typename OnMessage>
  void read(OnConnection connection, OnMessage message, InputDamage& damage) const {
    std::size_t pos = kMagic.size();
    while (pos < file_.size()) {
      Record r;
      const std::size_t start = pos;
      if (!next(file_, pos, r)) {
        if (r.op == kChunk && r.compression == "none") {
          // A chunk cut short: the records that are whole inside it are still messages.
          records(std::string_view(file_).substr(r.data_offset), connection, message);
        }
        damage.truncated_bytes += file_.size() - start;
        damage.note(path_ + ": the bag is cut short at byte " + std::to_string(start) + " (" +
                    std::to_string(file_.size() - start) + " bytes of an incomplete record" +
                    (r.op == kChunk && r.compression != "none" ? ", a " + r.compression + " chunk: lost" : "") + ")");
        return;
      }
      if (r.op == kChunk) {
        std::string plain;
        const std::string_view data = std::string_view(file_).substr(r.data_offset, r.data_length);
        if (!decompress(r, data, plain)) {
          damage.note(path_ + ": a " + r.compression + " chunk at byte " + std::to_string(start) +
                      " does not decompress: skipped");
          damage.skipped_bytes += pos - start;
          continue;
        }
        records(r.compression == "none" ? data : std::string_view(plain), connection, message);
      } else if (r.op == kConnection) {
        records(std::string_view(file_).substr(start, pos - start), connection, message);
      }
    }
  }

 private:
  static constexpr std::uint8_t kMessage = 0x02, kChunk = 0x05, kConnection = 0x07;
  struct Record {
    std::uint8_t op = 0;
    std::uint32_t conn = 0;
    std::string topic, compression, type, md5;
    std::uint32_t size = 0;  ///< chunk: uncompressed size
    std::size_t data_offset = 0, data_length = 0;
  };
  static std::uint32_t u32(std::string_view s, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, s.data() + at, 4);
    return v;
  }
  /// Header fields "name=value" of length-prefixed entries; false if malformed.
  static bool fields(std::string_view header, Record& r) {
    for (std::size_t at = 0; at < header.size();) {
      if (header.size() - at < 4) return false;
      const std::uint32_t length = u32(header, at);
      if (length > header.size() - at - 4) return false;
      const std::string_view field = header.substr(at + 4, length);
      at += 4 + length;
      const std::size_t eq = field.find('=');
      if (eq == std::string_view::npos) return false;
      const std::string_view name = field.substr(0, eq), value = field.substr(eq + 1);
      if (name == "op" && value.size() == 1) r.op = static_cast<std::uint8_t>(value[0]);
      if (name == "conn" && value.size() == 4) r.conn = u32(value, 0);
      if (name == "size" && value.size() == 4) r.size = u32(value, 0);
      if (name == "topic") r.topic = std::string(value);
      if (name == "compression") r.compression = std::string(value);
      if (name == "type") r.type = std::string(value);
      if (name == "md5sum") r.md5 = std::string(value);
    }
    return true;
  }
  /// The record at @p pos; false (r filled as far as it goes) when it is cut short.
  static bool next(std::string_view s, std::size_t& pos, Record& r) {
    if (s.size() - pos < 4) return false;
    const std::uint32_t header = u32(s, pos);
    if (header > s.size() - pos - 4 || !fields(s.substr(pos + 4, header), r)) return false;
    const std::size_t length_at = pos + 4 + header;
    if (s.size() - length_at < 4) return false;
    r.data_offset = length_at + 4;
    r.data_length = u32(s, length_at);
    if (r.data_length > s.size() - r.data_offset) return false;
    pos = r.data_offset + r.data_length;
    return true;
  }
  template <typename OnConnection, typename OnMessage>
  static void records(std::string_view chunk, OnConnection& connection, OnMessage& message) {
    for (std::size_t pos = 0; pos < chunk.size();) {
      Record r;
      if (!next(chunk, pos, r)) return;
      if (r.op == kConnection) {
        Record c;  // the data is a connection header: topic, type, md5sum, …
        if (fields(chunk.substr(r.data_offset, r.data_length), c)) connection(r.conn, r.topic, c.type, c.md5);
      } else if (r.op == kMessage) {
        message(r.conn, chunk.substr(r.data_offset, r.data_length));
      }
    }
  }
  static bool decompress(const Record& r, std::string_view data, std::string& out) {
    if (r.compression == "none") return true;
    out.resize(r.size);
    unsigned int size = r.size;
    if (r.compression == "bz2") {
      return BZ2_bzBuffToBuffDecompress(out.data(), &size, const_cast<char*>(data.data()),
                                        static_cast<unsigned int>(data.size()), 0, 0) == BZ_OK && size == r.size;
    }
    if (r.compression == "lz4") {
      return roslz4_buffToBuffDecompress(const_cast<char*>(data.data()), static_cast<unsigned int>(data.size()),
                                         out.data(), &size) == ROSLZ4_OK && size == r.size;
    }
    return false;
  }
  std::string path_;
  std::string file_;
};

}  // namespace

namespace {

/// The topics to read, by type unless named.
BagStreams chooseTopics(const StreamCensus& census, const StreamNames& topics, const std::string& path,
                        RecordedStreams& streams) {
  BagStreams chosen;
  chosen.path = path;
  chosen.streams = &streams;
  chosen.ins = census.choose(DataType<InsSolution>::value(), topics.ins, "topic", "--ins-topic", path);
  chosen.pod = census.choose(DataType<PodState>::value(), topics.pod, "topic", "--pod-topic", path);
  chosen.det = census.choose(DataType<DetectionArray>::value(), topics.detections, "topic", "--detections-topic", path);
  streams.selection = "bag topics: INS from " + chosen.ins + ", pod from " + chosen.pod + ", detections from " +
                      chosen.det;
  streams.ins_source = path + " topic " + chosen.ins;
  streams.pod_source = path + " topic " + chosen.pod;
  return chosen;
}

/// Through rosbag and its index.
StreamCensus readIndexed(rosbag::Bag& bag, const std::string& path, const StreamNames& topics,
                         RecordedStreams& streams) {
  StreamCensus census;
  try {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      // (a topic recorded over several connections is counted once: its view has them all)
      if (census.types(c->topic).empty()) census.add(c->topic, c->datatype, rosbag::View(bag, rosbag::TopicQuery(c->topic)).size());
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(path + ": cannot read the bag's index: " + e.what());
  }
  const BagStreams chosen = chooseTopics(census, topics, path, streams);
  RawMessage raw;
  try {
    rosbag::View view(bag, rosbag::TopicQuery({chosen.ins, chosen.pod, chosen.det}));
    for (const rosbag::MessageInstance& m : view) {
      raw.topic = m.getTopic();
      raw.datatype = m.getDataType();
      raw.md5sum = m.getMD5Sum();
      raw.bytes.resize(m.size());
      ros::serialization::OStream copy(raw.bytes.data(), static_cast<std::uint32_t>(raw.bytes.size()));
      m.write(copy);
      chosen.add(raw);
      ++raw.position;
    }
  } catch (const rosbag::BagException& e) {
    streams.damage.note(path + ": reading stopped after " + std::to_string(raw.position) + " messages: " + e.what());
  } catch (const ros::Exception& e) {  // a chunk that does not read back
    streams.damage.note(path + ": reading stopped after " + std::to_string(raw.position) + " messages: " + e.what());
  }
  return census;
}

/// Front to back without the index: a census pass, then the chosen topics.
StreamCensus readSequentially(const SequentialBag& bag, const std::string& path, const StreamNames& topics,
                              RecordedStreams& streams) {
  struct Connection {
    std::string topic, type, md5;
  };
  std::map<std::uint32_t, Connection> connections;
  auto on_connection = [&](std::uint32_t id, const std::string& topic, const std::string& type, const std::string& md5) {
    connections[id] = {topic, type, md5};
  };
  std::map<std::uint32_t, std::uint64_t> counts;
  InputDamage census_damage;
  bag.read(on_connection, [&](std::uint32_t id, std::string_view) { ++counts[id]; }, census_damage);
  StreamCensus census;
  for (const auto& [id, n] : counts) {
    const auto c = connections.find(id);
    if (c != connections.end()) census.add(c->second.topic, c->second.type, n);
  }
  const BagStreams chosen = chooseTopics(census, topics, path, streams);
  RawMessage raw;
  bag.read(on_connection, [&](std::uint32_t id, std::string_view data) {
    const auto c = connections.find(id);
    if (c == connections.end()) return;
    if (c->second.topic != chosen.ins && c->second.topic != chosen.pod && c->second.topic != chosen.det) return;
    raw.topic = c->second.topic;
    raw.datatype = c->second.type;
    raw.md5sum = c->second.md5;
    raw.bytes.assign(data.begin(), data.end());
    chosen.add(raw);
    ++raw.position;
  }, streams.damage);
  streams.damage.note(path + ": the bag has no index (a recording cut short?): read front to back, " +
                      std::to_string(raw.position) + " messages of the chosen topics; messages are in file order, "
                      "not sorted by time");
  return census;
}

}  // namespace

RecordedStreams readBag(const std::string& path, const StreamNames& topics) {
  RecordedStreams streams;
  streams.detections_source = path;
  streams.position_name = "message";
  StreamCensus census;
  rosbag::Bag bag;
  bool indexed = true;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    indexed = false;
    const SequentialBag sequential(path);
    if (!sequential.isBag()) throw InputError(path + ": not a rosbag (" + e.what() + ")");
    census = readSequentially(sequential, path, topics, streams);
  }
  if (indexed) census = readIndexed(bag, path, topics, streams);
  if (streams.ins.empty() || streams.pod.empty()) {
    const bool no_ins = streams.ins.empty();
    const StreamRejections& r = no_ins ? streams.rejected_ins : streams.rejected_pod;
    throw InputError(path + ": no valid " + (no_ins ? "INS" : "pod") + " samples in the bag (" +
                     std::to_string(r.count) + " refused" +
                     (r.examples.empty() ? "" : ", the first: " + r.examples.front().why) + "); it holds " +
                     census.describe());
  }
  return streams;
}

void writeBag(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
              const std::vector<Detection>& detections, const BagTopics& topics) {
  // rosbag writes by name: to a temporary name beside it, renamed when complete.
  OutputPath output(path);
  // rosbag::Bag's destructor closes the file and throws if that fails (a full disk):
  // after a failure the bag is let go without its destructor, which would terminate.
  auto owned = std::make_unique<rosbag::Bag>();
  rosbag::Bag& bag = *owned;
  try {
    bag.open(output.temporaryPath(), rosbag::bagmode::Write);
    for (const auto& s : ins) {
      const InsSolution m = insMessage(s);
      bag.write(topics.ins, m.header.stamp, m);
    }
    for (const auto& s : pod) {
      const PodState m = podMessage(s);
      bag.write(topics.pod, m.header.stamp, m);
    }
    forEachImage(detections, [&](std::size_t first, std::size_t last) {
      const Detection& d = detections[first];
      const DetectionArray::ConstPtr m = detectionArrayMessage(d.stamp, d.frame, &d, last - first);
      bag.write(topics.detections, rosTime(d.stamp), m);
    });
    bag.close();
  } catch (const rosbag::BagException& e) {
    const int error = errno;
    owned.release();  // NOLINT: deliberately not destroyed (see above); the process reports and ends
    throw OutputError(path + ": cannot write bag: " + e.what() + (error ? std::string(": ") + std::strerror(error) : ""));
  } catch (const std::out_of_range& e) {
    owned.release();  // NOLINT: as above
    throw OutputError(path + ": cannot write bag: " + e.what());
  }
  output.commit();
}

}  // namespace sea_target_geolocation
