// Many weight-gesture templates matched on one stream at once (seed section 2.2.2: "a
// number of reference force waveforms"): the SPRING matcher of spring.hpp with the
// templates side by side in SIMD lanes, so one input sample updates one column of every
// template with vector instructions. Templates are grouped by length into blocks of
// B lanes (1 scalar, 8 SSE2, 16 AVX2), end-aligned with star padding so that templates
// of different lengths share a block; AVX2 is chosen at run time when the CPU has it.
// Every kernel computes the same operations in the same order: results are identical
// to a SpringMatcher per template, whichever kernel runs.
//
// Set-up (add, set_templates, remove, set_options, set_settings) may allocate and throws
// std::invalid_argument with a one-line reason on bad input, leaving the bank as it was;
// a change of templates or settings restarts matching (the sample index keeps counting).
// push() and flush() allocate nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "niw/dtw/normalise.hpp"
#include "niw/dtw/spring.hpp"
#include "niw/dtw/template.hpp"

namespace niw::dtw {

enum class Kernel { automatic, scalar, sse2, avx2 };
const char* to_string(Kernel k);
bool avx2_available();

class TemplateBank {
public:
    // Throws std::invalid_argument for bad settings, or Kernel::avx2 on a CPU without it.
    explicit TemplateBank(const StreamSettings& settings = {}, Kernel kernel = Kernel::automatic);
    ~TemplateBank();
    TemplateBank(TemplateBank&&) noexcept;
    TemplateBank& operator=(TemplateBank&&) noexcept;

    // Adds a template; returns its index (templates keep their order).
    std::size_t add(const Template& t);
    // Replaces every template, all or nothing.
    void set_templates(std::span<const Template> templates);
    void remove(std::size_t index);
    void clear();
    void set_options(std::size_t index, const MatchOptions& options);
    void set_threshold(std::size_t index, double threshold);
    void set_settings(const StreamSettings& settings);
    void set_kernel(Kernel kernel);
    // body_weight: a new standing weight (> 0, finite; else std::invalid_argument) that
    // takes effect with the next sample, without a restart and without allocating (for a
    // weight estimated from the stream as it goes).
    void set_standing_weight(double weight);

    std::size_t size() const { return templates_.size(); }
    const Template& at(std::size_t index) const { return templates_.at(index); }
    const StreamSettings& settings() const { return settings_; }
    Kernel kernel() const;            // the kernel in use (never automatic)
    std::size_t cells_per_sample() const;   // sum of template lengths

    // One k-channel frame; the matches it completes, in template order (at most one per
    // template), valid until the next call. A frame with a NaN or infinity is skipped and
    // counted. Throws std::invalid_argument if frame.size() != channels.
    std::span<const Match> push(std::span<const float> frame);
    std::span<const Match> push(float x) { return push(std::span<const float>(&x, 1)); }
    // The candidates still pending, reported (end of input).
    std::span<const Match> flush();
    // Forgets the stream: sample index 0, no paths.
    void reset();

    std::int64_t samples() const { return t_; }
    std::uint64_t skipped() const { return skipped_; }

private:
    struct Impl;
    void rebuild(std::vector<Template> templates, const StreamSettings& settings, Kernel kernel);

    std::vector<Template> templates_;     // as given
    StreamSettings settings_;
    Kernel requested_;
    std::unique_ptr<Impl> impl_;
    std::int64_t t_ = 0;
    std::uint64_t skipped_ = 0;
};

}  // namespace niw::dtw
