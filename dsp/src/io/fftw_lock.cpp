#include "niw/io/fftw_lock.hpp"

namespace niw::io {

std::mutex& fftw_planner_mutex()
{
    static std::mutex m;
    return m;
}

}  // namespace niw::io
