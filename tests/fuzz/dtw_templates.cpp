// libFuzzer target for template CSV (niw/dtw/template.hpp), which [niw/dtw] and `niw dtw`
// read from users' files: any text is either refused with a one-line std::invalid_argument
// or parsed into finite values, a whole number of samples within the limits; a parsed
// template that validates matches a short stream in a bank without trouble, and written
// back and read again it is the same template.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "niw/dtw/bank.hpp"
#include "niw/dtw/template.hpp"

using namespace niw::dtw;

namespace {

[[noreturn]] void broken(const char* what)
{
    std::fprintf(stderr, "invariant broken: %s\n", what);
    std::abort();
}
#define CHECK(x) ((x) ? (void)0 : broken(#x))

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    Template t;
    try {
        t = parse_template_csv(text, "f.csv");
    } catch (const std::invalid_argument& e) {
        CHECK(std::strchr(e.what(), '\n') == nullptr);
        return 0;
    }
    CHECK(t.channels >= 1 && t.channels <= kMaxChannels);
    CHECK(!t.values.empty() && t.values.size() % t.channels == 0);
    CHECK(t.length() <= kMaxTemplateLength);
    for (float v : t.values) CHECK(std::isfinite(v));
    if (t.options.threshold == 0) t.options.threshold = 1;
    try {
        validate(t);
    } catch (const std::invalid_argument& e) {
        CHECK(std::strchr(e.what(), '\n') == nullptr);
        return 0;
    }
    const Template u = parse_template_csv(format_template_csv(t), "again");
    CHECK(u.values == t.values && u.channels == t.channels);
    CHECK(u.options.min_length == t.options.min_length && u.options.max_length == t.options.max_length);
    if (t.length() <= 512) {
        TemplateBank bank(StreamSettings{.channels = t.channels});
        bank.add(t);
        std::vector<float> frame(t.channels);
        for (int i = 0; i < 64; ++i) {
            for (std::size_t c = 0; c < t.channels; ++c) frame[c] = t.values[(std::size_t(i) % t.length()) * t.channels + c];
            for (const Match& m : bank.push(frame)) CHECK(m.start <= m.end && m.cost <= t.options.threshold);
        }
        bank.flush();
    }
    return 0;
}
