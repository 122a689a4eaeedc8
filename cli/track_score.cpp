// The scoring of `niw track` (cli/track_score.hpp).
#include "track_score.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "common.hpp"

namespace niw::cli {

Scores score(const std::vector<FeetRow>& est, const std::vector<FeetRow>& truth, double rate_hz)
{
    Scores r;
    const std::size_t n = std::min(est.size(), truth.size());
    r.shift = static_cast<int>(std::lround(0.5 * rate_hz));  // 10 samples at 20 Hz
    double se[2][3] = {}, sw[2][3] = {}, off = 0.0;
    const auto dist2 = [](const FeetRow& a, int fa, const FeetRow& b, int fb) {
        const double dx = a.x[fa] - b.x[fb], dy = a.y[fa] - b.y[fb];
        return dx * dx + dy * dy;
    };
    bool was_right = true;
    // The second footfall of each entry onto the floor: the second time a true foot comes
    // down (a foot down in the first frame counts) since the floor was last empty for at
    // least a second (a walker who left and came back is a new entry: which foot comes
    // first cannot be seen from the floor).
    std::vector<char> early(n, 0);
    {
        int falls = 0;
        double empty_since = -1e300;
        bool was_empty = true;
        for (std::size_t t = 0; t < n; ++t) {
            const bool any = truth[t].contact[0] || truth[t].contact[1];
            if (!any) {
                if (!was_empty) empty_since = truth[t].t;
                was_empty = true;
                continue;
            }
            if (was_empty && (t == 0 || truth[t].t - empty_since >= 1.0)) falls = 0;
            was_empty = false;
            for (int f = 0; f < 2; ++f)
                if (truth[t].contact[f] && (t == 0 || !truth[t - 1].contact[f]) && ++falls == 2 && r.second_footfall < 0)
                    r.second_footfall = static_cast<long>(t);
            early[t] = falls < 2;
        }
    }
    double tse[2] = {};
    long tcount[2] = {};
    const double width = 6 * 0.3048, tol = 1e-6;
    for (std::size_t t = 0; t < n; ++t) {
        const FeetRow& e = est[t];
        const FeetRow& g = truth[t];
        if (g.contact[0] || g.contact[1]) {
            bool outside = false;
            for (int f = 0; f < 2; ++f)
                outside = outside || e.x[f] < -tol || e.y[f] < -tol || e.x[f] > width + tol || e.y[f] > width + tol;
            r.off_floor_estimates += outside;
            const bool swap = dist2(e, 0, g, 1) + dist2(e, 1, g, 0) < dist2(e, 0, g, 0) + dist2(e, 1, g, 1);
            if (!early[t]) r.wrong_labels += swap;
            for (int f = 0; f < 2; ++f) {
                const double d2 = dist2(e, early[t] && swap ? 1 - f : f, g, f);
                tse[1] += d2, ++tcount[1];
                if (g.contact[f]) tse[0] += d2, ++tcount[0];
            }
        }
        if (!g.contact[0] && !g.contact[1]) {
            ++r.off_floor;
            off += dist2(e, 0, g, 0) + dist2(e, 1, g, 1);
            continue;
        }
        ++r.frames;
        const bool right = dist2(e, 0, g, 0) + dist2(e, 1, g, 1) <= dist2(e, 0, g, 1) + dist2(e, 1, g, 0);
        r.labels_ok += right;
        r.swaps += was_right && !right;
        was_right = right;
        for (int f = 0; f < 2; ++f) {
            r.contact_ok += e.contact[f] == g.contact[f];
            const double d2 = dist2(e, f, g, f);
            double best = d2;
            const long lo = std::max<long>(0, static_cast<long>(t) - r.shift);
            const long hi = std::min<long>(static_cast<long>(n) - 1, static_cast<long>(t) + r.shift);
            for (long s = lo; s <= hi; ++s) best = std::min(best, dist2(e, f, truth[static_cast<std::size_t>(s)], f));
            for (int k : {g.contact[f] ? 1 : 0, 2}) {
                se[f][k] += d2;
                sw[f][k] += best;
                ++r.count[f][k];
            }
        }
    }
    for (int k = 0; k < 2; ++k) r.target_rms[k] = tcount[k] > 0 ? std::sqrt(tse[k] / static_cast<double>(tcount[k])) : NAN;
    if (r.off_floor > 0) r.off_floor_rms = std::sqrt(off / (2.0 * static_cast<double>(r.off_floor)));
    for (int f = 0; f < 2; ++f)
        for (int k = 0; k < 3; ++k) {
            const long c = r.count[f][k];
            r.rms[f][k] = c > 0 ? std::sqrt(se[f][k] / static_cast<double>(c)) : NAN;
            r.windowed[f][k] = c > 0 ? std::sqrt(sw[f][k] / static_cast<double>(c)) : NAN;
        }
    return r;
}

// Table 3.1's rows for one filter, or for two side by side (names over the columns).
void print_scores(const Scores* s, const char* const* names, int filters)
{
    if (s[0].frames == 0) {
        std::fprintf(stderr, "niw track: no frames to score\n");
        return;
    }
    if (filters == 1) {
        std::fprintf(stderr, "Foot                  Error (m)  Windowed error (m)   frames\n");
    } else {
        std::fprintf(stderr, "%-22s", "");
        for (int k = 0; k < filters; ++k) std::fprintf(stderr, " %-30s", names[k]);
        std::fprintf(stderr, "\nFoot                 ");
        for (int k = 0; k < filters; ++k) std::fprintf(stderr, " Error (m)  Windowed error (m) ");
        std::fprintf(stderr, "  frames\n");
    }
    const char* kind[3] = {"no contact", "contact", "all"};
    for (int k = 0; k < 3; ++k) {
        for (int row = 0; row < 3; ++row) {  // right, left, average
            static const char* const who[3] = {"Right", "Left", "Average"};
            char label[32];
            std::snprintf(label, sizeof label, "%s (%s)", who[row], kind[k]);
            std::fprintf(stderr, "%-21s", label);
            for (int m = 0; m < filters; ++m) {
                const double e = row == 2 ? (s[m].rms[1][k] + s[m].rms[0][k]) / 2.0 : s[m].rms[row == 0 ? 1 : 0][k];
                const double w =
                    row == 2 ? (s[m].windowed[1][k] + s[m].windowed[0][k]) / 2.0 : s[m].windowed[row == 0 ? 1 : 0][k];
                std::fprintf(stderr, " %9.4f  %18.4f ", e, w);
            }
            if (row < 2) std::fprintf(stderr, "  %6ld", s[0].count[row == 0 ? 1 : 0][k]);
            std::fprintf(stderr, "\n");
        }
    }
    const double n = static_cast<double>(s[0].frames);
    std::fprintf(stderr, "left/right labels right in");
    for (int m = 0; m < filters; ++m)
        std::fprintf(stderr, "%s %.1f%% of frames (%ld of %ld), swapped %ld times %s", m ? " |" : "",
                     100.0 * s[m].labels_ok / n, s[m].labels_ok, s[m].frames, s[m].swaps,
                     filters > 1 ? names[m] : "");
    std::fprintf(stderr, "\ncontact state right in");
    for (int m = 0; m < filters; ++m)
        std::fprintf(stderr, "%s %.1f%% of foot-frames (%ld of %ld) %s", m ? " |" : "", 100.0 * s[m].contact_ok / (2.0 * n),
                     s[m].contact_ok, 2 * s[m].frames, filters > 1 ? names[m] : "");
    std::fprintf(stderr, "\n(windowed: best match within +-%d samples; scored: the %ld frames with a foot on the floor",
                 s[0].shift, s[0].frames);
    if (s[0].off_floor > 0) {
        std::fprintf(stderr, "; not scored: %ld frames with the walker off the floor, error there", s[0].off_floor);
        for (int m = 0; m < filters; ++m) std::fprintf(stderr, "%s %.2f m", m ? " |" : "", s[m].off_floor_rms);
    }
    std::fprintf(stderr, ")\n");
}

void print_targets(const Scores* s, const char* const* names, int filters)
{
    for (int m = 0; m < filters; ++m) {
        const Scores& r = s[m];
        const double n = static_cast<double>(std::max(r.frames, 1L));
        std::fprintf(stderr,
                     "targets %s: rms_contact %.4f m, rms_all %.4f m, wrong_labels_from_second_footfall %ld, "
                     "contact_state %.1f%%, off_floor_with_load %ld, frames %ld\n",
                     names[m], r.target_rms[0], r.target_rms[1], r.wrong_labels, 100.0 * r.contact_ok / (2.0 * n),
                     r.off_floor_estimates, r.frames);
    }
}

// Seed Figure 3.7: each foot's x and y over time, estimated against true, the true contact
// domains shaded; drawn by gnuplot (pngcairo) into `path`. One or two estimates.
void plot(const std::string& path, const std::vector<FeetRow>& truth, const std::vector<FeetRow>* const* est,
          const char* const* names, int filters, const Scores* s)
{
    std::string g = "set terminal pngcairo size 1400,800 font 'sans,10'\nset output '" + path + "'\n$d << EOD\n";
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
    const std::size_t n = truth.size();
    for (std::size_t t = 0; t < n; ++t) {
        append_number(g, truth[t].t, 4);
        for (int f = 0; f < 2; ++f) {
            for (double v : {truth[t].x[f], truth[t].y[f], truth[t].contact[f] ? 1.0 : 0.0}) g += ' ', append_number(g, v, 4);
            lo[0] = std::min(lo[0], truth[t].x[f]), hi[0] = std::max(hi[0], truth[t].x[f]);
            lo[1] = std::min(lo[1], truth[t].y[f]), hi[1] = std::max(hi[1], truth[t].y[f]);
        }
        for (int m = 0; m < filters; ++m)
            for (int f = 0; f < 2; ++f)
                for (double v : {(*est[m])[t].x[f], (*est[m])[t].y[f]}) g += ' ', append_number(g, v, 4);
        g += '\n';
    }
    g += "EOD\n";
    const double dt = n > 1 ? (truth.back().t - truth.front().t) / static_cast<double>(n - 1) : 0.05;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "set multiplot layout 2,2 title 'niw track: estimated against true feet, as seed Figure 3.7 (shaded: "
                  "the true foot in contact; in the key: average RMS error over the frames with a foot on the floor)'\n"
                  "set xrange [%.3f:%.3f]\n",
                  n ? truth.front().t : 0.0, n ? truth.back().t : 1.0);
    g += buf;
    g += "set style fill transparent solid 0.18 noborder\nset key top left box opaque\nset grid\nset xlabel 'time (s)'\n";
    static const char* const colour[4] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
    for (int f = 0; f < 2; ++f)
        for (int axis = 0; axis < 2; ++axis) {
            const double a = lo[axis] - 0.3, b = hi[axis] + 0.3;
            std::snprintf(buf, sizeof buf, "set title '%s foot, %s'\nset ylabel '%s (m)'\nset yrange [%.3f:%.3f]\n",
                          f == 0 ? "left" : "right", axis == 0 ? "x" : "y", axis == 0 ? "x" : "y", a, b);
            g += buf;
            const int tc = 2 + 3 * f + axis, cc = 4 + 3 * f;  // columns of truth and contact
            std::snprintf(buf, sizeof buf,
                          "plot $d using 1:(%.3f):($1-%.5f):($1+%.5f):(%.3f):($%d>0?%.3f:%.3f) with boxxyerror lc rgb "
                          "'grey' notitle, $d using 1:%d with lines lw 2 lc rgb 'black' title 'true'",
                          a, dt / 2, dt / 2, a, cc, b, a, tc);
            g += buf;
            for (int m = 0; m < filters; ++m) {
                const int ec = 8 + 4 * m + 2 * f + axis;
                std::snprintf(buf, sizeof buf, ", $d using 1:%d with lines lw 1.5 lc rgb '%s' title '%s: %.2f m'", ec,
                              colour[m], names[m], (s[m].rms[0][2] + s[m].rms[1][2]) / 2.0);
                g += buf;
            }
            g += '\n';
        }
    g += "unset multiplot\n";
    std::FILE* p = popen("gnuplot 2>&1", "w");
    if (!p) throw std::runtime_error("--plot: cannot run gnuplot: " + std::string(std::strerror(errno)));
    std::fwrite(g.data(), 1, g.size(), p);
    const int status = pclose(p);
    if (status != 0) throw std::runtime_error("--plot: gnuplot failed drawing '" + path + "' (is gnuplot installed?)");
}

}  // namespace niw::cli
