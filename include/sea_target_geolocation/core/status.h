/**
 * @file status.h
 * @brief The status of a result (docs/formats.md): every detection ends in exactly one.
 * The table below is the only list of them; the ROS message's constants are tied to it
 * at compile time (bag/conversions.cpp).
 */
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace sea_target_geolocation {

/// Result status of one detection; the values are the message constants'.
enum class Status : std::uint8_t { Ok = 0, NoIntersection = 1, NoPose = 2, InvalidInput = 3 };

constexpr std::size_t kStatusCount = 4;
/// Every status, in the order of its value (the columns of the reports).
constexpr std::array<Status, kStatusCount> kStatuses{Status::Ok, Status::NoIntersection, Status::NoPose,
                                                     Status::InvalidInput};
/// Their names, as results.csv, the reports and the messages' text write them.
constexpr std::array<const char*, kStatusCount> kStatusNames{"OK", "NO_INTERSECTION", "NO_POSE", "INVALID_INPUT"};

/// A status as an index into kStatuses (and any per-status count array).
constexpr std::size_t statusIndex(Status status) { return static_cast<std::size_t>(status); }

/// `OK`, `NO_INTERSECTION`, `NO_POSE`, `INVALID_INPUT`.
constexpr const char* statusName(Status status) {
  return statusIndex(status) < kStatusCount ? kStatusNames[statusIndex(status)] : "INVALID_INPUT";
}

/// The status of a message's status code, or nothing for a code outside the table.
std::optional<Status> statusFromCode(unsigned code);

/// One count per status.
using StatusCounts = std::array<std::uint64_t, kStatusCount>;

/// "OK 12, NO_INTERSECTION 0, NO_POSE 3, INVALID_INPUT 1": the commands' summary line.
std::string statusCountsText(const StatusCounts& counts);

}  // namespace sea_target_geolocation
