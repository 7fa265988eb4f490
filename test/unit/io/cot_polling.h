// What the CoT transport tests share: a monotonic clock and polling until a condition.
#pragma once

#include <chrono>
#include <thread>

#include "sea_target_geolocation/io/cot_transport.h"

namespace sea_target_geolocation {
namespace test {

inline double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Polls the transport until @p done or @p seconds.
template <typename Done>
bool pollUntil(CotTransport& t, Done done, double seconds) {
  const double until = now() + seconds;
  while (now() < until) {
    t.poll(now());
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

}  // namespace test
}  // namespace sea_target_geolocation
