/**
 * @file validation.h
 * @brief The ranges every INS and pod value must be in to be used (docs/reliability.md): one rule for
 * `locate`, every reader, the live side and the time matching.
 */
#pragma once

#include "sea_target_geolocation/core/pose.h"

namespace sea_target_geolocation {

/// Why an INS pose or pod state is outside the ranges locate() accepts (static text),
/// or null when it is valid. The live bridge checks every message with these.
const char* invalidIns(const InsPose& ins);
const char* invalidPod(const PodAngles& pod);

/// Why a sample cannot be used (static text), or null: a stamp that is not a number,
/// or a pose or pod state outside the ranges locate() accepts. The one rule that every
/// reader, the live side and the matchers apply.
const char* sampleProblem(const InsSample& sample);
const char* sampleProblem(const PodSample& sample);

}  // namespace sea_target_geolocation
