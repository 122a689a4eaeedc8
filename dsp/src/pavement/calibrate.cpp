// Self-calibration by cross-validation over the footprint library (niw/pavement/
// calibrate.hpp).
#include "niw/pavement/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "position.hpp"

namespace niw::pavement {

namespace {

// The correlations of every footprint's own window (as if it were a step) with every
// footprint, under one setting: P[i][j][s].
struct Correlations {
    std::size_t n = 0, ch = 0;
    std::vector<double> p;
    double at(std::size_t i, std::size_t j, std::size_t s) const { return p[(i * n + j) * ch + s]; }
};

// soft_hz > 0: each query window first low-passed (one pole at soft_hz), as a softer
// shoe's longer impact would have it.
Correlations correlate_all(const std::shared_ptr<const FootprintLibrary>& lib, const LocalizerConfig& cfg, double soft_hz = 0.0)
{
    Localizer loc(lib, cfg);
    Correlations c;
    c.n = lib->footprints().size();
    c.ch = static_cast<std::size_t>(lib->channels());
    c.p.resize(c.n * c.n * c.ch);
    const std::size_t win = static_cast<std::size_t>(lib->window());
    std::vector<float> soft(soft_hz > 0.0 ? c.ch * win : 0);
    const double a = 1.0 - std::exp(-2.0 * 3.141592653589793 * soft_hz / lib->rate_hz());
    for (std::size_t i = 0; i < c.n; ++i) {
        // The planar window: the library keeps a footprint's channels one after another.
        std::span<const float> w(lib->window_samples(static_cast<int>(i), 0).data(), c.ch * win);
        if (soft_hz > 0.0) {
            for (std::size_t s = 0; s < c.ch; ++s) {
                double y = 0.0;
                for (std::size_t k = 0; k < win; ++k) soft[s * win + k] = static_cast<float>(y += a * (w[s * win + k] - y));
            }
            w = soft;
        }
        loc.correlate(w);
        for (std::size_t j = 0; j < c.n; ++j)
            for (std::size_t s = 0; s < c.ch; ++s) c.p[(i * c.n + j) * c.ch + s] = loc.footprint_peak(static_cast<int>(j), static_cast<int>(s));
    }
    return c;
}

double median_of(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t h = v.size() / 2;
    return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// The q-quantile (0 to 1), linear between order statistics.
double quantile_of(std::vector<double> v, double q)
{
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(at);
    return i + 1 < v.size() ? v[i] + (at - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
}

struct Scorer {
    const FootprintLibrary& lib;
    const CalibrationConfig& cfg;
    std::vector<double> weights = {};  // the sensors' (empty: their median)

    // Locates footprint i with `leave` (a point's takes, or just i) left out.
    struct One {
        bool tile = false, line = false, near = false;
        double margin = 0.0, best = 0.0;
        double error_m = 0.0, scale_m = 1.0;  // the interpolated position's error; the tile's diagonal
        double sharpness = 0.0;  // (near ring - far ring) / spread of their scores
    };

    // How sharply the remaining corners' scores fall with distance from the left-out one:
    // the mean of those within 1.5 tile diagonals less the mean of those 1.5-3 diagonals
    // away, over the spread of both (a discriminability, d'). A band whose correlation
    // falls slowly scores every nearby corner alike; one that falls too fast leaves the
    // near ring at the noise floor.
    double sharpness(const std::vector<double>& med, int q, double diag) const
    {
        double na = 0, nb = 0, sa = 0, sb = 0, ss = 0;
        for (int k = 0; k < lib.corners(); ++k) {
            if (k == q || std::isnan(med[static_cast<std::size_t>(k)])) continue;
            const double d = std::hypot(lib.corner_x(k) - lib.corner_x(q), lib.corner_y(k) - lib.corner_y(q)) / diag;
            const double v = med[static_cast<std::size_t>(k)];
            if (d <= 1.5) na += 1, sa += v, ss += v * v;
            else if (d <= 3.0) nb += 1, sb += v, ss += v * v;
        }
        if (na < 1 || nb < 1) return 0.0;
        const double n = na + nb, mean = (sa + sb) / n, var = std::max(ss / n - mean * mean, 0.0);
        return (sa / na - sb / nb) / (std::sqrt(var) + 1e-3);
    }

    One grid(const Correlations& c, Estimator e, std::size_t i, bool whole_corner, std::vector<double>& s, std::vector<double>& g) const
    {
        const int q = lib.footprints()[i].point, cols = lib.corner_cols(), nc = lib.corners();
        const int qr = q / cols;
        const std::size_t ch = c.ch;
        // Corner scores from the remaining takes; NaN where none remain.
        s.assign(static_cast<std::size_t>(nc) * ch, 0.0);
        for (int k = 0; k < nc; ++k)
            for (std::size_t m = 0; m < ch; ++m) {
                double sum = 0.0;
                int used = 0;
                for (int t : lib.takes(k)) {
                    if (static_cast<std::size_t>(t) == i || (whole_corner && k == q)) continue;
                    sum += c.at(i, static_cast<std::size_t>(t), m);
                    ++used;
                }
                s[static_cast<std::size_t>(k) * ch + m] = used ? sum / used : std::nan("");
            }
        One r;
        double best = -1e300, right = -1e300, wrong = -1e300;
        int best_row = 0, best_col = 0;
        bool best_has = false;
        g.assign(4 * ch, 0.0);
        for (int tr = 0; tr < lib.lines(); ++tr)
            for (int tc = 0; tc < lib.tile_cols(); ++tc) {
                const int k[4] = {lib.corner_index(tr, tc), lib.corner_index(tr, tc + 1), lib.corner_index(tr + 1, tc),
                                  lib.corner_index(tr + 1, tc + 1)};
                bool has = false;
                for (std::size_t m = 0; m < ch; ++m) {
                    // A missing corner takes the mean of the tile's others (a 3-corner mean).
                    double sum = 0.0;
                    int present = 0;
                    for (int j = 0; j < 4; ++j) {
                        const double v = s[static_cast<std::size_t>(k[j]) * ch + m];
                        if (!std::isnan(v)) sum += v, ++present;
                    }
                    for (int j = 0; j < 4; ++j) {
                        const double v = s[static_cast<std::size_t>(k[j]) * ch + m];
                        g[4 * m + static_cast<std::size_t>(j)] = std::isnan(v) ? (present ? sum / present : 0.0) : v;
                    }
                }
                for (int j = 0; j < 4; ++j) has = has || k[j] == q;
                const double v = tile_score(e, g, ch, weights);
                if (v > best) best = v, best_row = tr, best_col = tc, best_has = has;
                (has ? right : wrong) = std::max(has ? right : wrong, v);
            }
        // The interpolated position from the remaining corners around the best tile.
        {
            double x[16], y[16], v[16];
            std::size_t np = 0;
            std::vector<double>& med = g;  // scratch: one corner's sensors
            for (int dr = -1; dr <= 2; ++dr)
                for (int dc = -1; dc <= 2; ++dc) {
                    const int row = best_row + dr, col = best_col + dc;
                    if (row < 0 || col < 0 || row >= lib.corner_rows() || col >= cols) continue;
                    const int k = lib.corner_index(row, col);
                    if (std::isnan(s[static_cast<std::size_t>(k) * ch])) continue;
                    med.assign(s.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * ch),
                               s.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k + 1) * ch));
                    std::sort(med.begin(), med.end());
                    v[np] = ch % 2 ? med[ch / 2] : 0.5 * (med[ch / 2 - 1] + med[ch / 2]);
                    x[np] = lib.corner_x(k), y[np] = lib.corner_y(k);
                    ++np;
                }
            const int k[4] = {lib.corner_index(best_row, best_col), lib.corner_index(best_row, best_col + 1),
                              lib.corner_index(best_row + 1, best_col), lib.corner_index(best_row + 1, best_col + 1)};
            double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
            for (int j : k) {
                x0 = std::min(x0, lib.corner_x(j)), x1 = std::max(x1, lib.corner_x(j));
                y0 = std::min(y0, lib.corner_y(j)), y1 = std::max(y1, lib.corner_y(j));
            }
            double px = 0.5 * (x0 + x1), py = 0.5 * (y0 + y1);
            if (detail::paraboloid_peak(x, y, v, np, px, py)) px = std::clamp(px, x0, x1), py = std::clamp(py, y0, y1);
            else px = 0.5 * (x0 + x1), py = 0.5 * (y0 + y1);
            r.error_m = std::hypot(px - lib.corner_x(q), py - lib.corner_y(q));
            r.scale_m = std::hypot(x1 - x0, y1 - y0);
        }
        {
            std::vector<double> med(static_cast<std::size_t>(nc), std::nan(""));
            std::vector<double> col(ch);
            for (int k = 0; k < nc; ++k) {
                if (std::isnan(s[static_cast<std::size_t>(k) * ch])) continue;
                for (std::size_t m = 0; m < ch; ++m) col[m] = s[static_cast<std::size_t>(k) * ch + m];
                std::sort(col.begin(), col.end());
                med[static_cast<std::size_t>(k)] = ch % 2 ? col[ch / 2] : 0.5 * (col[ch / 2 - 1] + col[ch / 2]);
            }
            r.sharpness = sharpness(med, q, r.scale_m);
        }
        r.tile = best_has;
        r.line = best_row == qr - 1 || best_row == qr;
        r.near = best_row >= qr - 2 && best_row <= qr + 1;
        r.best = best;
        r.margin = best > 0.0 ? std::clamp((right - wrong) / best, -1.0, 1.0) : 0.0;
        return r;
    }

    One points(const Correlations& c, std::size_t i, bool whole_point, std::vector<double>& s) const
    {
        const int q = lib.footprints()[i].point, nc = lib.corners();
        const std::size_t ch = c.ch;
        // The point that should win: its own (a take left out) or its nearest (left out whole).
        int want = q;
        if (whole_point) {
            double d = 1e300;
            for (int k = 0; k < nc; ++k)
                if (k != q) {
                    const double dk = std::hypot(lib.corner_x(k) - lib.corner_x(q), lib.corner_y(k) - lib.corner_y(q));
                    if (dk < d) d = dk, want = k;
                }
        }
        double best = -1e300, right = -1e300, wrong = -1e300;
        int at = -1;
        s.resize(ch);
        for (int k = 0; k < nc; ++k) {
            if (whole_point && k == q) continue;
            int used = 0;
            for (std::size_t m = 0; m < ch; ++m) {
                double sum = 0.0;
                used = 0;
                for (int t : lib.takes(k))
                    if (static_cast<std::size_t>(t) != i) sum += c.at(i, static_cast<std::size_t>(t), m), ++used;
                s[m] = used ? sum / used : 0.0;
            }
            if (!used) continue;
            std::sort(s.begin(), s.end());
            const double v = ch % 2 ? s[ch / 2] : 0.5 * (s[ch / 2 - 1] + s[ch / 2]);
            if (v > best) best = v, at = k;
            (k == want ? right : wrong) = std::max(k == want ? right : wrong, v);
        }
        One r;
        r.tile = r.line = r.near = at == want;
        r.best = best;
        r.margin = best > 0.0 ? std::clamp((right - wrong) / best, -1.0, 1.0) : 0.0;
        return r;
    }

    // Each sensor's own reliability: the share of left-out corners (all their takes) that
    // it alone, by the mean over each tile's corners, puts on a tile with the corner.
    std::vector<double> sensor_hits(const Correlations& c) const
    {
        const int nc = lib.corners();
        const std::size_t ch = c.ch;
        std::vector<double> hits(ch, 0.0), s(static_cast<std::size_t>(nc));
        int queries = 0;
        for (std::size_t i = 0; i < c.n; ++i) {
            const int q = lib.footprints()[i].point;
            ++queries;
            for (std::size_t m = 0; m < ch; ++m) {
                for (int k = 0; k < nc; ++k) {
                    double sum = 0.0;
                    int used = 0;
                    if (k != q)
                        for (int t : lib.takes(k)) sum += c.at(i, static_cast<std::size_t>(t), m), ++used;
                    s[static_cast<std::size_t>(k)] = used ? sum / used : std::nan("");
                }
                double best = -1e300;
                bool best_has = false;
                for (int tr = 0; tr < lib.lines(); ++tr)
                    for (int tc = 0; tc < lib.tile_cols(); ++tc) {
                        const int k[4] = {lib.corner_index(tr, tc), lib.corner_index(tr, tc + 1), lib.corner_index(tr + 1, tc),
                                          lib.corner_index(tr + 1, tc + 1)};
                        double sum = 0.0;
                        int present = 0;
                        bool has = false;
                        for (int j : k) {
                            has = has || j == q;
                            const double v = s[static_cast<std::size_t>(j)];
                            if (!std::isnan(v)) sum += v, ++present;
                        }
                        const double v = present ? sum / present : 0.0;  // a missing corner: the others' mean
                        if (v > best) best = v, best_has = has;
                    }
                hits[m] += best_has;
            }
        }
        for (double& h : hits) h /= std::max(queries, 1);
        return hits;
    }

    CalibrationFigures figures(const Correlations& c, Estimator e, bool whole) const
    {
        CalibrationFigures f;
        std::vector<double> s, g, bests, errors;
        for (std::size_t i = 0; i < c.n; ++i) {
            const int q = lib.footprints()[i].point;
            if (!whole && lib.takes(q).size() < 2) continue;
            const One o = lib.scattered() ? points(c, i, whole, s) : grid(c, e, i, whole, s, g);
            ++f.queries;
            f.tile += o.tile, f.line += o.line, f.within_one += o.near;
            f.objective += o.tile + o.line + 0.5 * o.near + cfg.margin_weight * o.margin - cfg.position_weight * o.error_m / o.scale_m +
                           cfg.sharpness_weight * o.sharpness;
            errors.push_back(o.error_m);
            bests.push_back(o.best);
        }
        if (f.queries) {
            f.tile /= f.queries, f.line /= f.queries, f.within_one /= f.queries, f.objective /= f.queries;
            f.median_best = median_of(bests);
            f.low_best = quantile_of(bests, cfg.outside_quantile);
            f.median_error_m = median_of(errors);
        }
        return f;
    }
};

struct Setting {
    LibraryConfig lib;
    LocalizerConfig loc;
    std::shared_ptr<const FootprintLibrary> cut;
    CalibrationFigures corners, takes;
    double objective = -1e300;
};

}  // namespace

Calibration calibrate(const std::shared_ptr<const FootprintLibrary>& lib, const LocalizerConfig& base, const CalibrationFixed& fixed,
                      const CalibrationConfig& c)
{
    const auto start = std::chrono::steady_clock::now();
    if (lib->corners() < 3) throw std::runtime_error("calibration: at least 3 corners or points are needed to leave one out");
    const Scorer scorer{*lib, c};
    const double rate = lib->rate_hz();
    int tried = 0;

    const auto evaluate = [&](Setting& s) {
        ++tried;
        if (!s.cut) s.cut = lib->recut(s.lib);
        LocalizerConfig lc = s.loc;
        lc.outside_below = 0.0;  // the correlations only
        lc.max_lag_s = -1.0;
        const Correlations corr = correlate_all(s.cut, lc);
        Correlations softer;
        if (c.soft_query_hz > 0.0) softer = correlate_all(s.cut, lc, c.soft_query_hz);
        s.objective = -1e300;
        for (Estimator e : kEstimators) {
            if (fixed.estimator && e != base.estimator) continue;
            const CalibrationFigures lo = scorer.figures(corr, e, true), lt = scorer.figures(corr, e, false);
            double obj = lo.objective + (lt.queries ? lt.objective : 0.0);
            if (c.soft_query_hz > 0.0) {
                const CalibrationFigures so = scorer.figures(softer, e, true), st = scorer.figures(softer, e, false);
                obj = 0.5 * (obj + so.objective + (st.queries ? st.objective : 0.0));
            }
            // Another estimator than the given one must gain estimator_gain to be taken.
            if (e != base.estimator) obj -= c.estimator_gain;
            if (obj > s.objective + 1e-12) {
                s.objective = obj;
                s.corners = lo, s.takes = lt;
                s.loc.estimator = e;
            }
            if (lib->scattered()) break;  // the estimators agree on points
        }
    };

    Setting best;
    best.lib = lib->config();
    best.loc = base;
    if (!fixed.sensor_weight) best.loc.sensor_weight.clear();  // weighed again below, for this library
    best.cut = lib;
    evaluate(best);
    const auto consider = [&](Setting s) {
        evaluate(s);
        if (s.objective > best.objective + c.min_gain) best = std::move(s);
    };
    const auto bands = [&] {
        if (fixed.band) return;
        for (double lo : c.band_lo_hz)
            for (double hi : c.band_hi_hz) {
                if (hi < c.min_band_ratio * lo || hi >= 0.45 * rate) continue;
                if (lo * best.lib.detector.window / rate < c.min_cycles) continue;
                if (lo == best.loc.band_lo_hz && hi == best.loc.band_hi_hz) continue;
                Setting s = best;
                s.loc.band_lo_hz = lo, s.loc.band_hi_hz = hi;
                consider(std::move(s));
            }
    };
    bands();
    if (!fixed.lag)
        for (double lag : c.max_lag_s) {
            if (lag == best.lib.max_lag_s || std::llround(lag * rate) >= best.lib.detector.window) continue;
            Setting s = best;
            s.lib.max_lag_s = lag;
            s.cut = nullptr;
            consider(std::move(s));
        }
    if (!fixed.window) {
        const int w0 = best.lib.detector.window;
        for (double k : c.window_scale) {
            const int w = static_cast<int>(std::lround(w0 * k));
            if (w == w0 || w <= best.lib.detector.pre_trigger + 16 || w > c.max_window_s * rate) continue;
            if (std::llround(best.lib.max_lag_s * rate) >= w) continue;
            Setting s = best;
            s.lib.detector.window = w;
            s.cut = nullptr;
            consider(std::move(s));
        }
    }
    if (!fixed.whiten)
        for (double w : c.whiten_hz) {
            if (w == best.loc.whiten_hz) continue;
            Setting s = best;
            s.loc.whiten_hz = w;
            consider(std::move(s));
        }
    // The band again if the lags, window or whitening moved (it was chosen without them).
    if (best.lib.max_lag_s != lib->config().max_lag_s || best.lib.detector.window != lib->config().detector.window ||
        best.loc.whiten_hz != base.whiten_hz)
        bands();

    // The sensors weighed by their own reliability at the chosen setting, and the figures
    // (and so the outside threshold) again with those weights.
    if (c.weigh_sensors && !lib->scattered() && !fixed.sensor_weight) {
        LocalizerConfig lc = best.loc;
        lc.outside_below = 0.0;
        lc.max_lag_s = -1.0;
        lc.sensor_weight.clear();
        const Correlations corr = correlate_all(best.cut, lc);
        Scorer weighed{*lib, c, scorer.sensor_hits(corr)};
        double sum = 0.0;
        for (double w : weighed.weights) sum += w;
        if (sum > 0.0) {
            best.loc.sensor_weight = weighed.weights;
            best.corners = weighed.figures(corr, best.loc.estimator, true);
            best.takes = weighed.figures(corr, best.loc.estimator, false);
        }
    }

    Calibration out;
    out.library = best.lib;
    out.localizer = best.loc;
    out.localizer.max_lag_s = base.max_lag_s;
    if (lib->scattered()) out.localizer.outside_below = 0.0;
    else if (!fixed.outside) out.localizer.outside_below = std::clamp(c.outside_fraction * best.corners.low_best, 0.0, 1.0);
    out.corners = best.corners;
    out.takes = best.takes;
    out.calibrated = best.cut;
    out.settings_tried = tried;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

std::string Calibration::summary() const
{
    const FootprintLibrary& l = *calibrated;
    char buf[900];
    const int n = std::snprintf(
        buf, sizeof buf,
        "calibrated on %d %s, %zu taps: band %g-%g Hz, lags +-%g ms, window %d (%.3f s), whitening %s, %s, outside below %.3f; "
        "cross-validated (each %s left out): %s %.1f%%, line %.1f%%, within one line %.1f%%, position %.1f cm (median)",
        l.corners(), l.scattered() ? "points" : "corners", l.footprints().size(), localizer.band_lo_hz, localizer.band_hi_hz,
        library.max_lag_s * 1e3, library.detector.window, library.detector.window / l.rate_hz(),
        localizer.whiten_hz > 0 ? (std::to_string(static_cast<int>(localizer.whiten_hz)) + " Hz").c_str() : "off",
        std::string(estimator_name(localizer.estimator)).c_str(), localizer.outside_below, l.scattered() ? "point" : "corner",
        l.scattered() ? "nearest point" : "tile with the corner", 100.0 * corners.tile, 100.0 * corners.line, 100.0 * corners.within_one,
        100.0 * corners.median_error_m);
    std::string s(buf, static_cast<std::size_t>(std::max(0, std::min(n, static_cast<int>(sizeof buf) - 1))));
    if (takes.queries) {
        std::snprintf(buf, sizeof buf, "; each take left out: %s %.1f%%, line %.1f%%", l.scattered() ? "its point" : "tile with its corner",
                      100.0 * takes.tile, 100.0 * takes.line);
        s += buf;
    }
    if (!localizer.sensor_weight.empty()) {
        s += "; sensors weighted";
        for (std::size_t k = 0; k < localizer.sensor_weight.size(); ++k) {
            std::snprintf(buf, sizeof buf, "%s%.2f", k ? "/" : " ", localizer.sensor_weight[k]);
            s += buf;
        }
    }
    std::snprintf(buf, sizeof buf, " (%d settings, %.1f s)", settings_tried, seconds);
    return s + buf;
}

}  // namespace niw::pavement
