// The calibration cache of niw locate (locate_cache.hpp). An entry is a text file,
// calibration-HASH.txt, of `name value` lines: the key it was made for, the settings the
// calibration chose and its cross-validated figures, and a last line `end CHECKSUM` over
// everything before it, so that a truncated or edited entry is recognised. Doubles are
// written with 17 digits and read back exactly: a hit locates byte for byte as the run
// that calibrated.
#include "locate_cache.hpp"

#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "niw/io/text.hpp"

namespace niw::cli {

namespace {

namespace pv = niw::pavement;

// The calibration's version (niw/pavement/calibrate.hpp) enters the key: an entry written
// by a calibration that chose otherwise misses. The sizes of the configuration structs
// also enter it, so that a setting added to one misses too.
constexpr int kCalibrationVersion = pv::kCalibrationVersion;

struct Hash {
    std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a, 64 bits
    void add(const void* p, std::size_t n)
    {
        const unsigned char* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
    }
    void add(const std::string& s)
    {
        const std::uint64_t n = s.size();
        add(&n, sizeof n);  // lengths too: "ab" + "c" is not "a" + "bc"
        add(s.data(), s.size());
    }
};

std::string number(double v)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// Every setting of the configurations, by name, for the key and the entry alike.
template <class F>
void library_fields(pv::LibraryConfig& c, F&& f)
{
    pv::DetectorConfig& d = c.detector;
    f("window", d.window), f("pre_trigger", d.pre_trigger), f("highpass_hz", d.highpass_hz), f("short_s", d.short_s);
    f("long_s", d.long_s), f("floor_window_s", d.floor_window_s), f("threshold_ratio", d.threshold_ratio);
    f("rise_ratio", d.rise_ratio), f("min_energy", d.min_energy), f("refractory_s", d.refractory_s);
    f("cut_at_next_onset", d.cut_at_next_onset), f("slots", d.slots), f("max_lag_s", c.max_lag_s);
}
template <class F>
void localizer_fields(pv::LocalizerConfig& c, F&& f)
{
    f("band_lo_hz", c.band_lo_hz), f("band_hi_hz", c.band_hi_hz), f("taper", c.taper), f("loc_max_lag_s", c.max_lag_s);
    f("oversample", c.oversample), f("interpolate", c.interpolate), f("signed_peak", c.signed_peak), f("whiten_hz", c.whiten_hz);
    f("estimator", c.estimator), f("remove_dc", c.remove_dc), f("outside_below", c.outside_below);
    f("outside_band_lo_hz", c.outside_band_lo_hz), f("outside_band_hi_hz", c.outside_band_hi_hz);
    f("outside_weight", c.outside_weight), f("outside_needs_edge", c.outside_needs_edge);
    f("interpolate_position", c.interpolate_position), f("sensor_weight", c.sensor_weight);
    // Not level_by_line: the calibration never reads it, and a hit keeps the run's own.
}
template <class F>
void figure_fields(const char* p, pv::CalibrationFigures& g, F&& f)
{
    const std::string s(p);
    f((s + "queries").c_str(), g.queries), f((s + "tile").c_str(), g.tile), f((s + "line").c_str(), g.line);
    f((s + "within_one").c_str(), g.within_one), f((s + "objective").c_str(), g.objective);
    f((s + "median_best").c_str(), g.median_best), f((s + "low_best").c_str(), g.low_best);
    f((s + "median_error_m").c_str(), g.median_error_m);
}
template <class F>
void calibration_config_fields(pv::CalibrationConfig& c, F&& f)
{
    f("cand_band_lo_hz", c.band_lo_hz), f("cand_band_hi_hz", c.band_hi_hz), f("min_band_ratio", c.min_band_ratio);
    f("min_cycles", c.min_cycles), f("cand_max_lag_s", c.max_lag_s), f("window_scale", c.window_scale);
    f("max_window_s", c.max_window_s), f("cand_whiten_hz", c.whiten_hz), f("outside_fraction", c.outside_fraction);
    f("margin_weight", c.margin_weight), f("position_weight", c.position_weight), f("sharpness_weight", c.sharpness_weight);
    f("estimator_gain", c.estimator_gain), f("soft_query_hz", c.soft_query_hz), f("min_gain", c.min_gain);
    f("outside_quantile", c.outside_quantile), f("weigh_sensors", c.weigh_sensors);
}

// name value lines out.
struct Writer {
    std::string text;
    void operator()(const char* n, double v) { text += std::string(n) + " " + number(v) + "\n"; }
    void operator()(const char* n, int v) { text += std::string(n) + " " + std::to_string(v) + "\n"; }
    void operator()(const char* n, bool v) { text += std::string(n) + (v ? " 1\n" : " 0\n"); }
    void operator()(const char* n, pv::Estimator v) { text += std::string(n) + " " + std::string(pv::estimator_name(v)) + "\n"; }
    template <class T>
    void operator()(const char* n, const std::vector<T>& v)
    {
        text += n;
        for (const T& x : v) text += " " + number(static_cast<double>(x));
        text += "\n";
    }
};

// ... and back in; `ok` false at the first field missing or unreadable.
struct Reader {
    const std::map<std::string, std::string>& fields;
    bool ok = true;
    const std::string* find(const char* n)
    {
        const auto it = fields.find(n);
        if (it == fields.end()) ok = false;
        return it == fields.end() ? nullptr : &it->second;
    }
    void operator()(const char* n, double& v)
    {
        if (const std::string* s = find(n)) ok = ok && io::parse_double(*s, v) && std::isfinite(v);
    }
    void operator()(const char* n, int& v)
    {
        long l = 0;
        if (const std::string* s = find(n)) ok = ok && io::parse_long(*s, l) && l >= -(1L << 30) && l <= (1L << 30), v = static_cast<int>(l);
    }
    void operator()(const char* n, bool& v)
    {
        if (const std::string* s = find(n)) ok = ok && (*s == "0" || *s == "1"), v = *s == "1";
    }
    void operator()(const char* n, std::vector<double>& v)
    {
        const std::string* s = find(n);
        if (!s) return;
        v.clear();
        std::string_view rest(*s);
        while (ok && !rest.empty()) {
            const std::size_t sp = rest.find(' ');
            double x = 0.0;
            ok = io::parse_double(std::string(rest.substr(0, sp)), x) && std::isfinite(x);
            v.push_back(x);
            rest = sp == std::string_view::npos ? std::string_view() : rest.substr(sp + 1);
        }
    }
    void operator()(const char* n, pv::Estimator& v)
    {
        if (const std::string* s = find(n)) {
            const auto e = pv::parse_estimator(*s);
            ok = ok && e.has_value();
            if (e) v = *e;
        }
    }
};

std::string cache_dir()
{
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x == '/') return std::string(x) + "/niw";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/niw";
    return "";
}

// The key: what the calibration depends on, and the hash of it that names the entry.
struct Key {
    std::string text;
    std::string path;
};

Key make_key(const pv::FootprintLibrary& lib, const std::string& library_dir, pv::LocalizerConfig base,
             const pv::CalibrationFixed& fixed)
{
    Hash h;
    Writer w;
    w.text = "niw-calibration " + std::to_string(kCalibrationVersion) + "\n";
    w("sizes", std::vector<int>{static_cast<int>(sizeof(pv::LibraryConfig)), static_cast<int>(sizeof(pv::LocalizerConfig)),
                                static_cast<int>(sizeof(pv::CalibrationConfig)), static_cast<int>(sizeof(pv::Calibration))});
    w("rate_hz", lib.rate_hz()), w("recorded_rate_hz", lib.recorded_rate_hz());
    pv::LibraryConfig lc = lib.config();
    library_fields(lc, w);
    localizer_fields(base, w);
    pv::CalibrationConfig cc;
    calibration_config_fields(cc, w);
    w("fixed", std::vector<int>{fixed.band, fixed.lag, fixed.window, fixed.whiten, fixed.estimator, fixed.outside,
                                fixed.sensor_weight});
    h.add(w.text);
    // The library's contents, byte for byte: footprints.csv and each file in its order.
    std::string bytes, error;
    const std::string csv = library_dir + "/footprints.csv";
    if (!io::read_file(csv, bytes, error)) throw std::runtime_error(csv + ": " + error);
    h.add(bytes);
    for (const pv::Footprint& f : lib.footprints()) {
        if (!io::read_file(f.file, bytes, error)) throw std::runtime_error(f.file + ": " + error);
        h.add(f.file.substr(f.file.find_last_of('/') + 1));
        h.add(bytes);
    }
    char name[64];
    std::snprintf(name, sizeof name, "/calibration-%016" PRIx64 ".txt", h.h);
    Key k;
    k.text = w.text;
    const std::string dir = cache_dir();
    if (!dir.empty()) k.path = dir + name;
    k.text += "key " + std::to_string(h.h) + "\n";
    return k;
}

std::string checksum(const std::string& text)
{
    Hash h;
    h.add(text);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, h.h);
    return buf;
}

// The entry's calibration, or nothing (a miss; `note` says why if the entry was bad).
std::optional<pv::Calibration> read_entry(const Key& k, const std::shared_ptr<const pv::FootprintLibrary>& lib,
                                          const pv::LocalizerConfig& base, std::string& note)
{
    std::error_code ec;
    if (!std::filesystem::exists(k.path, ec)) return std::nullopt;
    std::string text, error;
    if (!io::read_file(k.path, text, error)) {
        note = k.path + ": unreadable (" + error + ")";
        return std::nullopt;
    }
    const std::size_t end = text.rfind("end ");
    std::string_view sum = end == std::string::npos ? std::string_view() : std::string_view(text).substr(end + 4);
    while (!sum.empty() && (sum.back() == '\n' || sum.back() == '\r')) sum.remove_suffix(1);
    if (end == std::string::npos || (end > 0 && text[end - 1] != '\n') || sum != checksum(text.substr(0, end))) {
        note = k.path + ": corrupt (its checksum does not match)";
        return std::nullopt;
    }
    if (text.compare(0, k.text.size(), k.text) != 0) {
        note = k.path + ": made for another library or other options";
        return std::nullopt;
    }
    std::map<std::string, std::string> fields;
    io::LineReader lines(std::string_view(text).substr(k.text.size(), end - k.text.size()));
    std::string_view line;
    while (lines.next(line)) {
        const std::size_t sp = line.find(' ');
        fields[std::string(line.substr(0, sp))] = sp == std::string_view::npos ? "" : std::string(line.substr(sp + 1));
    }
    pv::Calibration cal;
    cal.library = lib->config();
    cal.localizer = base;
    Reader r{fields};
    library_fields(cal.library, r);
    localizer_fields(cal.localizer, r);
    figure_fields("corners_", cal.corners, r);
    figure_fields("takes_", cal.takes, r);
    r("settings_tried", cal.settings_tried), r("seconds", cal.seconds);
    const char* why = r.ok ? pv::validate(cal.localizer, lib->rate_hz()) : "a setting is missing or unreadable";
    if (!why) {
        try {
            cal.calibrated = lib->recut(cal.library);
        } catch (const std::exception& e) {
            note = k.path + ": unusable (" + e.what() + ")";
            return std::nullopt;
        }
        return cal;
    }
    note = k.path + ": unusable (" + why + ")";
    return std::nullopt;
}

void write_entry(const Key& k, pv::Calibration cal)
{
    Writer w;
    w.text = k.text;
    library_fields(cal.library, w);
    localizer_fields(cal.localizer, w);
    figure_fields("corners_", cal.corners, w);
    figure_fields("takes_", cal.takes, w);
    w("settings_tried", cal.settings_tried), w("seconds", cal.seconds);
    w.text += "end " + checksum(w.text) + "\n";
    // Atomically: a reader sees the old entry, none, or the whole new one.
    const std::filesystem::path path(k.path);
    const std::string tmp = k.path + ".tmp" + std::to_string(static_cast<long>(getpid()));
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    bool ok = f && std::fwrite(w.text.data(), 1, w.text.size(), f) == w.text.size();
    if (f) ok = std::fclose(f) == 0 && ok;
    if (ok) ok = std::rename(tmp.c_str(), k.path.c_str()) == 0;
    if (!ok) {
        std::remove(tmp.c_str());
        std::fprintf(stderr, "niw locate: note: cannot write the calibration cache %s (calibrated, not kept)\n", k.path.c_str());
    }
}

}  // namespace

pv::Calibration calibrate_cached(const std::shared_ptr<const pv::FootprintLibrary>& lib, const std::string& library_dir,
                                 const pv::LocalizerConfig& base, const pv::CalibrationFixed& fixed, bool use_cache)
{
    Key k;
    if (use_cache) k = make_key(*lib, library_dir, base, fixed);
    if (!k.path.empty()) {
        std::string note;
        if (std::optional<pv::Calibration> cal = read_entry(k, lib, base, note)) {
            std::fprintf(stderr, "niw locate: calibration: from cache (%s)\n", k.path.c_str());
            return *std::move(cal);
        }
        if (!note.empty()) std::fprintf(stderr, "niw locate: note: ignoring the calibration cache entry %s; calibrating\n", note.c_str());
    }
    pv::Calibration cal = pv::calibrate(lib, base, fixed);
    if (!k.path.empty()) write_entry(k, cal);
    return cal;
}

}  // namespace niw::cli
