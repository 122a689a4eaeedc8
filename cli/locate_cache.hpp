// niw locate's calibration cache (docs/cli.md): a library's calibration kept under
// $XDG_CACHE_HOME/niw (default ~/.cache/niw), keyed by a hash of the library's contents
// (footprints.csv and every file it names, byte for byte), the rate it is used at, the
// options that steer the calibration and the calibration code's version.
#pragma once

#include <memory>
#include <string>

#include "niw/pavement/calibrate.hpp"

namespace niw::cli {

// The calibration of `lib` (loaded from library_dir) with `base` and `fixed`: from the
// cache when an entry matches (one line on stderr says so), else calibrated and stored.
// A corrupt or unreadable entry is ignored with a one-line note; a cache that cannot be
// written costs only a note. use_cache false: calibrated, nothing read or written.
pavement::Calibration calibrate_cached(const std::shared_ptr<const pavement::FootprintLibrary>& lib,
                                       const std::string& library_dir, const pavement::LocalizerConfig& base,
                                       const pavement::CalibrationFixed& fixed, bool use_cache);

}  // namespace niw::cli
