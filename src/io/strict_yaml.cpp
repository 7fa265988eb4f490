#include "sea_target_geolocation/io/strict_yaml.h"

#include <cmath>
#include <fstream>
#include <set>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <sstream>

namespace sea_target_geolocation::strict_yaml {

std::string Where::str() const {
  std::ostringstream out;
  out << origin;
  if (line >= 0) out << ":" << line + 1;
  if (!key.empty()) out << ": key '" << key << "'";
  return out.str();
}

Where Where::child(const std::string& name, const YAML::Node& at) const {
  return {origin, key.empty() ? name : key + "." + name, at.Mark().line};
}

Where Where::item(std::size_t index, const YAML::Node& at) const {
  return {origin, key + "[" + std::to_string(index) + "]", at.Mark().line};
}

void fail(const Where& where, const std::string& what) { throw ConfigError(where.str() + ": " + what); }

namespace {

/// Counts documents and remembers where each starts (yaml-cpp's LoadAll never ends
/// on some binary inputs: its parser is asked for two documents at most).
struct DocumentCounter : YAML::EventHandler {
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// Whether the text holds anything but blank lines, comments and document markers.
bool hasContent(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.compare(first, 3, "---") == 0 || line.compare(first, 3, "...") == 0) continue;
    return true;
  }
  return false;
}

}  // namespace

YAML::Node loadDocument(const std::string& text, const std::string& origin) {
  YAML::Node root;
  DocumentCounter documents;
  try {
    root = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (documents.starts.size() < 2 && parser.HandleNextDocument(documents)) {
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (documents.starts.size() > 1) {
    throw ConfigError(origin + ":" + std::to_string(documents.starts[1].line + 1) +
                      ": a second YAML document ('---'): a file holds one configuration");
  }
  if (root.IsNull() && hasContent(text)) throw ConfigError(origin + ": no YAML mapping could be read from it");
  return root;
}

YAML::Node loadFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::ostringstream all;
  all << in.rdbuf();
  if (text) *text = all.str();
  return loadDocument(all.str(), path);
}

namespace {
/// A quoted scalar ("5", 'true') is a string to YAML: tag "!" in yaml-cpp.
bool quoted(const YAML::Node& node) { return node.Tag() == "!"; }
}  // namespace

double number(const YAML::Node& node, const Where& where) {
  if (!node.IsScalar()) fail(where, "expected a number");
  if (quoted(node)) fail(where, "expected a number, got the quoted string '" + node.Scalar() + "'");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) fail(where, "must be finite");
  return value;
}

double nonNegative(const YAML::Node& node, const Where& where) {
  const double value = number(node, where);
  if (value < 0.0) fail(where, "must be >= 0");
  return value;
}

double positive(const YAML::Node& node, const Where& where) {
  const double value = number(node, where);
  if (value <= 0.0) fail(where, "must be > 0");
  return value;
}

long long whole(const YAML::Node& node, const Where& where, long long lo, long long hi) {
  const double value = number(node, where);
  if (value != std::floor(value) || value < static_cast<double>(lo) || value > static_cast<double>(hi)) {
    fail(where, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<long long>(value);
}

std::string text(const YAML::Node& node, const Where& where) {
  if (!node.IsScalar()) fail(where, "expected a string");
  return node.Scalar();
}

std::string choice(const YAML::Node& node, const Where& where, std::initializer_list<const char*> choices) {
  const std::string value = text(node, where);
  std::string list;
  for (const char* c : choices) {
    if (value == c) return value;
    list += list.empty() ? "" : "|";
    list += c;
  }
  fail(where, "must be one of " + list + ", got '" + value + "'");
}

bool boolean(const YAML::Node& node, const Where& where) {
  if (!node.IsScalar()) fail(where, "expected true or false");
  const std::string& v = node.Scalar();
  if (!quoted(node)) {
    if (v == "true" || v == "True" || v == "TRUE") return true;
    if (v == "false" || v == "False" || v == "FALSE") return false;
  }
  fail(where, "expected true or false, got " + std::string(quoted(node) ? "the quoted string " : "") + "'" + v + "'");
}

void walk(const YAML::Node& mapping, const Where& where, const Handlers& handlers) {
  if (mapping.IsNull()) return;
  if (!mapping.IsMap()) fail(where, "expected a mapping");
  std::map<std::string, int> seen;  // key → line
  for (const auto& item : mapping) {
    if (!item.first.IsScalar()) fail(where.child("?", item.first), "a key must be a name");
    const std::string key = item.first.Scalar();
    const Where here = where.child(key, item.first);
    const auto [first, fresh] = seen.emplace(key, item.first.Mark().line);
    if (!fresh) fail(here, "given twice (first at line " + std::to_string(first->second + 1) + ")");
    const auto handler = handlers.find(key);
    if (handler == handlers.end()) {
      std::string known;
      for (const auto& entry : handlers) known += (known.empty() ? "" : ", ") + entry.first;
      fail(here, "unknown key (known here: " + known + ")");
    }
    handler->second(item.second, here);
  }
}

}  // namespace sea_target_geolocation::strict_yaml
