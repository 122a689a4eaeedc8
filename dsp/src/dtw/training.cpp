#include "niw/dtw/training.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "niw/dtw/bank.hpp"

namespace niw::dtw {

namespace {

double local(std::span<const float> a, std::size_t i, std::span<const float> b, std::size_t j, std::size_t k)
{
    double c = 0;
    for (std::size_t ch = 0; ch < k; ++ch) c += std::fabs(static_cast<double>(a[i * k + ch]) - b[j * k + ch]);
    return c;
}

// Cumulative cost matrix (n+1) x (m+1) with an infinite border.
std::vector<double> accumulate(std::span<const float> a, std::span<const float> b, std::size_t k)
{
    const std::size_t n = a.size() / k, m = b.size() / k;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> D((n + 1) * (m + 1), inf);
    D[0] = 0;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const double best = std::min({D[(i - 1) * (m + 1) + j], D[i * (m + 1) + j - 1],
                                          D[(i - 1) * (m + 1) + j - 1]});
            D[i * (m + 1) + j] = best + local(a, i - 1, b, j - 1, k);
        }
    return D;
}

void check_recording(std::span<const float> r, std::size_t k, const char* what)
{
    if (r.empty()) throw std::invalid_argument(std::string(what) + " is empty");
    if (r.size() % k) throw std::invalid_argument(std::string(what) + " is not a whole number of frames");
    for (float v : r)
        if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " holds a non-finite value");
}

}  // namespace

double dtw_distance(std::span<const float> a, std::span<const float> b, std::size_t k)
{
    const std::size_t n = a.size() / k, m = b.size() / k;
    if (n == 0 || m == 0) return std::numeric_limits<double>::infinity();
    // two rows suffice for the cost
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> prev(m + 1, inf), cur(m + 1, inf);
    prev[0] = 0;
    for (std::size_t i = 1; i <= n; ++i) {
        cur[0] = inf;
        for (std::size_t j = 1; j <= m; ++j)
            cur[j] = std::min({prev[j], cur[j - 1], prev[j - 1]}) + local(a, i - 1, b, j - 1, k);
        std::swap(prev, cur);
    }
    return prev[m];
}

std::vector<std::pair<std::size_t, std::size_t>> dtw_path(std::span<const float> a, std::span<const float> b,
                                                          std::size_t k)
{
    const std::size_t n = a.size() / k, m = b.size() / k;
    std::vector<std::pair<std::size_t, std::size_t>> path;
    if (n == 0 || m == 0) return path;
    const auto D = accumulate(a, b, k);
    std::size_t i = n, j = m;
    while (i > 0 && j > 0) {
        path.emplace_back(i - 1, j - 1);
        if (i == 1 && j == 1) break;
        const double diag = D[(i - 1) * (m + 1) + j - 1], up = D[(i - 1) * (m + 1) + j],
                     left = D[i * (m + 1) + j - 1];
        if (diag <= up && diag <= left) {
            --i;
            --j;
        } else if (up <= left) {
            --i;
        } else {
            --j;
        }
    }
    std::reverse(path.begin(), path.end());
    return path;
}

std::size_t medoid(std::span<const Recording> examples, std::size_t k)
{
    const std::size_t n = examples.size();
    if (n == 0) throw std::invalid_argument("medoid of no examples");
    std::vector<double> sum(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            const double d = dtw_distance(examples[i], examples[j], k);
            sum[i] += d;
            sum[j] += d;
        }
    return static_cast<std::size_t>(std::min_element(sum.begin(), sum.end()) - sum.begin());
}

Recording dba(std::span<const Recording> examples, std::size_t k, Recording average, int iterations)
{
    const std::size_t m = average.size() / k;
    std::vector<double> acc(average.size());
    std::vector<std::size_t> count(m);
    for (int it = 0; it < iterations; ++it) {
        std::fill(acc.begin(), acc.end(), 0.0);
        std::fill(count.begin(), count.end(), 0);
        for (const auto& e : examples)
            for (const auto& [ia, ie] : dtw_path(average, e, k)) {
                for (std::size_t c = 0; c < k; ++c) acc[ia * k + c] += e[ie * k + c];
                ++count[ia];
            }
        double moved = 0;
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t c = 0; c < k; ++c) {
                const auto v = static_cast<float>(acc[i * k + c] / static_cast<double>(count[i]));
                moved = std::max(moved, static_cast<double>(std::fabs(v - average[i * k + c])));
                average[i * k + c] = v;
            }
        if (moved == 0) break;
    }
    return average;
}

namespace {

// The matcher's costs on one recording: every SPRING report under an unbounded threshold.
std::vector<double> costs_in(const Template& t, const StreamSettings& s, const Recording& r)
{
    Template u = t;
    u.options.threshold = 3.0e38;
    TemplateBank bank(s, Kernel::scalar);
    bank.add(u);
    std::vector<double> out;
    const std::size_t k = s.channels;
    for (std::size_t i = 0; i + k <= r.size(); i += k)
        for (const Match& m : bank.push(std::span<const float>(r.data() + i, k))) out.push_back(m.cost);
    for (const Match& m : bank.flush()) out.push_back(m.cost);
    return out;
}

}  // namespace

TrainingResult train(std::span<const Recording> examples, std::span<const Recording> rejected,
                     const TrainingOptions& o)
{
    validate(o.settings);
    const std::size_t k = o.settings.channels;
    if (examples.size() < 2) throw std::invalid_argument("training needs at least 2 examples");
    for (const auto& e : examples) check_recording(e, k, "an example");
    for (const auto& r : rejected) check_recording(r, k, "a rejected recording");
    if (!(o.margin >= 0) || !std::isfinite(o.margin)) throw std::invalid_argument("margin must be >= 0");

    std::vector<Recording> norm(examples.begin(), examples.end());
    for (auto& e : norm) {
        if (o.settings.normalisation == Normalisation::body_weight)
            for (std::size_t i = 0; i < e.size(); ++i)
                if (o.settings.weight_channels >> (i % k) & 1u)
                    e[i] = static_cast<float>(e[i] / o.settings.standing_weight);
        if (o.settings.normalisation == Normalisation::z_score) z_normalise(e, k, o.settings.flat_std);
    }
    Recording ref = norm[medoid(norm, k)];
    if (o.reference == Reference::dba) ref = dba(norm, k, ref, o.dba_iterations);

    TrainingResult res;
    res.reference.name = o.name;
    res.reference.channels = k;
    res.reference.values = ref;
    res.reference.options = o.match;
    res.reference.options.threshold = 1;   // placeholder for validation
    res.reference.normalisation = o.settings.normalisation;
    validate(res.reference);

    for (const auto& e : examples) {
        const auto c = costs_in(res.reference, o.settings, e);
        res.example_costs.push_back(c.empty() ? std::numeric_limits<double>::infinity()
                                              : *std::min_element(c.begin(), c.end()));
    }
    res.worst_example = *std::max_element(res.example_costs.begin(), res.example_costs.end());
    for (const auto& r : rejected)
        for (double c : costs_in(res.reference, o.settings, r)) res.best_rejected = std::min(res.best_rejected, c);
    if (!std::isfinite(res.worst_example))
        throw std::invalid_argument("an example never matched (too short for the length limits?)");

    double thr = res.worst_example * (1 + o.margin);
    if (std::isfinite(res.best_rejected)) {
        res.separable = res.worst_example < res.best_rejected;
        thr = std::min(thr, 0.5 * (res.worst_example + res.best_rejected));
    }
    res.reference.options.threshold = std::max(thr, 1e-9);
    return res;
}

}  // namespace niw::dtw
