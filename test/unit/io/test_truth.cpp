// truth.csv: static targets and tracks, interpolated at any stamp.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <utility>
#include <vector>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {
namespace {

TEST(Truth, SeveralRowsForATargetNeedStamps) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_truth_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << "target_id,lat_deg,lon_deg,height_m\n1,38.8,121.6,0\n2,38.9,121.6,0\n1,38.81,121.6,0\n";
  try {
    readTruthCsv(path.string());
    ADD_FAILURE() << "ambiguous truth accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(":4: a second row for target 1 (first at line 2)"), std::string::npos) << e.what();
  }
  // With a byte-order mark before `stamp`, a moving target is still a track.
  std::ofstream(path) << "\xEF\xBB\xBFstamp,target_id,lat_deg,lon_deg,height_m\n10,1,38.8,121.6,0\n20,1,38.9,121.6,0\n";
  const TruthTable truth = readTruthCsv(path.string());
  EXPECT_FALSE(truth.isStatic(1));
  EXPECT_NEAR(truth.at(1, 15.0)->lat_deg, 38.85, 1e-12);
  std::filesystem::remove(path);
}

// A truth track's place for a stamp is guessed from the stamp (tracks are sampled
// steadily) and searched for when the guess misses: on steady, jittered, bunched and
// repeated stamps, at the ends, between and outside, it must be the interpolation
// between the last entry at or before the stamp and the next — done here by a scan.
TEST(Truth, InterpolatesBetweenTheEntriesAroundAnyStamp) {
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int kind = 0; kind < 4; ++kind) {
    TruthTable truth;
    std::vector<std::pair<double, double>> entries;  // stamp, latitude
    double t = 100.0;
    for (int i = 0; i < 200; ++i) {
      if (kind == 1) t += 0.5 + unit(rng);                  // jittered
      else if (kind == 2) t += i < 150 ? 0.01 : 20.0;        // bunched, then sparse
      else if (kind == 3) t += i % 3 == 0 ? 0.0 : 1.0;       // repeated stamps
      else t += 1.0;                                         // steady
      entries.push_back({t, 38.0 + 0.001 * i});
      truth.add(7, t, {38.0 + 0.001 * i, 121.6, 0.0});
    }
    truth.finish();
    const double first = entries.front().first, last = entries.back().first;
    for (int k = 0; k < 2000; ++k) {
      const double stamp = k < 5 ? std::vector<double>{first, last, first - 1e-9, last + 1e-9, entries[77].first}[k]
                                 : first - 2.0 + (last - first + 4.0) * unit(rng);
      const auto got = truth.at(7, stamp);
      if (stamp < first || stamp > last) {
        EXPECT_FALSE(got) << stamp;
        continue;
      }
      ASSERT_TRUE(got) << stamp;
      std::size_t upper = 0;
      while (upper < entries.size() && !(stamp < entries[upper].first)) ++upper;
      double expected = entries.back().second;
      if (upper < entries.size()) {
        const auto &a = entries[upper - 1], &b = entries[upper];
        expected = a.second + (b.first > a.first ? (stamp - a.first) / (b.first - a.first) : 0.0) * (b.second - a.second);
      }
      ASSERT_NEAR(got->lat_deg, expected, 1e-12) << "kind " << kind << " stamp " << stamp;
      ASSERT_NEAR(truth.ecefAt(7, stamp)->lat_deg, expected, 1e-12);
    }
    EXPECT_FALSE(truth.at(7, NAN));
    EXPECT_FALSE(truth.at(8, first));
  }
}

}  // namespace
}  // namespace sea_target_geolocation
