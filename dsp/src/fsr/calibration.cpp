#include "niw/fsr/calibration.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "niw/fsr/fsr_model.hpp"
#include "niw/io/text.hpp"

namespace niw::fsr {

namespace {

using Table = std::array<float, kAdcMax + 1>;

// FsrModel::force_n's value at or beyond mechanical saturation ("unbounded"); also the
// largest force a calibration row may give (tables are float, a press reads far less).
constexpr double kUnbounded = 1e6;

bool saturated(double f) { return !(f < kUnbounded); }

// Codes closer than this are one code (fractional adc values are averaged readings).
constexpr double kSameCode = 1e-9;

Table physical_table(int channel)
{
    const DividerFrontEnd fe = default_front_end(channel);
    Table t{};
    double prev = 0.0;
    for (int c = 0; c <= kAdcMax; ++c) {
        double f = fe.force_for_code(c);
        // The code's centre lies past saturation: the smallest force that reads this
        // code (its lower edge) is still finite and consistent with the reading.
        if (saturated(f)) f = fe.force_for_code(c - 0.5);
        // Not even that: the code cannot be reached; hold the last reachable force.
        if (saturated(f)) f = prev;
        prev = std::max(prev, f);
        t[static_cast<std::size_t>(c)] = static_cast<float>(prev);
    }
    return t;
}

struct Knot {
    double x, y, w;  // adc, force, number of rows pooled
};

// Pool adjacent violators: the weighted least-squares non-decreasing fit. Each pooled
// block becomes one knot at the weighted mean of its codes, so the interpolant below
// passes through the block means instead of drawing flat steps where noise was.
std::vector<Knot> isotonic(std::vector<Knot> pts)
{
    std::vector<Knot> blocks;
    std::vector<double> sum_x, sum_y;  // weighted sums per block
    for (const Knot& p : pts) {
        blocks.push_back(p);
        sum_x.push_back(p.x * p.w);
        sum_y.push_back(p.y * p.w);
        while (blocks.size() >= 2 && blocks[blocks.size() - 2].y > blocks.back().y) {
            const std::size_t j = blocks.size() - 1;
            Knot& a = blocks[j - 1];
            a.w += blocks[j].w;
            sum_x[j - 1] += sum_x[j];
            sum_y[j - 1] += sum_y[j];
            a.x = sum_x[j - 1] / a.w;
            a.y = sum_y[j - 1] / a.w;
            blocks.pop_back();
            sum_x.pop_back();
            sum_y.pop_back();
        }
    }
    return blocks;
}

// Fritsch & Carlson (1980), "Monotone piecewise cubic interpolation", SIAM J. Numer.
// Anal. 17(2): three-point tangents, zero at local flats, then each segment's tangents
// scaled into the circle alpha^2 + beta^2 <= 9, sufficient for a monotone segment.
std::vector<double> fritsch_carlson_tangents(const std::vector<Knot>& k)
{
    const std::size_t n = k.size();
    std::vector<double> d(n - 1), m(n);
    for (std::size_t i = 0; i + 1 < n; ++i) d[i] = (k[i + 1].y - k[i].y) / (k[i + 1].x - k[i].x);
    m[0] = d[0];
    m[n - 1] = d[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i)
        m[i] = (d[i - 1] > 0.0 && d[i] > 0.0) ? 0.5 * (d[i - 1] + d[i]) : 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        if (d[i] == 0.0) {
            m[i] = m[i + 1] = 0.0;
            continue;
        }
        const double a = m[i] / d[i], b = m[i + 1] / d[i];
        const double r2 = a * a + b * b;
        if (r2 > 9.0) {
            const double tau = 3.0 / std::sqrt(r2);
            m[i] = tau * a * d[i];
            m[i + 1] = tau * b * d[i];
        }
    }
    return m;
}

Table fitted_table(std::vector<Knot> pts)
{
    std::sort(pts.begin(), pts.end(), [](const Knot& a, const Knot& b) { return a.x < b.x; });
    // Rows at the same code become one point at their mean force. "The same" allows
    // kSameCode, so that no secant between knots can overflow.
    std::vector<Knot> merged;
    for (const Knot& p : pts) {
        if (!merged.empty() && p.x - merged.back().x <= kSameCode) {
            Knot& q = merged.back();
            q.x = (q.x * q.w + p.x * p.w) / (q.w + p.w);
            q.y = (q.y * q.w + p.y * p.w) / (q.w + p.w);
            q.w += p.w;
        } else {
            merged.push_back(p);
        }
    }
    const std::vector<Knot> k = isotonic(std::move(merged));
    const std::vector<double> m =
        k.size() >= 2 ? fritsch_carlson_tangents(k) : std::vector<double>(k.size(), 0.0);

    Table t{};
    std::size_t seg = 0;
    for (int c = 0; c <= kAdcMax; ++c) {
        const double x = c;
        double f;
        if (x <= k.front().x) {
            // Below the lowest measurement: straight down to 0 N at code 0, which is
            // what an unloaded FSR (open, pin pulled to ground) reads.
            f = k.front().x > 0.0 ? k.front().y * (x / k.front().x) : k.front().y;
        } else if (x >= k.back().x) {
            f = k.back().y;  // saturation: the highest measured force, held
        } else {
            while (k[seg + 1].x < x) ++seg;
            const double h = k[seg + 1].x - k[seg].x;
            const double s = (x - k[seg].x) / h;
            const double s2 = s * s, s3 = s2 * s;
            f = (2 * s3 - 3 * s2 + 1) * k[seg].y + (s3 - 2 * s2 + s) * h * m[seg] +
                (-2 * s3 + 3 * s2) * k[seg + 1].y + (s3 - s2) * h * m[seg + 1];
        }
        t[static_cast<std::size_t>(c)] = static_cast<float>(f);
    }
    return t;
}

// "FILE:LINE: problem", or "calibration point N: problem" for points given in code.
[[noreturn]] void fail(std::string_view name, int line, const std::string& problem)
{
    if (name.empty())
        throw CalibrationError("calibration point " + std::to_string(line) + ": " + problem);
    throw CalibrationError(std::string(name) + ":" + std::to_string(line) + ": " + problem);
}

// A row of the file with the line it came from, so that errors found while fitting can
// still name it.
struct Row {
    CalibrationPoint p;
    int line;
};

std::string number_text(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// One check for points from a file and from code; returns the problem or "".
std::string point_problem(const CalibrationPoint& p)
{
    if (p.channel < 0 || p.channel >= kChannels)
        return "channel " + std::to_string(p.channel) + " out of range 0.." +
               std::to_string(kChannels - 1);
    if (std::isnan(p.force_n)) return "force is NaN";
    if (!std::isfinite(p.force_n)) return "force " + number_text(p.force_n) + " is not finite";
    if (p.force_n < 0.0) return "force " + number_text(p.force_n) + " is negative";
    if (p.force_n > kUnbounded)
        return "force " + number_text(p.force_n) + " is beyond " + number_text(kUnbounded) + " N";
    if (!std::isfinite(p.adc)) return "adc " + number_text(p.adc) + " is not finite";
    if (p.adc < 0.0 || p.adc > kAdcMax)
        return "adc " + number_text(p.adc) + " out of range 0.." + std::to_string(kAdcMax);
    return {};
}

Calibration fit_rows(const std::vector<Row>& rows, std::string_view name)
{
    std::array<std::vector<Knot>, kChannels> per{};
    std::array<int, kChannels> last_line{};
    for (const Row& r : rows) {
        if (std::string problem = point_problem(r.p); !problem.empty()) fail(name, r.line, problem);
        per[static_cast<std::size_t>(r.p.channel)].push_back({r.p.adc, r.p.force_n, 1.0});
        last_line[static_cast<std::size_t>(r.p.channel)] = r.line;
    }
    Calibration cal = Calibration::physical_default();
    for (int ch = 0; ch < kChannels; ++ch) {
        auto& pts = per[static_cast<std::size_t>(ch)];
        if (pts.empty()) continue;
        const auto [lo, hi] = std::minmax_element(
            pts.begin(), pts.end(), [](const Knot& a, const Knot& b) { return a.x < b.x; });
        const bool distinct = hi->x - lo->x > kSameCode;
        if (!distinct)
            fail(name, last_line[static_cast<std::size_t>(ch)],
                 "channel " + std::to_string(ch) + " has rows at only one adc code (" +
                     number_text(pts[0].x) + "); a curve needs at least 2 distinct codes");
        cal.set_table(ch, fitted_table(std::move(pts)));
    }
    return cal;
}

bool equals_ignoring_case(std::string_view a, std::string_view b)
{
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

std::vector<Row> parse_rows(std::string_view text, std::string_view name)
{
    std::vector<Row> rows;
    io::LineReader lines(text);
    std::string_view line;
    bool header = false;
    int header_line = 1;
    while (lines.next(line)) {
        if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
        line = io::trim(line);
        if (line.empty()) continue;
        std::string_view f[3];
        const std::size_t n = io::split(line, ',', f);
        if (!header) {
            if (n != 3 || !equals_ignoring_case(f[0], "channel") ||
                !equals_ignoring_case(f[1], "force") || !equals_ignoring_case(f[2], "adc"))
                fail(name, lines.number(),
                     "header must be 'channel,force,adc', got '" + io::printable(line) + "'");
            header = true;
            header_line = lines.number();
            continue;
        }
        if (n != 3)
            fail(name, lines.number(),
                 "expected 3 fields channel,force,adc, got " + std::to_string(n));
        long channel = 0;
        Row r{{0, 0.0, 0.0}, lines.number()};
        if (!io::parse_long(f[0], channel))
            fail(name, r.line, "channel '" + io::printable(f[0]) + "' is not an integer");
        if (channel < 0 || channel >= kChannels)
            fail(name, r.line, "channel " + io::printable(f[0]) + " out of range 0.." +
                                   std::to_string(kChannels - 1));
        r.p.channel = static_cast<int>(channel);
        if (!io::parse_double(f[1], r.p.force_n))
            fail(name, r.line, "force '" + io::printable(f[1]) + "' is not a number");
        if (!io::parse_double(f[2], r.p.adc))
            fail(name, r.line, "adc '" + io::printable(f[2]) + "' is not a number");
        if (std::string problem = point_problem(r.p); !problem.empty()) fail(name, r.line, problem);
        rows.push_back(r);
    }
    if (!header) fail(name, 1, "no header; expected 'channel,force,adc'");
    if (rows.empty()) fail(name, header_line, "no calibration rows after the header");
    return rows;
}

}  // namespace

Calibration::Calibration()
{
    for (int ch = 0; ch < kChannels; ++ch) set_table(ch, physical_table(ch));
}

Calibration Calibration::physical_default() { return Calibration(); }

Calibration Calibration::raw_codes()
{
    Calibration cal;
    for (auto& t : cal.table_)
        for (std::size_t c = 0; c < t.size(); ++c) t[c] = static_cast<float>(c);
    return cal;
}

void Calibration::set_table(int channel, const Table& newtons_per_code)
{
    table_[static_cast<std::size_t>(channel)] = newtons_per_code;
}

Calibration Calibration::fit(const std::vector<CalibrationPoint>& points)
{
    std::vector<Row> rows;
    rows.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) rows.push_back({points[i], static_cast<int>(i + 1)});
    return fit_rows(rows, "");
}

std::vector<CalibrationPoint> Calibration::parse_csv(std::string_view text, std::string_view name)
{
    std::vector<CalibrationPoint> points;
    for (const Row& r : parse_rows(text, name)) points.push_back(r.p);
    return points;
}

Calibration Calibration::load_csv(const std::string& path)
{
    std::string text, error;
    if (!io::read_file(path, text, error))
        throw CalibrationError("cannot read calibration '" + path + "': " + error);
    return fit_rows(parse_rows(text, path), path);
}

void Calibration::apply(const Frame& frame, std::array<float, kChannels>& forces) const
{
    for (std::size_t ch = 0; ch < kChannels; ++ch)
        forces[ch] = newtons(static_cast<int>(ch), frame.code[ch]);
}

}  // namespace niw::fsr
