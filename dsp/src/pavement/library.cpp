// The footprint library: reading, validation, tap windows and spectra
// (niw/pavement/library.hpp; the taps themselves in tap.cpp).
#include "niw/pavement/library.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "fft.hpp"
#include "tap.hpp"
#include "niw/io/text.hpp"
#include "niw/pavement/wav.hpp"
#include "niw/util/resample.hpp"

namespace niw::pavement {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

std::string corner_name(int row, int col) { return row < 0 && col < 0 ? std::string("no corner") :  "corner (row " + std::to_string(row) + ", col " + std::to_string(col) + ")"; }

// What each footprint keeps around its tap for recut(): the longest pre-trigger and
// window the calibration tries.
constexpr double kKeepBeforeS = 0.064;
constexpr double kKeepAfterS = 0.6;

std::string rate_text(double hz)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g Hz", hz);
    return buf;
}

}  // namespace

std::shared_ptr<const FootprintLibrary> FootprintLibrary::load(const std::string& dir, const LibraryConfig& c, double rate_hz)
{
    if (rate_hz < 0.0 || !std::isfinite(rate_hz)) fail(dir + ": the rate to resample to must be > 0 (0: as recorded)");
    const std::string csv = dir + "/footprints.csv";
    std::string text, error;
    if (!io::read_file(csv, text, error)) fail(csv + ": " + error);
    io::LineReader lines(text);
    std::string_view line;
    std::string_view f[6];
    bool header = false;
    struct Row {
        std::string path;
        int row, col, line;
        double x, y;
    };
    std::vector<Row> rows;
    bool scattered = false;
    while (lines.next(line)) {
        if (io::trim(line).empty()) continue;
        const std::string at = csv + " line " + std::to_string(lines.number());
        const std::size_t n = io::split(line, ',', f);
        if (!header) {
            if (n == 3 && f[0] == "file" && f[1] == "x" && f[2] == "y") scattered = true;
            else if (!(n == 5 && f[0] == "file" && f[1] == "row" && f[2] == "col" && f[3] == "x" && f[4] == "y"))
                fail(at + ": the header must be file,row,col,x,y (a grid) or file,x,y (scattered points), not '" + io::printable(line) + "'");
            header = true;
            continue;
        }
        const std::size_t want = scattered ? 3 : 5;
        if (n != want)
            fail(at + ": " + std::to_string(n) + " fields, expected " + std::to_string(want) + (scattered ? " (file,x,y)" : " (file,row,col,x,y)"));
        Row r;
        long v = 0;
        if (f[0].empty()) fail(at + ": no file name");
        r.row = r.col = -1;
        if (!scattered) {
            if (!io::parse_long(f[1], v) || v < 0 || v > 10000) fail(at + ": row '" + io::printable(f[1]) + "' is not a whole number 0 to 10000");
            r.row = static_cast<int>(v);
            if (!io::parse_long(f[2], v) || v < 0 || v > 10000) fail(at + ": col '" + io::printable(f[2]) + "' is not a whole number 0 to 10000");
            r.col = static_cast<int>(v);
        }
        const std::string_view fx = f[want - 2], fy = f[want - 1];
        if (!io::parse_double(fx, r.x) || !std::isfinite(r.x)) fail(at + ": x '" + io::printable(fx) + "' is not a finite number");
        if (!io::parse_double(fy, r.y) || !std::isfinite(r.y)) fail(at + ": y '" + io::printable(fy) + "' is not a finite number");
        const std::string name(f[0]);
        r.path = !name.empty() && name[0] == '/' ? name : dir + "/" + name;
        r.line = lines.number();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(r.path, ec))
            fail(r.path + ": " + (std::filesystem::exists(r.path, ec) ? "not a regular file" : "no such file") + " (named in " + at + ")");
        rows.push_back(std::move(r));
    }
    if (!header) fail(csv + ": empty (the header file,row,col,x,y or file,x,y and one row per footprint)");
    if (rows.empty()) fail(csv + ": no footprints");
    // Headers first, so that a mismatch is reported before any long read.
    double rate = 0.0;
    int channels = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        long long frames = 0;
        const Audio a = read_audio_info(rows[i].path, frames);
        if (i == 0) {
            rate = a.rate_hz;
            channels = a.channels;
        } else if (a.rate_hz != rate) {
            fail(rows[i].path + ": " + rate_text(a.rate_hz) + ", but " + rows[0].path + " has " + rate_text(rate) +
                 " (every footprint needs the same rate)");
        } else if (a.channels != channels) {
            fail(rows[i].path + ": " + std::to_string(a.channels) + " channels, but " + rows[0].path + " has " +
                 std::to_string(channels) + " (every footprint needs the same channels)");
        }
    }
    std::vector<FootprintRecording> taps;
    for (const Row& r : rows) {
        Audio a = read_audio(r.path);
        FootprintRecording t;
        t.file = r.path;
        t.row = r.row;
        t.col = r.col;
        t.x_m = r.x;
        t.y_m = r.y;
        t.samples = rate_hz > 0.0 && rate_hz != rate ? util::resample(a.samples, channels, rate, rate_hz) : std::move(a.samples);
        taps.push_back(std::move(t));
    }
    return make(rate_hz > 0.0 ? rate_hz : rate, rate, channels, taps, c, csv);
}

std::shared_ptr<const FootprintLibrary> FootprintLibrary::from_recordings(double rate_hz, int channels,
                                                                          std::vector<FootprintRecording> taps,
                                                                          const LibraryConfig& c, const std::string& where)
{
    return make(rate_hz, rate_hz, channels, taps, c, where);
}

std::shared_ptr<const FootprintLibrary> FootprintLibrary::make(double rate_hz, double recorded_hz, int channels,
                                                               std::vector<FootprintRecording>& taps, const LibraryConfig& c,
                                                               const std::string& where)
{
    std::shared_ptr<FootprintLibrary> lib(new FootprintLibrary());
    lib->rate_ = rate_hz;
    lib->recorded_rate_ = recorded_hz;
    lib->channels_ = channels;
    lib->cfg_ = c;
    lib->build(taps, where);
    return lib;
}

void FootprintLibrary::build(std::vector<FootprintRecording>& taps, const std::string& where)
{
    if (!(rate_ > 0.0) || !std::isfinite(rate_)) fail(where + ": the sample rate must be > 0");
    if (channels_ < 1 || channels_ > 1024) fail(where + ": 1 to 1024 channels, not " + std::to_string(channels_));
    if (const char* why = validate(cfg_.detector, rate_)) fail(where + ": " + why);
    if (!(cfg_.max_lag_s >= 0.0) || !std::isfinite(cfg_.max_lag_s)) fail(where + ": the maximum lag must be >= 0 s");
    if (static_cast<std::size_t>(std::llround(cfg_.max_lag_s * rate_)) >= static_cast<std::size_t>(cfg_.detector.window))
        fail(where + ": the maximum lag must be shorter than the window");
    if (taps.empty()) fail(where + ": no footprints");
    group(taps, where);

    // Each tap found and cleaned; a segment around it kept for recut().
    const std::size_t keep_before = std::max<std::size_t>(static_cast<std::size_t>(cfg_.detector.pre_trigger),
                                                          static_cast<std::size_t>(std::ceil(kKeepBeforeS * rate_)));
    const std::size_t keep_after = std::max<std::size_t>(static_cast<std::size_t>(cfg_.detector.window),
                                                         static_cast<std::size_t>(std::ceil(kKeepAfterS * rate_)));
    for (std::size_t i = 0; i < taps.size(); ++i) {
        detail::PreparedTap t = detail::prepare_tap(taps[i], channels_, rate_, cfg_.detector, keep_before, keep_after);
        prints_[i].onset = t.file_onset;
        clipped_ += t.clipped;
        segments_.push_back({std::move(t.segment), t.onset});
        std::vector<float>().swap(taps[i].samples);  // the file's samples are no longer needed
    }
    cut();
}

void FootprintLibrary::group(const std::vector<FootprintRecording>& taps, const std::string& where)
{
    // Grid or scattered: row and col -1 in every row, or in none.
    scattered_ = taps[0].row < 0 && taps[0].col < 0;
    for (const FootprintRecording& t : taps) {
        if (scattered_ != (t.row < 0 && t.col < 0) || (!scattered_ && (t.row < 0 || t.col < 0)))
            fail(t.file + ": " + corner_name(t.row, t.col) + ": every footprint needs a corner, or none does (a scattered library)");
        rows_ = std::max(rows_, t.row + 1);
        cols_ = std::max(cols_, t.col + 1);
    }
    takes_.clear();
    prints_.clear();
    if (scattered_) {
        rows_ = cols_ = 0;
        // Points: rows within 1 cm of each other are takes of one point.
        for (std::size_t i = 0; i < taps.size(); ++i) {
            std::size_t p = 0;
            while (p < takes_.size() && std::hypot(taps[static_cast<std::size_t>(takes_[p][0])].x_m - taps[i].x_m,
                                                   taps[static_cast<std::size_t>(takes_[p][0])].y_m - taps[i].y_m) > 0.01)
                ++p;
            if (p == takes_.size()) takes_.emplace_back();
            takes_[p].push_back(static_cast<int>(i));
        }
        if (takes_.size() < 2) fail(where + ": a scattered library needs at least 2 points");
    } else {
        if (rows_ < 2 || cols_ < 2)
            fail(where + ": the corners span rows 0.." + std::to_string(rows_ - 1) + " and cols 0.." + std::to_string(cols_ - 1) +
                 "; a tile needs corners 0..1 x 0..1");
        takes_.assign(static_cast<std::size_t>(rows_ * cols_), {});
        for (std::size_t i = 0; i < taps.size(); ++i) {
            const FootprintRecording& t = taps[i];
            std::vector<int>& k = takes_[static_cast<std::size_t>(corner_index(t.row, t.col))];
            if (!k.empty()) {
                const FootprintRecording& first = taps[static_cast<std::size_t>(k[0])];
                if (std::hypot(first.x_m - t.x_m, first.y_m - t.y_m) > 0.05) {
                    char buf[160];
                    std::snprintf(buf, sizeof buf, ": %s at (%g, %g) m, but %s put it at (%g, %g) m", corner_name(t.row, t.col).c_str(),
                                  t.x_m, t.y_m, first.file.c_str(), first.x_m, first.y_m);
                    fail(t.file + buf);
                }
            }
            k.push_back(static_cast<int>(i));
        }
        for (int r = 0; r < rows_; ++r)
            for (int c = 0; c < cols_; ++c)
                if (takes_[static_cast<std::size_t>(corner_index(r, c))].empty())
                    fail(where + ": no footprint for " + corner_name(r, c) + ": the grid 0.." + std::to_string(rows_ - 1) + " x 0.." +
                         std::to_string(cols_ - 1) + " needs every corner");
    }
    prints_.resize(taps.size());
    for (std::size_t i = 0; i < taps.size(); ++i) {
        Footprint& p = prints_[i];
        p.file = taps[i].file;
        p.row = taps[i].row;
        p.col = taps[i].col;
        p.x_m = taps[i].x_m;
        p.y_m = taps[i].y_m;
    }
    for (std::size_t q = 0; q < takes_.size(); ++q)
        for (int i : takes_[q]) prints_[static_cast<std::size_t>(i)].point = static_cast<int>(q);
}

void FootprintLibrary::cut()
{
    max_lag_n_ = static_cast<std::size_t>(std::llround(cfg_.max_lag_s * rate_));
    const std::size_t win = static_cast<std::size_t>(cfg_.detector.window), pre = static_cast<std::size_t>(cfg_.detector.pre_trigger);
    const std::size_t ch = static_cast<std::size_t>(channels_), n = prints_.size();
    // Each tap's window, the onset at the pre-trigger, as the step detector cuts a step's
    // (zeros where the segment ends).
    windows_.assign(n * ch * win, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        const Segment& g = segments_[i];
        const std::size_t frames = g.samples.size() / ch;
        for (std::size_t k = 0; k < win; ++k) {
            if (k + g.onset < pre) continue;
            const std::size_t f = k + g.onset - pre;
            if (f >= frames) break;
            for (std::size_t c = 0; c < ch; ++c) windows_[(i * ch + c) * win + k] = g.samples[f * ch + c];
        }
        // Zero mean, as the localizer makes each step's window (LocalizerConfig::remove_dc).
        for (std::size_t c = 0; c < ch; ++c) {
            float* w = &windows_[(i * ch + c) * win];
            double mean = 0.0;
            for (std::size_t k = 0; k < win; ++k) mean += w[k];
            mean /= static_cast<double>(win);
            for (std::size_t k = 0; k < win; ++k) w[k] = static_cast<float>(w[k] - mean);
        }
    }
    // Spectra of the zero-padded windows: long enough for lags up to +-max_lag without
    // wrapping round (circular correlation of two windows of N equals the linear one for
    // |lag| <= L when the length is at least N + L).
    fft_n_ = fft::good_size(win + max_lag_n_);
    const std::size_t bins = fft_n_ / 2 + 1;
    fft::Forward f(fft_n_);
    spectra_.assign(n * ch * bins, {});
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < ch; ++c) {
            const float* w = &windows_[(i * ch + c) * win];
            std::copy(w, w + win, f.in());
            std::fill(f.in() + win, f.in() + fft_n_, 0.0);
            f.run();
            std::copy(f.out(), f.out() + bins, spectra_.begin() + static_cast<std::ptrdiff_t>((i * ch + c) * bins));
        }
}

std::shared_ptr<const FootprintLibrary> FootprintLibrary::recut(const LibraryConfig& c) const
{
    if (const char* why = validate(c.detector, rate_)) fail(std::string("footprints: ") + why);
    if (!(c.max_lag_s >= 0.0) || static_cast<std::size_t>(std::llround(c.max_lag_s * rate_)) >= static_cast<std::size_t>(c.detector.window))
        fail("footprints: the maximum lag must be 0 to shorter than the window");
    std::shared_ptr<FootprintLibrary> lib(new FootprintLibrary(*this));
    lib->cfg_ = c;
    lib->cut();
    return lib;
}

std::span<const std::complex<double>> FootprintLibrary::spectrum(int footprint, int channel) const
{
    const std::size_t bins = fft_n_ / 2 + 1;
    return {spectra_.data() + (static_cast<std::size_t>(footprint) * static_cast<std::size_t>(channels_) + static_cast<std::size_t>(channel)) * bins, bins};
}

std::span<const float> FootprintLibrary::window_samples(int footprint, int channel) const
{
    const std::size_t win = static_cast<std::size_t>(cfg_.detector.window);
    return {windows_.data() + (static_cast<std::size_t>(footprint) * static_cast<std::size_t>(channels_) + static_cast<std::size_t>(channel)) * win, win};
}

}  // namespace niw::pavement
