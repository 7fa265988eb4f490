#include "sea_target_geolocation/core/text.h"

#include <mutex>
#include <unordered_set>

namespace sea_target_geolocation {

const char* internText(std::string_view text) {
  static std::mutex mutex;
  static std::unordered_set<std::string> pool;  // nodes never move: c_str() stays valid
  const std::lock_guard<std::mutex> lock(mutex);
  return pool.emplace(text).first->c_str();
}

namespace {
bool printable(unsigned char c) { return c >= 0x20 && c < 0x7F && c != '"'; }

/// Length of the well-formed UTF-8 sequence of a non-ASCII character at @p p (0 if
/// it is not one: a stray continuation byte, an overlong form, a surrogate).
std::size_t utf8Length(std::string_view s, std::size_t p) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[p + k]); };
  const unsigned char c = b(0);
  std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (n == 0 || p + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
  }
  if ((c == 0xE0 && b(1) < 0xA0) || (c == 0xED && b(1) > 0x9F) || (c == 0xF0 && b(1) < 0x90) ||
      (c == 0xF4 && b(1) > 0x8F)) {
    return 0;
  }
  return n;
}
}  // namespace

std::string_view printableField(std::string_view field, std::size_t max_length) {
  if (field.size() > max_length) return {};
  for (std::size_t i = 0; i < field.size();) {
    const auto c = static_cast<unsigned char>(field[i]);
    if (printable(c)) {
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? utf8Length(field, i) : 0) {
      i += n;
    } else {
      return {};
    }
  }
  return field;
}

std::string quotedForMessage(std::string_view text, std::size_t max_length) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i == max_length) {
      out += "…";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (printable(c) || c == '"') {
      out.push_back(static_cast<char>(c));
    } else {
      out += "\\x";
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  return out + "'";
}

std::string xmlEscaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace sea_target_geolocation
