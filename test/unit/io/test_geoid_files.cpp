// Geoid grid files: EGM96 through our GTX reader equals PROJ's interpolation
// everywhere, is read once per process, and an unknown dataset is named.
#include <gtest/gtest.h>
#include <proj.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

TEST(Geoid, Egm96AtDalian) {
  const auto geoid = makeGeoidModel("egm96");
  // docs/frames.md: N ≈ +9.04 m at Dalian. The 15′ grid interpolated bilinearly is good to a
  // few centimetres here; 2 cm is the check.
  EXPECT_NEAR(geoid->undulation(38.8786, 121.6032), 9.04, 0.02);
}

// A grid is read once per process: asked for again after every user let go of it,
// the same model comes back (simulate asks once per KLV packet; reading the 4 MB grid
// each time made an hour's flight take minutes).
TEST(Geoid, LoadedOncePerProcess) {
  const std::weak_ptr<const GeoidModel> first = makeGeoidModel("egm96");
  ASSERT_FALSE(first.expired());  // kept with no user left
  EXPECT_EQ(makeGeoidModel("egm96"), first.lock());
  const GeoidModel* egm96 = first.lock().get();
  EXPECT_NE(makeGeoidModel("ellipsoid").get(), egm96);
  EXPECT_EQ(makeGeoidModel("ellipsoid").get(), makeGeoidModel("ellipsoid").get());
}

TEST(Geoid, Egm96KnownExtremes) {
  // Published EGM96 features: the Indian Ocean low (≈ −106 m near 5 N 78 E) and the
  // New Guinea high (≈ +85 m near 5 S 145 E). Loose bounds: they prove the grid is
  // read with the right sign and orientation, not its exact values.
  const auto geoid = makeGeoidModel("egm96");
  EXPECT_LT(geoid->undulation(5.0, 78.0), -95.0);
  EXPECT_GT(geoid->undulation(-5.0, 145.0), 70.0);
  // Longitudes east of 180 and negative ones agree.
  EXPECT_NEAR(geoid->undulation(38.0, -70.0), geoid->undulation(38.0, 290.0), 1e-9);
}

/// PROJ's own interpolation of the same grid: vgridshift with z = 0 gives N.
class ProjEgm96 {
 public:
  ProjEgm96() : context_(proj_context_create()) {
    transform_ = proj_create(context_, "+proj=vgridshift +grids=egm96_15.gtx +multiplier=1");
  }
  ~ProjEgm96() {
    proj_destroy(transform_);
    proj_context_destroy(context_);
  }
  bool ok() const { return transform_ != nullptr; }
  double operator()(double lat, double lon) const {
    return proj_trans(transform_, PJ_FWD, proj_coord(proj_torad(lon), proj_torad(lat), 0.0, 0.0)).xyz.z;
  }

 private:
  PJ_CONTEXT* context_;
  PJ* transform_ = nullptr;
};

TEST(Geoid, Egm96GridReaderEqualsProjEverywhere) {
  const ProjEgm96 proj;
  ASSERT_TRUE(proj.ok());
  const auto geoid = makeGeoidModel("egm96");
  // 1 µm: both interpolate the same float32 values bilinearly in double precision; a
  // wrong row, column, orientation or wrap is metres off.
  constexpr double kTolerance_m = 1e-6;
  std::mt19937_64 rng(96);
  std::uniform_real_distribution<double> lat(-90.0, 90.0), lon(-180.0, 180.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double la = lat(rng), lo = lon(rng);
    worst = std::max(worst, std::abs(geoid->undulation(la, lo) - proj(la, lo)));
  }
  EXPECT_LT(worst, kTolerance_m);
  // Grid nodes, cell middles, the poles, the antimeridian and the grid's last column
  // (179.75°, where it wraps to −180°).
  for (double la : {-90.0, -89.875, -45.0, -0.125, 0.0, 38.8786, 89.875, 90.0}) {
    for (double lo : {-180.0, -179.875, -0.25, 0.0, 121.6032, 179.75, 179.875, 179.999999, 180.0}) {
      EXPECT_NEAR(geoid->undulation(la, lo), proj(la, lo), kTolerance_m) << la << " " << lo;
    }
  }
  EXPECT_TRUE(std::isnan(geoid->undulation(90.5, 0.0)));
  EXPECT_TRUE(std::isnan(geoid->undulation(std::nan(""), 0.0)));
  EXPECT_TRUE(std::isnan(geoid->undulation(0.0, std::nan(""))));
  // Loaded once: a second model shares the first's grid.
  EXPECT_EQ(makeGeoidModel("egm96").get(), geoid.get());
}

struct SearchEnvironment {
  const char *xdg, *home, *data, *lib;
};

void setOrUnset(const char* name, const char* value) {
  if (value) {
    setenv(name, value, 1);
  } else {
    unsetenv(name);
  }
}

/// proj_info().searchpath and ours, both in a child process with @p e as its
/// environment (PROJ reads the variables once per process), as "PROJ's\nours".
std::string searchPathsUnder(const SearchEnvironment& e) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    setOrUnset("XDG_DATA_HOME", e.xdg);
    setOrUnset("HOME", e.home);
    setOrUnset("PROJ_DATA", e.data);
    setOrUnset("PROJ_LIB", e.lib);
    std::string out = proj_info().searchpath;
    out += "\n";
    std::string ours;
    for (const std::string& dir : projSearchPaths()) ours += (ours.empty() ? "" : ":") + dir;
    out += ours;
    const ssize_t written = write(fds[1], out.data(), out.size());
    _exit(written == static_cast<ssize_t>(out.size()) ? 0 : 1);
  }
  close(fds[1]);
  std::string text;
  char buffer[512];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? text : "child failed";
}

// Our search path for the grid equals PROJ's own, under each way a user can set it.
TEST(Geoid, SearchPathIsProjs) {
  const std::string home = testing::TempDir();  // a home that can be written
  const std::vector<SearchEnvironment> cases = {{nullptr, home.c_str(), nullptr, nullptr},
                                                {nullptr, "/no/such/home", nullptr, nullptr},
                                                {"/xdg", "/home/crew", nullptr, nullptr},
                                                {nullptr, "/home/crew", "/grids", nullptr},
                                                {nullptr, "/home/crew", nullptr, "/old/grids"},
                                                {nullptr, home.c_str(), "/a:/b", "/ignored"}};
  for (const SearchEnvironment& e : cases) {
    const std::string both = searchPathsUnder(e);
    const std::size_t newline = both.find('\n');
    ASSERT_NE(newline, std::string::npos) << both;
    EXPECT_EQ(both.substr(newline + 1), both.substr(0, newline))
        << "XDG_DATA_HOME=" << (e.xdg ? e.xdg : "") << " PROJ_DATA=" << (e.data ? e.data : "")
        << " PROJ_LIB=" << (e.lib ? e.lib : "");
  }
}

TEST(Geoid, UnknownDatasetIsAConfigErrorNamingIt) {
  try {
    makeGeoidModel("egm2008-1-not-installed");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("egm2008-1-not-installed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("surface.model"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sea_target_geolocation
