#include "sea_target_geolocation/io/lcm_receiver.h"
#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/core/validation.h"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <stdexcept>

namespace sea_target_geolocation {

LcmReceiver::LcmReceiver(const std::string& url, const LcmChannels& channels, Handlers handlers)
    : channels_(channels), handlers_(std::move(handlers)), lcm_(std::make_unique<lcm::LCM>(url)) {
  if (!lcm_->good()) throw std::runtime_error("LCM does not open on '" + url + "'");
  for (const std::string* channel : {&channels_.ins, &channels_.pod, &channels_.detections}) {
    // LCM matches channel names as regular expressions; ours are plain words.
    lcm_->subscribeFunction(*channel,
                            +[](const lcm::ReceiveBuffer* rbuf, const std::string& name, LcmReceiver* self) {
                              self->onMessage(rbuf->data, rbuf->data_size, name);
                            },
                            this);
  }
}

LcmReceiver::~LcmReceiver() { stop(); }

void LcmReceiver::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread(&LcmReceiver::run, this);
}

void LcmReceiver::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

bool LcmReceiver::publish(const std::string& channel, const void* data, std::size_t size) {
  return lcm_->publish(channel, data, static_cast<unsigned>(size)) == 0;
}

void LcmReceiver::run() {
  while (running_) {
    // The timeout bounds how long stop() waits for the thread.
    if (lcm_->handleTimeout(100) < 0) {
      ++counts_.handle_errors;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
}

void LcmReceiver::onMessage(const void* data, std::size_t size, const std::string& channel) {
  auto reject = [&](std::atomic<std::uint64_t>& counter, const std::string& why) {
    ++counter;
    if (handlers_.rejected) handlers_.rejected(channel, why);
  };
  if (channel == channels_.ins) {
    const Maybe<InsSample> s = decodeIns(data, size);
    const char* why = !s ? s.why() : !(s->stamp > 0) ? "stamp (utime) not positive" : invalidIns(s->pose);
    if (why) return reject(counts_.rejected_ins, why);
    ++counts_.ins;
    if (handlers_.ins) handlers_.ins(*s);
  } else if (channel == channels_.pod) {
    const Maybe<PodSample> s = decodePod(data, size);
    const char* why = !s ? s.why() : !(s->stamp > 0) ? "stamp (utime) not positive" : invalidPod(s->pod);
    if (why) return reject(counts_.rejected_pod, why);
    ++counts_.pod;
    if (handlers_.pod) handlers_.pod(*s);
  } else if (channel == channels_.detections) {
    Maybe<DetectionImage> image = decodeDetections(data, size);
    if (!image) return reject(counts_.rejected_images, image.why());
    ++counts_.images;
    counts_.detections += image->detections.size();
    if (handlers_.detections) handlers_.detections(*std::move(image));
  }
}

LcmCounts LcmReceiver::counts() const {
  LcmCounts c;
  c.ins = counts_.ins;
  c.pod = counts_.pod;
  c.images = counts_.images;
  c.detections = counts_.detections;
  c.rejected_ins = counts_.rejected_ins;
  c.rejected_pod = counts_.rejected_pod;
  c.rejected_images = counts_.rejected_images;
  c.handle_errors = counts_.handle_errors;
  return c;
}

}  // namespace sea_target_geolocation
