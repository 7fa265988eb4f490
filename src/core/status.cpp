#include "sea_target_geolocation/core/status.h"

namespace sea_target_geolocation {

static_assert(kStatuses.size() == kStatusNames.size(), "a name for every status");
static_assert(statusIndex(kStatuses[kStatusCount - 1]) == kStatusCount - 1, "statuses in the order of their values");

std::string statusCountsText(const StatusCounts& counts) {
  std::string out;
  for (Status s : kStatuses) {
    if (!out.empty()) out += ", ";
    out += statusName(s);
    out += ' ';
    out += std::to_string(counts[statusIndex(s)]);
  }
  return out;
}

std::optional<Status> statusFromCode(unsigned code) {
  if (code >= kStatusCount) return std::nullopt;
  return kStatuses[code];
}

}  // namespace sea_target_geolocation
