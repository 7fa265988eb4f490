#include "sea_target_geolocation/status.h"

namespace sea_target_geolocation {

const char* statusName(Status status) {
  switch (status) {
    case Status::Ok: return "OK";
    case Status::NoIntersection: return "NO_INTERSECTION";
    case Status::NoPose: return "NO_POSE";
    case Status::InvalidInput: return "INVALID_INPUT";
  }
  return "INVALID_INPUT";
}

}  // namespace sea_target_geolocation
