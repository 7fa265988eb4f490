#include "sea_target_geolocation/core/streams.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation {

void StreamRejections::add(const std::string& where, const std::string& why, const char* category, double stamp) {
  ++count;
  if (reasons.size() < kMaxReasons || reasons.count(category)) {
    ++reasons[category];
  } else {
    ++reasons["other reasons"];
  }
  if (examples.size() < kMaxExamples) examples.push_back({where, why});
  if (std::isfinite(stamp)) refused.push_back({stamp, category});
}

void StreamRejections::recount(const char* from, const char* to) {
  const auto it = reasons.find(from);
  if (it == reasons.end() || it->second == 0) return;
  if (--it->second == 0) reasons.erase(it);
  ++reasons[to];
}

const std::string& DetectionRecord::parseError() const {
  static const std::string none;
  return failure ? failure->why : none;
}

std::string RecordedStreams::afterJump(const ClockJump& jump) {
  return "after the clock went back " + fixed(jump.back_s, 3) + " s at " + jump.where +
         ": its offset to the images is unknown";
}

bool RecordedStreams::sameSample(const InsSample& a, const InsSample& b) {
  const InsPose &p = a.pose, &q = b.pose;
  return p.lat_deg == q.lat_deg && p.lon_deg == q.lon_deg && p.height_m == q.height_m &&
         p.heading_deg == q.heading_deg && p.pitch_deg == q.pitch_deg && p.roll_deg == q.roll_deg;
}

bool RecordedStreams::sameSample(const PodSample& a, const PodSample& b) {
  const PodAngles &p = a.pod, &q = b.pod;
  return p.pan_deg == q.pan_deg && p.tilt_deg == q.tilt_deg && p.focal_mm == q.focal_mm && p.roll_deg == q.roll_deg;
}

std::string RecordedStreams::where(const DetectionRecord& record) const {
  if (position_name == "line") return detections_source + ":" + std::to_string(record.position);
  return detections_source + ": " + position_name + " " + std::to_string(record.position);
}

DetectionRecord failedDetection(std::uint64_t position, std::string why, const char* category,
                                std::array<std::string, 3> raw_keys) {
  DetectionRecord r;
  r.detection.pixel = {NAN, NAN};
  r.position = position;
  for (auto& key : raw_keys) key = std::string(printableField(key));  // never binary into an output field
  r.failure = std::make_shared<const RecordFailure>(RecordFailure{std::move(why), category, std::move(raw_keys)});
  return r;
}

std::uint64_t StreamCensus::count(const std::string& name, const std::string& type) const {
  const auto n = counts_.find(name);
  if (n == counts_.end()) return 0;
  const auto t = n->second.find(type);
  return t == n->second.end() ? 0 : t->second;
}

const std::map<std::string, std::uint64_t>& StreamCensus::types(const std::string& name) const {
  static const std::map<std::string, std::uint64_t> none;
  const auto n = counts_.find(name);
  return n == counts_.end() ? none : n->second;
}

std::string StreamCensus::choose(const std::string& type, const std::string& requested, const std::string& what,
                                 const std::string& option, const std::string& origin) const {
  if (!requested.empty()) {
    if (counts_.count(requested)) return requested;
    throw InputError(origin + ": no " + what + " '" + requested + "' (" + option + ") in it; it holds " + describe());
  }
  std::vector<std::string> carriers;
  for (const auto& [name, types] : counts_) {
    if (types.count(type)) carriers.push_back(name);
  }
  if (carriers.size() == 1) return carriers.front();
  if (carriers.empty()) {
    throw InputError(origin + ": no " + type + " messages in it; it holds " +
                     (counts_.empty() ? std::string("nothing") : describe()) + "; name the " + what + " with " +
                     option);
  }
  std::string list;
  for (const auto& name : carriers) list += (list.empty() ? "'" : ", '") + name + "' (" + std::to_string(count(name, type)) + ")";
  throw InputError(origin + ": " + type + " messages on several " + what + "s: " + list + "; choose one with " + option);
}

std::string StreamCensus::describe() const {
  std::vector<std::pair<std::uint64_t, std::string>> entries;
  for (const auto& [name, types] : counts_) {
    for (const auto& [type, n] : types) {
      entries.push_back({n, quotedForMessage(name, 64) + " " + std::to_string(n) + " × " + type});
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string out;
  for (std::size_t i = 0; i < entries.size() && i < 30; ++i) out += (i ? ", " : "") + entries[i].second;
  if (entries.size() > 30) out += ", … (" + std::to_string(entries.size() - 30) + " more)";
  return out;
}

namespace {

class MemoryInput : public RecordedInput {
 public:
  std::unique_ptr<DetectionSource> detections() const override {
    return std::make_unique<DetectionList>(streams.detections);
  }
};

}  // namespace

std::unique_ptr<RecordedInput> inputInMemory(RecordedStreams streams) {
  auto input = std::make_unique<MemoryInput>();
  input->streams = std::move(streams);
  return input;
}

}  // namespace sea_target_geolocation
