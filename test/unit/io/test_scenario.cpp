// Scenario files: as strict as configurations, and within limits.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/scenario.h"

namespace sea_target_geolocation {
namespace {

// Absurd rates would run out of memory; scenarios are as strict as configurations.
TEST(Simulator, ScenariosWithinLimitsAndStrictYaml) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_scenario_" + std::to_string(::getpid()) + ".yaml");
  auto error = [&](const std::string& yaml) {
    std::ofstream(path) << yaml;
    try {
      loadScenario(path.string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("duration_s: 3600\nrates: {ins_hz: 10000}\n").find("36000000 INS samples (duration_s × rates): at most"),
            std::string::npos);
  EXPECT_NE(error("rates: {pod_hz: 1e6}\n").find("must be at most 10000 Hz"), std::string::npos);
  EXPECT_NE(error("seed: 1\nseed: 2\n").find(":2: key 'seed': given twice"), std::string::npos);
  EXPECT_NE(error("noise: {none: \"true\"}\n").find("the quoted string"), std::string::npos);
  EXPECT_NE(error("config:\n  surface: {modle: egm96}\n").find("key 'surface.modle': unknown key"), std::string::npos);
  EXPECT_EQ(error("duration_s: 10\ntargets: [{id: 4, north_m: 100}]\n"), "");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sea_target_geolocation
