/**
 * @file geoid_files.h
 * @brief The geoid grids the configuration names, read from their files (docs/formats.md,
 * "Surface"): geometry's surfaces take them as given values.
 */
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/surface.h"

namespace sea_target_geolocation {

/**
 * @brief The geoid of a model name (`surface.model`, `ins.geoid`):
 *  - `ellipsoid`: N = 0;
 *  - `egm96`: Debian proj-data's 15′ grid `egm96_15.gtx`, found in PROJ's search
 *    path, read once per process (a GridGeoid: bilinear, as PROJ's `+proj=vgridshift`);
 *  - anything else: a GeographicLib geoid dataset of that name (e.g. `egm2008-1`),
 *    cubic interpolation, from GeographicLib's geoid directory.
 * Throws ConfigError when the dataset is not installed. Every model is loaded once per
 * process and safe to share between threads.
 */
std::shared_ptr<const GeoidModel> makeGeoidModel(const std::string& model);

/**
 * @brief The directories searched for `egm96_15.gtx`, in order: the ones PROJ itself
 * searches (`proj_info().searchpath`; test_geoid_files checks the two agree), found
 * without loading PROJ, whose start-up costs more than a five-minute flight's CSV parse.
 */
std::vector<std::string> projSearchPaths();

/// The grids @p config names: its surface's and, for MSL INS heights, ins.geoid's.
GeoidGrids loadGeoidGrids(const Config& config);

}  // namespace sea_target_geolocation
