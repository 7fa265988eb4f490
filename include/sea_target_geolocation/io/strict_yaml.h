// The strict YAML of our configuration and scenario files (internal to the core): one
// document, every key known, none twice, values of the type asked for — a quoted
// "true" is a string, not a boolean. Every failure is a ConfigError "file:line: key
// 'a.b': what".
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <functional>
#include <initializer_list>
#include <map>
#include <string>

#include "sea_target_geolocation/core/config.h"

namespace sea_target_geolocation::strict_yaml {

/// Where a value comes from, for messages.
struct Where {
  std::string origin;
  std::string key;
  int line = -1;  ///< 0-based, as yaml-cpp counts
  std::string str() const;
  /// The same place one level down: key "a.b" → "a.b.c" or "a.b[2]".
  Where child(const std::string& name, const YAML::Node& at) const;
  Where item(std::size_t index, const YAML::Node& at) const;
};

[[noreturn]] void fail(const Where& where, const std::string& what);

/// The one document of @p text (a second one, after `---`, is an error).
YAML::Node loadDocument(const std::string& text, const std::string& origin);
/// The same from a file (ConfigError when it cannot be read).
YAML::Node loadFile(const std::string& path, std::string* text = nullptr);

double number(const YAML::Node& node, const Where& where);
double nonNegative(const YAML::Node& node, const Where& where);
double positive(const YAML::Node& node, const Where& where);
/// A whole number in [lo, hi] (checked before any conversion to an integer type).
long long whole(const YAML::Node& node, const Where& where, long long lo, long long hi);
std::string text(const YAML::Node& node, const Where& where);
std::string choice(const YAML::Node& node, const Where& where, std::initializer_list<const char*> choices);
/// `true` or `false` (also True/TRUE, False/FALSE), unquoted.
bool boolean(const YAML::Node& node, const Where& where);
template <std::size_t N>
std::array<double, N> numbers(const YAML::Node& node, const Where& where) {
  if (!node.IsSequence() || node.size() != N) fail(where, "expected a list of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = number(node[i], where.item(i, node[i]));
  return out;
}

using Handler = std::function<void(const YAML::Node&, const Where&)>;
using Handlers = std::map<std::string, Handler>;

/**
 * @brief Walks a mapping and calls the handler of each key. An unknown key (naming
 * the known ones), a key given twice, or a node that is not a mapping is an error. A
 * null node (an empty section) changes nothing.
 */
void walk(const YAML::Node& mapping, const Where& where, const Handlers& handlers);

/// The configuration keys of @p root applied on top of @p config (config.cpp).
void applyConfigNode(Config& config, const YAML::Node& root, const std::string& origin);

}  // namespace sea_target_geolocation::strict_yaml
