// Configuration: defaults, layering, and errors that name file, line and key.
#include <gtest/gtest.h>

#include <fstream>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/klv_streams.h"

namespace sea_target_geolocation {
namespace {

std::string errorOf(const std::string& yaml) {
  Config c;
  try {
    applyConfigText(c, yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreTheReferenceHardware) {
  const Config c;
  EXPECT_EQ(c.camera.width_px, 640);
  EXPECT_EQ(c.camera.height_px, 512);
  EXPECT_DOUBLE_EQ(c.camera.principalU(), 320.0);
  EXPECT_DOUBLE_EQ(c.camera.principalV(), 256.0);
  EXPECT_DOUBLE_EQ(c.install.heading_deg, 180.0);
  EXPECT_EQ(c.surface.model, "egm96");  // the sea is the geoid (docs/frames.md)
  EXPECT_EQ(c.ins_geoid, "egm96");
  EXPECT_DOUBLE_EQ(c.sigmas.heading_deg, 0.04);
  EXPECT_DOUBLE_EQ(c.sigmas.surface_m, 0.5);
  EXPECT_DOUBLE_EQ(c.pod.pan, 1.0);
  EXPECT_FALSE(c.filter.enabled);
}

TEST(Config, ShippedDefaultFileEqualsTheBuiltInDefaults) {
  const Config c = loadConfig({std::string(SEAGEO_CONFIG_DIR) + "/default.yaml"});
  const Config d;
  EXPECT_EQ(c.camera.pixel_pitch_mm, d.camera.pixel_pitch_mm);
  EXPECT_EQ(c.install.heading_deg, d.install.heading_deg);
  EXPECT_EQ(c.sigmas.tilt_deg, d.sigmas.tilt_deg);
  EXPECT_EQ(c.sigmas.gimbal_roll_deg, d.sigmas.gimbal_roll_deg);
  EXPECT_EQ(c.pod.roll, d.pod.roll);
  EXPECT_EQ(c.time_matching.max_gap_s, d.time_matching.max_gap_s);
}

TEST(Config, MissingKeysKeepDefaultsAndLaterFilesOverride) {
  Config c;
  applyConfigText(c, "camera: {width: 1280}\nsurface: {model: egm96}\n", "a.yaml");
  applyConfigText(c, "surface: {offset_m: 0.4}\npod: {pan_positive: cw, tilt_positive: down, roll_positive: ccw}\n",
                  "b.yaml");
  EXPECT_EQ(c.camera.width_px, 1280);
  EXPECT_EQ(c.camera.height_px, 512);
  EXPECT_DOUBLE_EQ(c.camera.principalU(), 640.0);  // follows the width when not given
  EXPECT_EQ(c.surface.model, "egm96");              // kept from a.yaml
  EXPECT_DOUBLE_EQ(c.surface.offset_m, 0.4);
  EXPECT_DOUBLE_EQ(c.pod.pan, -1.0);
  EXPECT_DOUBLE_EQ(c.pod.tilt, -1.0);
  EXPECT_DOUBLE_EQ(c.pod.roll, -1.0);
  const Config defaults;
  EXPECT_DOUBLE_EQ(defaults.pod.roll, 1.0);  // cw: MISB ST 0601's sense
}

TEST(Config, CalibrationOutputApplies) {
  Config c;
  applyConfigText(c,
                  "install:\n  heading_deg: 173.1\n  pitch_deg: -0.97\n  roll_deg: -0.42\n"
                  "  sigma_deg: [0.01, 0.02, 0.03]\n"
                  "calibration:\n  points: 12\n  rms_deg: 0.004\n  warnings: []\n",
                  "install.yaml");
  EXPECT_DOUBLE_EQ(c.install.heading_deg, 173.1);
  EXPECT_DOUBLE_EQ(c.installSigmaDeg()[2], 0.03);
}

TEST(Config, UnknownKeyIsAnErrorNamingItAndItsLine) {
  const std::string e = errorOf("camera:\n  width: 640\n  widht: 640\n");
  EXPECT_NE(e.find("test.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("camera.widht"), std::string::npos) << e;
  EXPECT_NE(errorOf("cameras: {}\n").find("'cameras'"), std::string::npos);
  EXPECT_NE(errorOf("sigmas: {heading: 0.1}\n").find("sigmas.heading"), std::string::npos);
}

TEST(Config, BadValuesAreErrorsNamingTheKey) {
  EXPECT_NE(errorOf("camera: {width: abc}\n").find("camera.width"), std::string::npos);
  EXPECT_NE(errorOf("camera: {pixel_pitch_mm: [0.015]}\n").find("list of 2"), std::string::npos);
  EXPECT_NE(errorOf("camera: {pixel_pitch_mm: [0, 0.015]}\n").find("(0, 0.1]"), std::string::npos);
  EXPECT_NE(errorOf("pod: {pan_positive: left}\n").find("ccw|cw"), std::string::npos);
  EXPECT_NE(errorOf("ins: {height_reference: geoid}\n").find("ellipsoid|msl"), std::string::npos);
  EXPECT_NE(errorOf("sigmas: {pixel_px: -1}\n").find(">= 0"), std::string::npos);
  EXPECT_NE(errorOf("install: {heading_deg: .nan}\n").find("finite"), std::string::npos);
  EXPECT_NE(errorOf("filter: {enabled: maybe}\n").find("true or false"), std::string::npos);
  EXPECT_NE(errorOf("time_matching: {max_gap_s: 0}\n").find("> 0"), std::string::npos);
  EXPECT_NE(errorOf("filter: {model: kalman}\n").find("random_walk|constant_rate"), std::string::npos);
  EXPECT_NE(errorOf("filter: {window: 1}\n").find("filter.window"), std::string::npos);
  EXPECT_NE(errorOf("filter: {window: 2.5}\n").find("whole number"), std::string::npos);
  EXPECT_NE(errorOf("filter: {gain: 2}\n").find("filter.gain"), std::string::npos);
  EXPECT_NE(errorOf("- a\n- b\n").find("mapping"), std::string::npos);
  EXPECT_NE(errorOf("camera: [1, 2]\n").find("camera"), std::string::npos);
}

// Found by fuzz_config: a width past INT_MAX was converted to int (undefined
// behaviour). Image sizes are whole numbers in [1, 100000].
// What yaml-cpp accepts silently is an error here, naming file and line.
TEST(Config, DuplicatesSecondDocumentsAndQuotedScalarsAreErrors) {
  EXPECT_EQ(errorOf("surface:\n  model: egm96\n  model: ellipsoid\n"),
            "test.yaml:3: key 'surface.model': given twice (first at line 2)");
  EXPECT_EQ(errorOf("surface:\n  offset_m: 1\ncamera:\n  width: 640\nsurface:\n  model: egm96\n"),
            "test.yaml:5: key 'surface': given twice (first at line 1)");
  EXPECT_NE(errorOf("surface:\n  model: egm96\n---\nsurface:\n  model: ellipsoid\n").find("a second YAML document"),
            std::string::npos);
  EXPECT_EQ(errorOf("filter:\n  enabled: \"true\"\n"),
            "test.yaml:2: key 'filter.enabled': expected true or false, got the quoted string 'true'");
  EXPECT_NE(errorOf("filter:\n  enabled: yes\n").find("expected true or false, got 'yes'"), std::string::npos);
  EXPECT_NE(errorOf("camera:\n  width: '640'\n").find("got the quoted string '640'"), std::string::npos);
  EXPECT_EQ(errorOf("filter:\n  enabled: True\n"), "");
}

TEST(Config, MslHeightsHaveAGeoidWhateverTheSurface) {
  EXPECT_EQ(errorOf("ins:\n  height_reference: msl\n  geoid: egm96\n"), "");
  EXPECT_NE(errorOf("ins:\n  geoid: ellipsoid\n").find("an MSL height needs a geoid"), std::string::npos);
  Config c;
  applyConfigText(c, "ins: {height_reference: msl, geoid: egm96}\nsurface: {model: ellipsoid}\n", "t.yaml");
  Config again;
  applyConfigText(again, configToYaml(c), "round trip");
  EXPECT_EQ(again.ins_geoid, "egm96");
  EXPECT_EQ(again.surface.model, "ellipsoid");
}

// fuzz_config found a carriage return kept inside a plain scalar ("egm96     \r"):
// a dataset name is refused unless it could be a file name, so what is accepted
// writes back and reads the same.
TEST(Config, AGeoidNameWithControlCharactersIsRefused) {
  Config c;
  EXPECT_THROW(applyConfigText(c, "surface:\n  model: egm96     \r    # comment\n", "cr.yaml"), ConfigError);
  EXPECT_THROW(applyConfigText(c, "ins: {geoid: \"egm 96\"}\n", "space.yaml"), ConfigError);
  applyConfigText(c, "surface: {model: egm2008-1}\n", "ok.yaml");
  EXPECT_EQ(c.surface.model, "egm2008-1");
}

TEST(Config, ImageSizeIsAWholeNumberInRange) {
  EXPECT_NE(errorOf("camera: {width: 64444444444444444444444444444444}\n").find("whole number in [1, 100000]"),
            std::string::npos);
  EXPECT_NE(errorOf("camera: {height: 512.5}\n").find("camera.height"), std::string::npos);
  EXPECT_NE(errorOf("camera: {height: 0}\n").find("whole number"), std::string::npos);
  Config c;
  applyConfigText(c, "camera: {width: 1280, height: 1024}\n", "ok");
  EXPECT_EQ(c.camera.width_px, 1280);
  EXPECT_EQ(c.camera.height_px, 1024);
}

TEST(Config, InvalidYamlNamesTheLine) {
  const std::string e = errorOf("camera:\n  width: 640\n  height: [1, 2\n");
  EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
}

TEST(Config, FailingFileLeavesConfigUntouched) {
  Config c;
  EXPECT_THROW(applyConfigText(c, "camera: {width: 100}\nbogus: 1\n", "x.yaml"), ConfigError);
  EXPECT_EQ(c.camera.width_px, 640);
}

TEST(Config, EmptyFileAndMissingFileAreErrors) {
  // A file given is meant to say something: an empty one (a failed export, the wrong
  // file) must not pass for "all defaults".
  EXPECT_NE(errorOf("").find("test.yaml: the configuration is empty"), std::string::npos);
  EXPECT_NE(errorOf("# only a comment\n\n").find("test.yaml: the configuration is empty"), std::string::npos);
  EXPECT_THROW(loadConfig({"/nonexistent/seageo.yaml"}), ConfigError);
}

TEST(Config, ValuesNoCameraCanHaveAreRefusedNamingTheKey) {
  // µm written as mm: 15 "mm" pixels.
  EXPECT_NE(errorOf("camera: {pixel_pitch_mm: [15, 15]}\n").find("key 'camera.pixel_pitch_mm'"), std::string::npos);
  EXPECT_EQ(errorOf("camera: {pixel_pitch_mm: [0.1, 0.0024]}\n"), "");
  // A principal point from a full-resolution calibration on a binned stream: refused on
  // the final configuration, naming the file and line of each key involved.
  const std::string dir = ::testing::TempDir();
  const std::string full = dir + "/full_resolution.yaml", binned = dir + "/binned.yaml";
  std::ofstream(full) << "camera:\n  principal_point_px: [1279.5, 1023.5]\n";
  std::ofstream(binned) << "camera: {width: 1280, height: 1024}\n";
  EXPECT_NO_THROW(loadConfig({full, binned}));  // set in either order, checked on the result
  EXPECT_NO_THROW(loadConfig({binned, full}));
  try {
    loadConfig({full});
    ADD_FAILURE() << "a principal point outside the 640x512 image was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(full + ":2: key 'camera.principal_point_px': (1279.5, 1023.5) px is outside the 640x512 image"),
              std::string::npos) << what;
  }
}

// The overlay of calibrate --from-flight: only the determined terms are keys; the
// information block is accepted and read as nothing; on a KLV flight the terms are
// klv.* keys, which --klv applies on top of the standard's conventions.
TEST(Config, AFlightCalibrationOverlayAppliesItsDeterminedTermsOnly) {
  FlightCalibration c;
  c.value = {-0.031, -0.009, 180.3, 0.1, -0.1};
  c.start = {0, 0, 180, 0, 0};
  c.sigma = {0.0005, 0.00004, 0.001, 0.003, 0.0005};
  c.determined = {false, true, true, true, true};
  c.why_not[kTermInsOffset] = "time_matching.ins_offset_s: 1σ 13 ms";
  Config base;
  base.time_matching.ins_offset_s = 0.002;
  Config applied = base;
  applyConfigText(applied, flightCalibrationYaml(c, false), "overlay.yaml");
  EXPECT_EQ(applied.time_matching.ins_offset_s, 0.002);  // not determined: as it was
  EXPECT_DOUBLE_EQ(applied.time_matching.pod_offset_s, -0.009);
  EXPECT_DOUBLE_EQ(applied.install.heading_deg, 180.3);
  ASSERT_TRUE(applied.install.sigma_deg.has_value());
  EXPECT_DOUBLE_EQ((*applied.install.sigma_deg)[1], 0.003);
  EXPECT_EQ(applied.klv.heading_deg, 0.0);
  // KLV: the terms go under klv:, and --klv's conventions take them.
  Config klv = base;
  applyConfigText(klv, flightCalibrationYaml(c, true), "overlay.yaml");
  EXPECT_EQ(klv.install.heading_deg, base.install.heading_deg);
  EXPECT_DOUBLE_EQ(klv.klv.heading_deg, 180.3);
  applyKlvConventions(klv);
  EXPECT_DOUBLE_EQ(klv.install.heading_deg, 180.3);
  EXPECT_DOUBLE_EQ(klv.time_matching.pod_offset_s, -0.009);
  EXPECT_EQ(klv.time_matching.ins_offset_s, 0.0);
  // The information block must be a mapping.
  EXPECT_NE(errorOf("flight_calibration: 3\n").find("flight_calibration"), std::string::npos);
}

}  // namespace
}  // namespace sea_target_geolocation
