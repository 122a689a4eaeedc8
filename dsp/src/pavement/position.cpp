// The step's position within its tile or among scattered points (niw/pavement/
// localizer.hpp, interpolate_position): correlation falls off smoothly with the distance
// from a footprint (about as 1 - (k d)^2 / 4 near it, k the bending wavenumber), so the
// corners' scores around the best tile are fitted with a paraboloid whose peak is the
// step. Nothing here allocates.
#include <algorithm>
#include <cmath>

#include "niw/pavement/localizer.hpp"
#include "position.hpp"

namespace niw::pavement {

namespace detail {

bool paraboloid_peak(const double* x, const double* y, const double* v, std::size_t n, double& px, double& py)
{
    if (n < 4) return false;
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
    mx /= static_cast<double>(n), my /= static_cast<double>(n);
    // Normal equations of the basis (1, x, y, -(x^2 + y^2)), centred for conditioning.
    double a[4][5] = {};
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = x[i] - mx, dy = y[i] - my;
        const double f[4] = {1.0, dx, dy, -(dx * dx + dy * dy)};
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) a[r][c] += f[r] * f[c];
            a[r][4] += f[r] * v[i];
        }
    }
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(a[r][c]) > std::fabs(a[piv][c])) piv = r;
        if (std::fabs(a[piv][c]) < 1e-12) return false;
        for (int k = 0; k < 5; ++k) std::swap(a[c][k], a[piv][k]);
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            const double m = a[r][c] / a[c][c];
            for (int k = c; k < 5; ++k) a[r][k] -= m * a[c][k];
        }
    }
    const double b = a[3][4] / a[3][3];
    if (!(b > 1e-9)) return false;
    px = mx + a[1][4] / a[1][1] / (2.0 * b);
    py = my + a[2][4] / a[2][2] / (2.0 * b);
    return std::isfinite(px) && std::isfinite(py);
}

}  // namespace detail

using detail::paraboloid_peak;

double Localizer::corner_median(int corner)
{
    const std::size_t ch = static_cast<std::size_t>(sensors_);
    double* s = gather_.data();
    for (std::size_t i = 0; i < ch; ++i) s[i] = scores_[i * static_cast<std::size_t>(corners_) + static_cast<std::size_t>(corner)];
    const std::size_t h = ch / 2;
    std::nth_element(s, s + h, s + ch);
    const double hi = s[h];
    return ch % 2 ? hi : 0.5 * (hi + *std::max_element(s, s + h));
}

void Localizer::tile_position(std::size_t tile, StepEstimate& r)
{
    r.centre_x_m = r.x_m = tile_x_[tile];
    r.centre_y_m = r.y_m = tile_y_[tile];
    if (!cfg_.interpolate_position) return;
    // The tile's corners and the ring around them (at most 16).
    double x[16], y[16], v[16];
    std::size_t n = 0;
    for (int dr = -1; dr <= 2; ++dr)
        for (int dc = -1; dc <= 2; ++dc) {
            const int row = r.row + dr, col = r.col + dc;
            if (row < 0 || col < 0 || row >= lib_->corner_rows() || col >= lib_->corner_cols()) continue;
            const int q = lib_->corner_index(row, col);
            x[n] = lib_->corner_x(q), y[n] = lib_->corner_y(q), v[n] = corner_median(q);
            ++n;
        }
    double px = 0.0, py = 0.0;
    if (!paraboloid_peak(x, y, v, n, px, py)) return;
    const int* k = &tile_corners_[4 * tile];
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int j = 0; j < 4; ++j) {
        x0 = std::min(x0, lib_->corner_x(k[j])), x1 = std::max(x1, lib_->corner_x(k[j]));
        y0 = std::min(y0, lib_->corner_y(k[j])), y1 = std::max(y1, lib_->corner_y(k[j]));
    }
    r.x_m = std::clamp(px, x0, x1);
    r.y_m = std::clamp(py, y0, y1);
}

StepEstimate Localizer::estimate_point()
{
    // Every estimator reduces to the median over sensors for a single point.
    StepEstimate r;
    r.row = r.col = r.line = r.level = -1;
    std::size_t best = 0;
    for (int q = 0; q < corners_; ++q) {
        point_scores_[static_cast<std::size_t>(q)] = corner_median(q);
        if (point_scores_[static_cast<std::size_t>(q)] > point_scores_[best]) best = static_cast<std::size_t>(q);
    }
    double second = 0.0;
    double top[4] = {-1e300, -1e300, -1e300, -1e300};  // the four best scores, descending
    int at[4] = {-1, -1, -1, -1};
    for (int q = 0; q < corners_; ++q) {
        const double v = point_scores_[static_cast<std::size_t>(q)];
        if (static_cast<std::size_t>(q) != best) second = std::max(second, v);
        for (int j = 0; j < 4; ++j)
            if (v > top[j]) {
                for (int m = 3; m > j; --m) top[m] = top[m - 1], at[m] = at[m - 1];
                top[j] = v, at[j] = q;
                break;
            }
    }
    r.point = static_cast<int>(best);
    r.score = point_scores_[best];
    r.confidence = r.score > 0.0 ? std::clamp(1.0 - second / r.score, 0.0, 1.0) : 0.0;
    r.centre_x_m = r.x_m = lib_->corner_x(r.point);
    r.centre_y_m = r.y_m = lib_->corner_y(r.point);
    if (!cfg_.interpolate_position) return r;
    // The best three weighted by how far each stands above the fourth (or the lowest).
    double ref = at[3] >= 0 ? top[3] : 1e300;
    if (at[3] < 0)
        for (int q = 0; q < corners_; ++q) ref = std::min(ref, point_scores_[static_cast<std::size_t>(q)]);
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (int j = 0; j < 3; ++j) {
        if (at[j] < 0) continue;
        const double w = (top[j] - ref) * (top[j] - ref);
        sw += w, sx += w * lib_->corner_x(at[j]), sy += w * lib_->corner_y(at[j]);
    }
    if (sw > 0.0) r.x_m = sx / sw, r.y_m = sy / sw;
    return r;
}

}  // namespace niw::pavement
