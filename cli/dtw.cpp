// niw dtw: weight-gesture spotting on a recorded stream with the streaming SPRING matcher
// (docs/formats.md, the command line; seed section 2.2.2), and niw dtw train: templates
// and thresholds from recorded examples. The matching and training are in
// dsp/include/niw/dtw/ (bank.hpp, training.hpp); this file reads and writes CSV.
#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "niw/dtw/bank.hpp"
#include "niw/dtw/normalise.hpp"
#include "niw/dtw/template.hpp"
#include "niw/dtw/training.hpp"
#include "niw/io/text.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char* const kHelp = R"(usage: niw dtw --template T.csv [--template U.csv ...] [--threshold E] [options] SIGNAL.csv

Spots the templates in a signal with the SPRING streaming subsequence DTW (Sakurai,
Faloutsos and Yamamuro, ICDE 2007) and writes one CSV row per match:
  template,start,end,cost
template is the template's 0-based position on the command line; start and end are the
first and last sample of the match (0-based, inclusive); cost is its DTW cost.

Without normalisation the cost is exactly: local cost |x_t - y_i| (summed over the
channels of a multichannel signal), steps (t-1,i), (t,i-1), (t-1,i-1) of weight 1, the
whole template traversed, free start and end in the signal. Matches do not overlap: one
is reported once no live path that started at or before its end can still beat it
(the SPRING rule), and a match still pending when the input ends is reported then.

Files (CSV, one header line optional):
  SIGNAL.csv     mono: one value per line (header `value`); k channels: one row of k
                 comma-separated values per sample. `-` reads stdin. A value that is
                 nan or inf is skipped (counted; indices keep counting).
  T.csv          a template in the same layout (same number of channels as the signal),
                 optionally with a settings comment written by niw dtw train:
                 # niw-dtw name=crouch threshold=0.8 normalisation=body_weight ...

Options:
  --template T.csv     a template (repeat for several; matched together on one pass)
  --threshold E        report matches costing at most E (> 0), for every template;
                       default: each template's own threshold from its settings comment
  --normalise MODE     none, body-weight or z (default: the templates' own, from their
                       settings comment; none for a plain template)
                         body-weight: the signal is divided by the standing weight
                                      (templates are then in body weights)
                         z:           each candidate is z-normalised over the last
                                      template-length samples (NSPRING), the template
                                      once; flat stretches divide by --flat (1e-3)
  --weight N           body-weight: the standing weight in the signal's unit (newtons
                       for the floor's total force); default: estimated from the first
                       still stretch of the signal (--still samples whose standard
                       deviation is within --still-tolerance of their mean)
  --still N            samples of that stretch (default 50)
  --still-tolerance X  relative standard deviation still counted as still (default 0.08)
  --flat X             z: the smallest standard deviation used (default 0.001)
  --max-stretch R      warping limit: no part of a match from its start runs more than R
                       times faster or slower than the template (R >= 1; 0 = none)
  --reported           a fifth column `at`: the sample (0-based) whose arrival reported the
                       match (the SPRING rule's decision time; the signal's length for
                       matches reported at its end)
  --min-length N       refuse matches shorter than N samples
  --max-length N       cut paths longer than N samples (0 = none)
                       (these three override the templates' own settings)
  --kernel K           auto, scalar, sse2 or avx2 (default auto; all give the same rows)
  -o OUT.csv           write the matches there (default stdout)

At the end one line on stderr: samples, templates, matches, skipped samples, and the
standing weight used.

See also: niw dtw train --help (make templates from examples).
)";

const char* const kTrainHelp = R"(usage: niw dtw train --example E1.csv --example E2.csv ... [--reject R.csv ...] [options] -o T.csv

Makes a template from recorded examples of one gesture: the reference waveform (the
examples' medoid under DTW, or their DTW barycentre average) and its acceptance
threshold, and writes it as template CSV with its settings comment, ready for niw dtw
and [niw/dtw]:
  # niw-dtw name=NAME threshold=E normalisation=... max_stretch=... ...
The threshold is the worst example's cost x (1 + margin), lowered to halfway between
that cost and the best cost in the rejected recordings when those come closer. Costs
are those of the real streaming matcher run over each recording.

Files: the same layout as niw dtw's signals (one value per line with an optional header
`value`, or one row of k comma-separated values per sample). Each example holds one
performance of the gesture, best with a little standing still before and after it.

Options:
  --example E.csv      an example (at least 2; repeat)
  --reject R.csv       a recording of what must not match: walking, standing, shifting
                       weight (repeat; optional but it sets a safer threshold)
  --method M           medoid or dba (default medoid)
  --dba-iterations N   rounds of barycentre averaging (default 10)
  --name NAME          the template's name (default: OUT's file name without .csv)
  --normalise MODE     none, body-weight or z (default none): how the template will be
                       matched, and so how the examples are normalised
  --weight N           body-weight: the examples' standing weight; default: each
                       example's own, estimated from its first still stretch (so
                       examples by several people train one template)
  --reject-weight N    body-weight: the rejected recordings' standing weight (default:
                       --weight, else estimated like the examples')
  --still N            samples of a still stretch (default 50)
  --still-tolerance X  relative standard deviation still counted as still (default 0.08)
  --flat X             z: the smallest standard deviation used (default 0.001)
  --margin X           threshold margin over the worst example (default 0.25)
  --max-stretch R      warping limit stored with the template (default 0 = none)
  --min-length N       shortest match stored with the template (default 1)
  --max-length N       longest match stored with the template (default 0 = none)
  -o T.csv             the template (default stdout)

On stderr: each example's cost, the worst, the best rejected cost, the threshold, and a
warning if some rejected stretch costs less than some example (not separable).
)";

// A signal or a recording read from CSV: k channels, sample-major.
struct Signal {
    std::size_t channels = 0;
    std::vector<float> values;
    std::size_t samples() const { return channels ? values.size() / channels : 0; }
};

std::string read_all(const std::string& path)
{
    std::FILE* f = open_input(path);
    std::string text;
    char buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    const bool bad = std::ferror(f);
    close_file(f);
    if (bad) throw UsageError{"cannot read '" + path + "'"};
    return text;
}

// One value per line or k comma-separated values per line; `#` comments and blank lines
// skipped; a first row that is not numeric is the header. Non-finite values are kept
// (the matcher skips and counts them).
Signal read_signal(const std::string& path, std::size_t max_channels = dtw::kMaxChannels)
{
    const std::string text = read_all(path);
    const std::string who = path == "-" ? "stdin" : path;
    Signal s;
    io::LineReader lines(text);
    std::string_view line;
    std::vector<std::string_view> fields(max_channels + 1);
    bool first = true;
    while (lines.next(line)) {
        line = io::trim(line);
        if (line.empty() || line[0] == '#') continue;
        const std::size_t n = io::split(line, ',', fields);
        if (n > max_channels)
            throw UsageError{who + " line " + std::to_string(lines.number()) + ": " + std::to_string(n) +
                             " fields, over the limit of " + std::to_string(max_channels) + " channels"};
        double v = 0;
        bool numeric = true;
        for (std::size_t i = 0; i < n && numeric; ++i) numeric = io::parse_double(fields[i], v);
        if (first) {
            first = false;
            s.channels = n;
            if (!numeric) continue;  // the header
        }
        if (n != s.channels)
            throw UsageError{who + " line " + std::to_string(lines.number()) + ": " + std::to_string(n) +
                             " fields, expected " + std::to_string(s.channels)};
        for (std::size_t i = 0; i < n; ++i) {
            if (!io::parse_double(fields[i], v))
                throw UsageError{who + " line " + std::to_string(lines.number()) + ": '" + io::printable(fields[i]) +
                                 "' is not a number"};
            s.values.push_back(static_cast<float>(v));
        }
    }
    if (s.values.empty()) throw UsageError{who + ": no samples"};
    return s;
}

dtw::Normalisation parse_normalisation(const std::string& v)
{
    if (v == "none") return dtw::Normalisation::none;
    if (v == "body-weight" || v == "body_weight") return dtw::Normalisation::body_weight;
    if (v == "z" || v == "z-score" || v == "z_score") return dtw::Normalisation::z_score;
    throw UsageError{"--normalise: '" + io::printable(v) + "' is not none, body-weight or z"};
}

struct Still {
    std::size_t window = 50;
    double tolerance = 0.08;
};

// The standing weight from the first still stretch of a signal (the sum of its channels
// per sample); throws UsageError naming the file when it never stands still.
double standing_weight(const Signal& s, const Still& still, const std::string& who)
{
    dtw::StandingWeightEstimator est(still.window, still.tolerance);
    const std::size_t k = s.channels;
    for (std::size_t i = 0; i + k <= s.values.size() && !est.ready(); i += k) {
        double sum = 0;
        for (std::size_t c = 0; c < k; ++c) sum += s.values[i + c];
        est.push(static_cast<float>(sum));
    }
    if (!est.ready())
        throw UsageError{who + ": no still stretch of " + std::to_string(still.window) +
                         " samples to estimate the standing weight from (give --weight N)"};
    return est.weight();
}

double positive(std::string_view opt, const std::string& v)
{
    const double x = parse_number(opt, v);
    if (!(x > 0) || !std::isfinite(x)) throw UsageError{std::string(opt) + " must be a finite number > 0, not '" + v + "'"};
    return x;
}

std::size_t count(std::string_view opt, const std::string& v, long lo)
{
    const long x = parse_integer(opt, v);
    if (x < lo) throw UsageError{std::string(opt) + " must be >= " + std::to_string(lo) + ", not '" + v + "'"};
    return static_cast<std::size_t>(x);
}

dtw::Kernel parse_kernel(const std::string& v)
{
    if (v == "auto") return dtw::Kernel::automatic;
    if (v == "scalar") return dtw::Kernel::scalar;
    if (v == "sse2") return dtw::Kernel::sse2;
    if (v == "avx2") return dtw::Kernel::avx2;
    throw UsageError{"--kernel: '" + io::printable(v) + "' is not auto, scalar, sse2 or avx2"};
}

// Options shared by both verbs.
struct Common {
    Still still;
    double flat = 1e-3;
    std::optional<double> max_stretch;
    std::optional<std::size_t> min_length, max_length;
    std::string out;
};

bool take_common(int argc, char** argv, int& i, Common& c)
{
    std::string v;
    if (take_option(argc, argv, i, "--still", v)) {
        c.still.window = count("--still", v, 2);
    } else if (take_option(argc, argv, i, "--still-tolerance", v)) {
        c.still.tolerance = positive("--still-tolerance", v);
    } else if (take_option(argc, argv, i, "--flat", v)) {
        c.flat = positive("--flat", v);
    } else if (take_option(argc, argv, i, "--max-stretch", v)) {
        c.max_stretch = parse_number("--max-stretch", v);
        if (!std::isfinite(*c.max_stretch) || (*c.max_stretch != 0 && !(*c.max_stretch >= 1)))
            throw UsageError{"--max-stretch must be 0 (none) or >= 1, not '" + v + "'"};
    } else if (take_option(argc, argv, i, "--min-length", v)) {
        c.min_length = count("--min-length", v, 1);
    } else if (take_option(argc, argv, i, "--max-length", v)) {
        c.max_length = count("--max-length", v, 0);
    } else if (take_option(argc, argv, i, "-o", v)) {
        c.out = v;
    } else {
        return false;
    }
    return true;
}

void apply(const Common& c, dtw::MatchOptions& o)
{
    if (c.max_stretch) o.max_stretch = *c.max_stretch;
    if (c.min_length) o.min_length = *c.min_length;
    if (c.max_length) o.max_length = *c.max_length;
}

std::string format_cost(double cost)
{
    // Costs are accumulated in float: the shortest text that reads back as that float.
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(cost) + 0.0f);
    return std::string(buf, r.ptr);
}

void write_or_fail(std::FILE* f, const std::string& s)
{
    if (std::fwrite(s.data(), 1, s.size(), f) != s.size())
        throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
}

void finish(std::FILE* f)
{
    const bool bad = std::fflush(f) != 0 || std::ferror(f);
    close_file(f);
    if (bad) throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
}

}  // namespace

int dtw_match(int argc, char** argv)
{
    if (help_requested(argc, argv, kHelp)) return 0;
    std::vector<std::string> template_paths;
    std::optional<double> threshold, weight;
    std::optional<dtw::Normalisation> normalisation;
    dtw::Kernel kernel = dtw::Kernel::automatic;
    Common c;
    std::string in;
    bool have_in = false;
    bool reported = false;  // a column `at`: the sample at which each match was reported
    for (int i = 1; i < argc; ++i) {
        std::string v;
        if (take_option(argc, argv, i, "--template", v)) {
            template_paths.push_back(v);
        } else if (take_option(argc, argv, i, "--threshold", v)) {
            threshold = parse_number("--threshold", v);
            if (!(*threshold > 0) || !std::isfinite(*threshold))
                throw UsageError{"--threshold must be a finite number > 0, not '" + v + "'"};
        } else if (take_option(argc, argv, i, "--normalise", v) || take_option(argc, argv, i, "--normalize", v)) {
            normalisation = parse_normalisation(v);
        } else if (take_option(argc, argv, i, "--weight", v)) {
            weight = positive("--weight", v);
        } else if (take_option(argc, argv, i, "--kernel", v)) {
            kernel = parse_kernel(v);
        } else if (std::string_view(argv[i]) == "--reported") {
            reported = true;
        } else if (take_common(argc, argv, i, c)) {
        } else {
            take_input("dtw", argv[i], in, have_in);
        }
    }
    if (template_paths.empty()) throw UsageError{"no --template given (niw dtw --help)"};
    if (!have_in) throw UsageError{"no signal given (a file, or - for stdin)"};

    std::vector<dtw::Template> templates;
    for (std::size_t n = 0; n < template_paths.size(); ++n) {
        const std::string& p = template_paths[n];
        if (p == "-" && in == "-") throw UsageError{"the template and the signal cannot both be stdin"};
        dtw::Template t;
        try {
            t = dtw::parse_template_csv(read_all(p), p == "-" ? "stdin" : p);
            if (threshold) t.options.threshold = *threshold;
            apply(c, t.options);
            if (t.options.threshold == 0 && !threshold)
                throw std::invalid_argument("no threshold: give --threshold E (or train it with niw dtw train)");
            dtw::validate(t);
        } catch (const std::invalid_argument& e) {
            const std::string what = e.what();
            throw UsageError{what.rfind(p, 0) == 0 ? what : p + ": " + what};
        }
        templates.push_back(std::move(t));
    }
    if (!normalisation) {
        normalisation = templates[0].normalisation;
        for (std::size_t n = 1; n < templates.size(); ++n)
            if (templates[n].normalisation != *normalisation)
                throw UsageError{"the templates were made for different normalisations (" +
                                 std::string(dtw::to_string(*normalisation)) + ", " +
                                 dtw::to_string(templates[n].normalisation) + "): give --normalise"};
    }

    const Signal signal = read_signal(in);
    for (std::size_t n = 0; n < templates.size(); ++n)
        if (templates[n].channels != signal.channels)
            throw UsageError{template_paths[n] + " has " + std::to_string(templates[n].channels) +
                             " channel(s), the signal " + std::to_string(signal.channels)};

    dtw::StreamSettings settings;
    settings.channels = signal.channels;
    settings.normalisation = *normalisation;
    settings.flat_std = c.flat;
    if (settings.normalisation == dtw::Normalisation::body_weight)
        settings.standing_weight = weight ? *weight : standing_weight(signal, c.still, in == "-" ? "stdin" : in);

    std::FILE* out = open_output(c.out);
    std::size_t matches = 0;
    std::uint64_t skipped = 0;
    try {
        dtw::TemplateBank bank(settings, kernel);
        bank.set_templates(templates);
        std::string text = reported ? "template,start,end,cost,at\n" : "template,start,end,cost\n";
        std::int64_t at = 0;  // the sample whose push reported the match; n at the end
        auto put = [&](std::span<const dtw::Match> ms) {
            for (const dtw::Match& m : ms) {
                text += std::to_string(m.template_index) + ',' + std::to_string(m.start) + ',' +
                        std::to_string(m.end) + ',' + format_cost(m.cost);
                if (reported) text += ',' + std::to_string(at);
                text += '\n';
                ++matches;
            }
            if (text.size() > (1 << 16)) {
                write_or_fail(out, text);
                text.clear();
            }
        };
        const std::size_t k = signal.channels;
        for (std::size_t i = 0; i + k <= signal.values.size(); i += k) {
            at = static_cast<std::int64_t>(i / k);
            put(bank.push(std::span<const float>(signal.values.data() + i, k)));
        }
        at = bank.samples();
        put(bank.flush());
        write_or_fail(out, text);
        skipped = bank.skipped();
    } catch (const std::invalid_argument& e) {
        close_file(out);
        throw UsageError{e.what()};
    }
    finish(out);
    std::fprintf(stderr, "niw dtw: samples=%zu templates=%zu matches=%zu skipped=%llu normalisation=%s", signal.samples(),
                 templates.size(), matches, static_cast<unsigned long long>(skipped), dtw::to_string(*normalisation));
    if (settings.normalisation == dtw::Normalisation::body_weight)
        std::fprintf(stderr, " weight=%.6g%s", settings.standing_weight, weight ? "" : " (estimated)");
    std::fprintf(stderr, "\n");
    return 0;
}

int dtw_train(int argc, char** argv)
{
    if (help_requested(argc, argv, kTrainHelp)) return 0;
    std::vector<std::string> example_paths, reject_paths;
    std::optional<double> weight, reject_weight;
    dtw::TrainingOptions t;
    Common c;
    for (int i = 1; i < argc; ++i) {
        std::string v;
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--example", v)) {
            example_paths.push_back(v);
        } else if (take_option(argc, argv, i, "--reject", v)) {
            reject_paths.push_back(v);
        } else if (take_option(argc, argv, i, "--method", v)) {
            if (v == "medoid") t.reference = dtw::Reference::medoid;
            else if (v == "dba") t.reference = dtw::Reference::dba;
            else throw UsageError{"--method: '" + io::printable(v) + "' is not medoid or dba"};
        } else if (take_option(argc, argv, i, "--dba-iterations", v)) {
            t.dba_iterations = static_cast<int>(std::min<std::size_t>(count("--dba-iterations", v, 1), 1000));
        } else if (take_option(argc, argv, i, "--name", v)) {
            t.name = v;
        } else if (take_option(argc, argv, i, "--normalise", v) || take_option(argc, argv, i, "--normalize", v)) {
            t.settings.normalisation = parse_normalisation(v);
        } else if (take_option(argc, argv, i, "--weight", v)) {
            weight = positive("--weight", v);
        } else if (take_option(argc, argv, i, "--reject-weight", v)) {
            reject_weight = positive("--reject-weight", v);
        } else if (take_option(argc, argv, i, "--margin", v)) {
            t.margin = parse_number("--margin", v);
            if (!(t.margin >= 0) || !std::isfinite(t.margin)) throw UsageError{"--margin must be >= 0, not '" + v + "'"};
        } else if (take_common(argc, argv, i, c)) {
        } else {
            throw UsageError{"unknown option or stray argument '" + io::printable(a) + "' (niw dtw train --help)"};
        }
    }
    if (example_paths.size() < 2) throw UsageError{"training needs at least 2 --example files"};
    if (t.name.empty()) {
        std::string base = c.out.empty() || c.out == "-" ? "gesture" : c.out;
        if (auto slash = base.rfind('/'); slash != std::string::npos) base = base.substr(slash + 1);
        if (base.size() > 4 && base.compare(base.size() - 4, 4, ".csv") == 0) base.resize(base.size() - 4);
        t.name = base;
    }
    for (char ch : t.name)
        if (ch == ' ' || ch == '=' || ch == ',' || static_cast<unsigned char>(ch) < 0x20)
            throw UsageError{"--name: '" + io::printable(t.name) + "' may not hold spaces, '=' or ','"};

    // Each recording is divided by its own standing weight here (so examples by people of
    // different weights train one template); the core then trains in body weights.
    const bool body = t.settings.normalisation == dtw::Normalisation::body_weight;
    auto load = [&](const std::vector<std::string>& paths, std::optional<double> w, std::vector<double>* weights) {
        std::vector<dtw::Recording> out;
        for (const std::string& p : paths) {
            Signal s = read_signal(p);
            if (!out.empty() && s.channels != t.settings.channels)
                throw UsageError{p + " has " + std::to_string(s.channels) + " channel(s), the others " +
                                 std::to_string(t.settings.channels)};
            t.settings.channels = s.channels;
            for (float v : s.values)
                if (!std::isfinite(v)) throw UsageError{p + ": holds a value that is not a finite number"};
            if (body) {
                const double sw = w ? *w : standing_weight(s, c.still, p);
                for (float& v : s.values) v = static_cast<float>(v / sw);
                if (weights) weights->push_back(sw);
            }
            out.push_back(std::move(s.values));
        }
        return out;
    };
    std::vector<double> weights;
    const auto examples = load(example_paths, weight, &weights);
    const std::size_t k = t.settings.channels;
    std::vector<dtw::Recording> rejected;
    if (!reject_paths.empty()) {
        const std::size_t k_examples = k;
        rejected = load(reject_paths, reject_weight ? reject_weight : weight, nullptr);
        if (t.settings.channels != k_examples) throw UsageError{"the rejected recordings' channels differ from the examples'"};
    }
    if (body) t.settings.standing_weight = 1.0;  // already divided
    t.settings.flat_std = c.flat;
    apply(c, t.match);

    dtw::TrainingResult r;
    try {
        r = dtw::train(examples, rejected, t);
    } catch (const std::invalid_argument& e) {
        throw UsageError{e.what()};
    }
    std::FILE* out = open_output(c.out);
    write_or_fail(out, dtw::format_template_csv(r.reference));
    finish(out);

    std::fprintf(stderr, "niw dtw train: %s: %zu examples, %zu samples x %zu channel(s), method %s, normalisation %s\n",
                 t.name.c_str(), examples.size(), r.reference.length(), k,
                 t.reference == dtw::Reference::dba ? "dba" : "medoid", dtw::to_string(t.settings.normalisation));
    for (std::size_t n = 0; n < r.example_costs.size(); ++n) {
        std::fprintf(stderr, "  example %s: cost %.6g", example_paths[n].c_str(), r.example_costs[n]);
        if (body && !weights.empty()) std::fprintf(stderr, " (standing weight %.6g)", weights[n]);
        std::fprintf(stderr, "\n");
    }
    std::fprintf(stderr, "  worst example %.6g, best rejected %.6g, threshold %.6g%s\n", r.worst_example,
                 r.best_rejected, r.reference.options.threshold,
                 r.separable ? "" : "  WARNING: not separable (a rejected stretch costs less than an example)");
    return 0;
}

}  // namespace niw::cli
