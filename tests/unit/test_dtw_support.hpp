// Shared helpers for the DTW tests: a brute-force subsequence DTW (every start's full DTW
// computed directly) and random signals.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "niw/dtw/bank.hpp"
#include "niw/dtw/spring.hpp"

namespace niw::dtw::testing {

// cost[s][e] = DTW(x[s..e], y) with both ends anchored (inf when e < s), k channels,
// local cost sum_c |x - y|, steps of weight 1. In float, accumulated along each path in
// the path's order as SPRING does, so that integer-valued signals give exact equality.
inline std::vector<std::vector<double>> brute_force(std::span<const float> x, std::span<const float> y,
                                                    std::size_t k = 1)
{
    const std::size_t n = x.size() / k, m = y.size() / k;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<std::vector<double>> cost(n, std::vector<double>(n, inf));
    std::vector<double> prev(m), cur(m);
    for (std::size_t s = 0; s < n; ++s) {
        for (std::size_t e = s; e < n; ++e) {
            for (std::size_t i = 0; i < m; ++i) {
                double c = 0;
                for (std::size_t ch = 0; ch < k; ++ch) c += std::fabs(double(x[e * k + ch]) - y[i * k + ch]);
                double best;
                if (e == s) best = i == 0 ? 0 : cur[i - 1];
                else best = std::min({prev[i], i ? prev[i - 1] : inf, i ? cur[i - 1] : inf});
                cur[i] = best + c;
            }
            cost[s][e] = cur[m - 1];
            std::swap(prev, cur);
        }
    }
    return cost;
}

// Random integers in [lo, hi] as floats: every DTW sum is exact in float.
inline std::vector<float> random_ints(std::mt19937& rng, std::size_t n, int lo, int hi)
{
    std::uniform_int_distribution<int> u(lo, hi);
    std::vector<float> v(n);
    for (auto& f : v) f = static_cast<float>(u(rng));
    return v;
}

inline Template make_template(std::vector<float> values, double threshold, std::size_t channels = 1,
                              std::string name = "t")
{
    Template t;
    t.name = std::move(name);
    t.channels = channels;
    t.values = std::move(values);
    t.options.threshold = threshold;
    return t;
}

struct Reported {
    Match match;
    std::int64_t at;   // sample index at which it was reported (n for flush)
};

inline std::vector<Reported> run(SpringMatcher& sm, std::span<const float> x, std::size_t k = 1)
{
    std::vector<Reported> out;
    const std::size_t n = x.size() / k;
    for (std::size_t t = 0; t < n; ++t)
        if (auto m = sm.push(x.subspan(t * k, k))) out.push_back({*m, std::int64_t(t)});
    if (auto m = sm.flush()) out.push_back({*m, std::int64_t(n)});
    return out;
}

inline std::vector<Match> run(TemplateBank& bank, std::span<const float> x)
{
    std::vector<Match> out;
    const std::size_t k = bank.settings().channels, n = x.size() / k;
    for (std::size_t t = 0; t < n; ++t)
        for (const Match& m : bank.push(x.subspan(t * k, k))) out.push_back(m);
    for (const Match& m : bank.flush()) out.push_back(m);
    return out;
}

inline bool same(const Match& a, const Match& b)
{
    return a.template_index == b.template_index && a.start == b.start && a.end == b.end && a.cost == b.cost;
}

}  // namespace niw::dtw::testing
