// The one image-pose rule: a recording fed to PoseTimeline message by
// message, as a live graph receives it, gives every image the answer the whole
// recording gives — at outage edges, with the filter, with a detector ahead of or
// behind the streams — and an answer that later samples could change is never final.
#include <gtest/gtest.h>

#include <algorithm>

#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/core/streams.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

/// A 20 s flight with INS latency and outages of 0.07, 0.13, 0.45 and 1.5 s (INS) and
/// 0.09, 0.16, 1.2 s (pod): around and past max_gap_s (0.1 s).
Simulation flightWithOutages() {
  Scenario s;
  s.seed = 21;
  s.duration_s = 20.0;
  s.ins_latency_s = 0.012;
  s.pod_latency_s = -0.008;
  s.targets = {{1, 1500, 0, 0, 0}, {2, 1600, 120, 0.5, 0}};
  Simulation sim = simulate(s);
  auto drop = [&](auto& samples, std::vector<std::pair<double, double>> outages) {
    const double t0 = sim.ins.front().stamp;
    samples.erase(std::remove_if(samples.begin(), samples.end(),
                                 [&](const auto& x) {
                                   for (auto [a, b] : outages) {
                                     if (x.stamp - t0 >= a && x.stamp - t0 < b) return true;
                                   }
                                   return false;
                                 }),
                  samples.end());
  };
  drop(sim.ins, {{2.0, 2.07}, {4.0, 4.13}, {6.0, 6.45}, {9.0, 10.5}});
  drop(sim.pod, {{3.0, 3.09}, {5.0, 5.16}, {12.0, 13.2}});
  return sim;
}

struct Answer {
  bool ok;
  std::string why;
  InsPose ins;
  PodAngles pod;
  std::optional<LosAttitude> los;
};

Answer of(const ImagePose& p) { return {p.ok(), p.why, p.platform.value_or(InsPose{}), p.pod, p.line_of_sight}; }

void expectSame(const Answer& live, const Answer& offline, double t) {
  ASSERT_EQ(live.ok, offline.ok) << "image " << t << ": live '" << live.why << "', offline '" << offline.why << "'";
  if (!live.ok) {
    // Without a pose, the same reason: a user reads the same report live and offline.
    EXPECT_EQ(live.why, offline.why) << "image " << t;
    return;
  }
  // The same samples through the same arithmetic: equal to the bit.
  EXPECT_EQ(live.ins.lat_deg, offline.ins.lat_deg) << t;
  EXPECT_EQ(live.ins.heading_deg, offline.ins.heading_deg) << t;
  EXPECT_EQ(live.pod.pan_deg, offline.pod.pan_deg) << t;
  ASSERT_EQ(live.los.has_value(), offline.los.has_value()) << t;
  if (live.los) {
    EXPECT_EQ(live.los->heading_deg, offline.los->heading_deg) << t;
  }
}

/// Feeds the flight in arrival order (each sample at its own stamp; each image at its
/// stamp + @p detector_delay_s) and asks for each image until its answer is final.
void liveEqualsOffline(bool filter, double detector_delay_s) {
  Simulation sim = flightWithOutages();
  sim.config.filter.enabled = filter;
  RecordedStreams streams = test::streamsOf(sim);
  const PoseTimeline offline = PoseTimeline::recorded(sim.config, streams);
  PoseTimeline live(sim.config, filter ? PoseTimeline::LineOfSight::Filter : PoseTimeline::LineOfSight::None);
  struct Event {
    double at;
    int kind;  // 0 INS, 1 pod, 2 image
    std::size_t index;
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < sim.ins.size(); ++i) {
    events.push_back({sim.ins[i].stamp, 0, i});
  }
  for (std::size_t i = 0; i < sim.pod.size(); ++i) events.push_back({sim.pod[i].stamp, 1, i});
  std::vector<double> images;
  forEachImage(sim.detections, [&](std::size_t first, std::size_t) { images.push_back(sim.detections[first].stamp); });
  for (std::size_t i = 0; i < images.size(); ++i) events.push_back({images[i] + detector_delay_s, 2, i});
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.at < b.at; });

  std::vector<double> waiting;  // images asked for, not yet final
  std::size_t finals = 0, no_pose = 0;
  auto ask = [&](bool ended) {
    std::vector<double> still;
    for (double t : waiting) {
      const ImagePose p = live.at(t, ended);
      if (!p.final) {
        still.push_back(t);
        continue;
      }
      ++finals;
      no_pose += !p.ok();
      expectSame(of(p), of(offline.at(t)), t);
    }
    waiting.swap(still);
  };
  for (const Event& e : events) {
    if (e.kind == 0) live.addIns(sim.ins[e.index]);
    if (e.kind == 1) live.addPod(sim.pod[e.index]);
    if (e.kind == 2) waiting.push_back(images[e.index]);
    ask(false);
  }
  live.runFilter(INFINITY);  // the end of the recording: the rest as a live graph's wait_s would
  ask(true);
  EXPECT_EQ(finals, images.size());
  EXPECT_GT(no_pose, 60u);  // the outages are there
  if (filter) {
    ASSERT_EQ(live.lineOfSight().size(), offline.lineOfSight().size());
    for (std::size_t i = 0; i < live.lineOfSight().size(); ++i) {
      EXPECT_EQ(live.lineOfSight().samples()[i].stamp, offline.lineOfSight().samples()[i].stamp);
      EXPECT_EQ(live.lineOfSight().samples()[i].attitude.pitch_deg, offline.lineOfSight().samples()[i].attitude.pitch_deg);
    }
  }
}

TEST(PoseTimeline, LiveFeedingGivesTheRecordingsAnswersWithADetectorBehind) { liveEqualsOffline(false, 0.4); }
TEST(PoseTimeline, LiveFeedingGivesTheRecordingsAnswersWithADetectorAhead) { liveEqualsOffline(false, -0.03); }
TEST(PoseTimeline, LiveFeedingGivesTheRecordingsAnswersWithTheFilter) { liveEqualsOffline(true, 0.05); }

// A bug once here: an image just after the last sample before a 15 s outage was
// extrapolated live (44–389 m off) where the recording says NO_POSE.
TEST(PoseTimeline, AtTheEdgeOfAnOutageTheAnswerWaitsThenIsNoPose) {
  Config config;
  PoseTimeline live(config, PoseTimeline::LineOfSight::None);
  for (int k = 0; k <= 50; ++k) {
    live.addIns({100.0 + 0.02 * k, {38.86, 121.64, 150, 10, 0, 0}});
    live.addPod({100.0 + 0.02 * k, {180, -5, 50}});
  }
  // INS stops at 101.0; an image at 101.03, within max_gap_s of its last sample.
  EXPECT_FALSE(live.at(101.03).final);
  for (int k = 51; k <= 70; ++k) live.addPod({100.0 + 0.02 * k, {180, -5, 50}});  // the pod goes on to 101.4
  const ImagePose p = live.at(101.03);
  EXPECT_TRUE(p.final);
  EXPECT_FALSE(p.ok());
  EXPECT_STREQ(p.why, "gap in the stream longer than max_gap_s");
  // The same image when the INS resumes 15 s later: NO_POSE for the same reason (the
  // bracket is the gap), as the recording says it.
  live.addIns({116.0, {38.86, 121.64, 150, 10, 0, 0}});
  EXPECT_STREQ(live.at(101.03).why, "gap in the stream longer than max_gap_s");
  // At the end of a recording (every stream over) the same image is extrapolated.
  PoseTimeline ending(config, PoseTimeline::LineOfSight::None);
  for (int k = 0; k <= 50; ++k) {
    ending.addIns({100.0 + 0.02 * k, {38.86, 121.64, 150, 10, 0, 0}});
    ending.addPod({100.0 + 0.02 * k, {180, -5, 50}});
  }
  EXPECT_TRUE(ending.at(101.03, /*assume_ended=*/true).ok());
}

TEST(PoseTimeline, AFirstSampleAloneWaitsForTheSecond) {
  // The first image of a replay was NO_POSE ("single sample") live where process gave OK.
  Config config;
  PoseTimeline live(config, PoseTimeline::LineOfSight::None);
  live.addIns({100.0, {38.86, 121.64, 150, 10, 0, 0}});
  live.addPod({100.0, {180, -5, 50}});
  EXPECT_FALSE(live.at(99.99).final);
  live.addIns({100.02, {38.86, 121.64, 150, 10, 0, 0}});
  live.addPod({100.02, {180, -5, 50}});
  const ImagePose p = live.at(99.99);
  EXPECT_TRUE(p.final);
  EXPECT_TRUE(p.ok());  // extrapolated back 10 ms, as process does
}

TEST(PoseTimeline, ALiveHistoryKeepsThirtySecondsBehindTheNewestSample) {
  Config config;
  PoseTimeline live(config, PoseTimeline::LineOfSight::None);
  live.forgetOld();  // (nothing yet: nothing to do)
  for (int k = 0; k <= 5000; ++k) {  // 100 s at 50 Hz
    live.addIns({100.0 + 0.02 * k, {38.86, 121.64, 150, 10, 0, 0}});
    live.addPod({100.0 + 0.02 * k, {180, -5, 50}});
  }
  EXPECT_TRUE(live.at(110.0).ok());
  live.forgetOld();
  EXPECT_NEAR(live.ins().firstStamp(), 200.0 - PoseTimeline::kLiveHistory_s, 0.021);
  EXPECT_FALSE(live.at(110.0).ok()) << "forgotten";
  EXPECT_TRUE(live.at(200.0 - PoseTimeline::kLiveHistory_s + 1.0).ok()) << "kept";
}

}  // namespace
}  // namespace sea_target_geolocation
