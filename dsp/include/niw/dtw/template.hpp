// Reference waveforms for the weight-gesture spotter (seed section 2.2.2): a template is
// a named sequence of k-channel samples with its acceptance threshold and its matching
// options, validated once here so that the streaming matchers never see a bad one, and
// read from and written to CSV (docs/formats.md, the command line: one value per line, an optional
// header `value`).
//
// Template CSV. Blank lines are skipped, fields are separated by commas and trimmed.
//   # niw-dtw name=crouch threshold=0.8 max_stretch=2 min_length=20 max_length=0
//   value                    (mono; for k channels a header of k names, e.g. ch0,ch1,ch2)
//   0.98
//   ...
// Lines starting with `#` are comments; a comment starting `# niw-dtw` carries
// key=value settings (name, threshold, max_stretch, min_length, max_length,
// normalisation; unknown keys are refused). The header line is optional: a first row
// that is not numeric is taken as the header and must have one field per channel. Every
// data row has the same number of fields (the channel count, 1 to kMaxChannels); values
// must be finite.
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace niw::dtw {

// Buffer limits: a template of up to kMaxTemplateLength samples (20 s at 800 Hz, 3 min
// of floor frames at 100 Hz) and kMaxChannels channels.
inline constexpr std::size_t kMaxTemplateLength = 16384;
inline constexpr std::size_t kMaxChannels = 16;

// How a stream is normalised before matching (the templates are in the same units).
enum class Normalisation {
    none,         // raw values: exactly docs/formats.md, the command line
    body_weight,  // divided by the standing weight (the template is in body weights)
    z_score,      // streaming z-normalisation of the candidate (NSPRING-style)
};
const char* to_string(Normalisation n);
// Throws std::invalid_argument for an unknown name ("none", "body_weight" or
// "bodyweight", "z" or "z_score").
Normalisation normalisation_from_string(std::string_view s);

struct MatchOptions {
    double threshold = 0;         // a match costs at most this; must be > 0 and finite
    double max_stretch = 0;       // warping limit R >= 1 (0: none); see spring.hpp
    std::size_t min_length = 1;   // shortest match, in input samples
    std::size_t max_length = 0;   // longest match, in input samples (0: no limit)
};

struct Template {
    std::string name;
    std::size_t channels = 1;
    std::vector<float> values;    // length() * channels, sample-major (x0c0, x0c1, ...)
    MatchOptions options;
    Normalisation normalisation = Normalisation::none;  // what the values are in

    std::size_t length() const { return channels ? values.size() / channels : 0; }
    float at(std::size_t i, std::size_t c) const { return values[i * channels + c]; }
};

// Throws std::invalid_argument with a one-line reason if `t` cannot be matched: no
// samples, longer than kMaxTemplateLength, 0 or more than kMaxChannels channels, values
// not a whole number of samples, a non-finite value, a threshold <= 0 or not finite,
// max_stretch neither 0 nor >= 1, min_length > max_length.
void validate(const Template& t);
void validate(const MatchOptions& o);

// Parses template CSV text (format above). `source` names the text in messages. Throws
// std::invalid_argument("SOURCE line N: reason"). A file without a threshold gets
// threshold 0, which validate() refuses: the caller supplies one (niw dtw --threshold).
Template parse_template_csv(std::string_view text, const std::string& source = "template");
Template load_template_csv(const std::string& path);

// The text save_template_csv writes: the settings comment, the header, one row per sample
// (values printed with enough digits to read back exactly).
std::string format_template_csv(const Template& t);
void save_template_csv(const Template& t, const std::string& path);

}  // namespace niw::dtw
