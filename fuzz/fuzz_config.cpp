// libFuzzer: the configuration YAML loader. Any text either applies or is refused with
// a ConfigError naming where; an accepted configuration writes back as YAML that reads
// to the same YAML.
#include <cstdint>
#include <string>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/config_yaml.h"

using namespace sea_target_geolocation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Config config;
  try {
    applyConfigText(config, text, "fuzz.yaml");
  } catch (const ConfigError&) {
    return 0;
  }
  const std::string yaml = configToYaml(config);
  Config again;
  try {
    applyConfigText(again, yaml, "round trip");
  } catch (const ConfigError&) {
    __builtin_trap();  // what we wrote must read back
  }
  if (configToYaml(again) != yaml) __builtin_trap();
  return 0;
}
