/**
 * @file maybe.h
 * @brief How the code says that there may be no answer — one convention:
 *
 * - `std::optional<T>` when nothing needs explaining (a number that does not parse, a
 *   point behind the camera, no truth at that time);
 * - `Maybe<T>` when the caller reports why (a message that does not decode): the value,
 *   or a static reason;
 * - a check that only says why something cannot be used returns that reason as
 *   `const char*`, null when it can (validation.h);
 * - results with a status of the contract (Geolocation, PoseGeometry, ImagePose) carry
 *   `status` and `detail`;
 * - readers that refill a caller's buffer return `bool` from `next(T&)`.
 */
#pragma once

#include <optional>
#include <utility>

namespace sea_target_geolocation {

template <typename T>
class Maybe {
 public:
  Maybe(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor): a value is a Maybe
  /// No value, because of @p why (static text: it is kept, not copied).
  static Maybe failed(const char* why) { return Maybe(why); }

  explicit operator bool() const { return value_.has_value(); }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  T&& operator*() && { return std::move(*value_); }
  const T* operator->() const { return &*value_; }
  /// Why there is no value ("" when there is one).
  const char* why() const { return why_; }

 private:
  explicit Maybe(const char* why) : why_(why) {}
  std::optional<T> value_;
  const char* why_ = "";
};

}  // namespace sea_target_geolocation
