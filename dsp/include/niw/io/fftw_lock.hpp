// FFTW's planner is not thread-safe: every plan made or destroyed anywhere in the process
// (the pavement's localizer on [niw/trloc~]'s worker, the equaliser's designs, ...) takes
// this one lock. Executing a plan needs none.
#pragma once

#include <mutex>

namespace niw::io {

std::mutex& fftw_planner_mutex();

}  // namespace niw::io
