// Streaming subsequence DTW for weight gestures (seed section 2.2.2: the "continuous
// windowed DTW" that enters anywhere on the bottom edge and leaves anywhere on the top):
// the SPRING algorithm of Sakurai, Faloutsos and Yamamuro, "Stream monitoring under the
// time warping distance", ICDE 2007. One column of the star-padded time warping matrix
// per input sample, with the start position of each cell's best path: O(m) time and
// memory per sample for a template of m samples.
//
// What it computes (docs/formats.md, gesture templates: `niw dtw`): for every end sample e, the best
// over start samples s <= e of DTW(x[s..e], y) with local cost sum_c |x_t,c - y_i,c|
// (dependent DTW over k channels), steps (t-1,i), (t,i-1), (t-1,i-1) of weight 1, the
// whole template traversed. Matches are the SPRING rule's non-overlapping local optima
// of cost <= threshold: a candidate is reported once no live path that started at or
// before its end can still beat it, then every such path is dropped; flush() reports a
// candidate still pending when the input ends. Dropping is exact: the paper sets the
// cells of such paths to infinity, which also loses the paths from later starts that
// those cells had beaten; here the columns since the match's end are recomputed from a
// buffer of recent input (O(m) per buffered sample, once per match), so every reported
// cost is exactly the DTW of the reported subsequence. A candidate is reported at the
// latest report_delay(m) = max(4m, 64) samples after its end, however long a live path
// lingers (the buffer's length). Ties between predecessor cells go to
// (t,i-1), then (t-1,i-1), then (t-1,i).
//
// Options (MatchOptions). max_stretch R: a path is cut at any cell where the input
// samples it has used, n, and the template samples it has covered, p, leave
// p / R <= n <= R p, so no stretch of the gesture from its start is faster or slower
// than R; max_length cuts a path longer than that many input samples; min_length refuses
// shorter matches. Cuts act on each cell's best path (as SPRING keeps one path per
// cell), so with limits the cost is the best among the paths SPRING keeps.
// Input samples with a NaN or infinity are skipped (counted; indices still advance, so
// start and end are positions in the input as given).
//
// SpringMatcher is the plain one-template implementation; TemplateBank (bank.hpp) runs
// many templates at once with SIMD and gives the same results.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "niw/dtw/normalise.hpp"
#include "niw/dtw/template.hpp"

namespace niw::dtw {

struct Match {
    std::size_t template_index = 0;   // in the bank (0 for a SpringMatcher)
    std::int64_t start = 0;           // first input sample, 0-based, inclusive
    std::int64_t end = 0;             // last input sample, inclusive
    double cost = 0;                  // the DTW cost of x[start..end] against the template

    std::int64_t length() const { return end - start + 1; }
};

class SpringMatcher {
public:
    // Throws std::invalid_argument (validate(t), validate(settings), channels differ).
    explicit SpringMatcher(const Template& t, const StreamSettings& settings = {});

    // One k-channel frame (frame.size() == channels). Returns the match it lets the SPRING
    // rule report, if any. Allocates nothing.
    std::optional<Match> push(std::span<const float> frame);
    std::optional<Match> push(float x) { return push(std::span<const float>(&x, 1)); }
    // Reports the pending candidate, if any, and drops the paths it overlaps.
    std::optional<Match> flush();
    // Forgets the stream (the sample index restarts at 0).
    void reset();

    std::int64_t samples() const { return t_; }
    std::uint64_t skipped() const { return skipped_; }
    const Template& reference() const { return tmpl_; }   // as matched (z-normalised if so)

private:
    void column(const float* x, int64_t t);
    void restart_after_match();
    Match report();

    Template tmpl_;
    StreamSettings settings_;
    std::size_t m_, k_;
    std::vector<float> d_;       // D(t, 1..m)
    std::vector<int64_t> s_;     // start of each cell's path
    std::vector<int64_t> lo_, hi_;   // allowed age t - s per row
    std::vector<float> x_;       // the normalised frame
    std::vector<float> ring_;    // the last report_delay(m) normalised frames
    std::vector<int64_t> ring_t_;
    std::size_t slot_ = 0, stored_ = 0;
    std::unique_ptr<ZNormaliser> z_;
    std::int64_t t_ = 0;
    std::uint64_t skipped_ = 0;
    bool pending_ = false;
    float dmin_ = 0;
    std::int64_t ts_ = 0, te_ = 0;
};

std::size_t report_delay(std::size_t m);

// The age bounds a template's options put on each of its rows (0-based row i covers
// p = i + 1 template samples): age = t - start must lie in [lo, hi].
void age_bounds(const MatchOptions& o, std::size_t m, std::vector<int64_t>& lo, std::vector<int64_t>& hi);
bool constrained(const MatchOptions& o);

}  // namespace niw::dtw
