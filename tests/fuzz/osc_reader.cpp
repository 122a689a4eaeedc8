// libFuzzer target for the OSC reader (niw/io/osc_reader.hpp), which the data server runs
// on every UDP packet: any bytes are either refused with a reason or parsed; a parsed
// message's arguments are read exactly to the end; and a message of only i, f and s
// arguments, written again with the OSC writer and read back, says the same.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "niw/io/osc.hpp"
#include "niw/io/osc_reader.hpp"

using namespace niw::io;

namespace {

[[noreturn]] void broken(const char* what)
{
    std::fprintf(stderr, "invariant broken: %s\n", what);
    std::abort();
}
#define CHECK(x) ((x) ? (void)0 : broken(#x))

void rewrite(const OscMessage& m, std::span<const uint8_t> original)
{
    for (char t : m.tags)
        if (t != 'i' && t != 'f' && t != 's') return;
    std::vector<uint8_t> buf(original.size() + 64);
    OscWriter w(buf);
    w.begin_message(m.address, m.tags);
    OscArgs a(m);
    for (char t : m.tags) {
        if (t == 's') {
            std::string_view s;
            CHECK(a.string(s));
            w.add_string(s);
        } else {
            double v;
            CHECK(a.number(v));
            if (t == 'i') w.add_int(static_cast<int32_t>(v));
            else {
                float f = static_cast<float>(v);
                w.add_float(f);
            }
        }
    }
    w.end_message();
    CHECK(a.remaining() == 0);
    CHECK(w.ok());
    // Read back, the rewritten message says the same (padding need not have been zeros
    // in the original, so the bytes may differ there).
    OscMessage again;
    CHECK(parse_message(w.bytes(), again) == OscError::none);
    CHECK(again.address == m.address && again.tags == m.tags);
    OscArgs x(m), y(again);
    for (char t : m.tags) {
        if (t == 's') {
            std::string_view s1, s2;
            CHECK(x.string(s1) && y.string(s2) && s1 == s2);
        } else {
            double v1, v2;
            CHECK(x.number(v1) && y.number(v2));
            CHECK(v1 == v2 || (v1 != v1 && v2 != v2));
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
    const std::span<const uint8_t> p(data, size);
    int messages = 0;
    const OscError e = for_each_message(p, [&](const OscMessage& m) {
        ++messages;
        CHECK(!m.address.empty() && m.address[0] == '/');
        OscArgs a(m);
        std::size_t n = 0;
        while (a.remaining()) {
            CHECK(a.skip());
            ++n;
        }
        CHECK(n == m.tags.size());
        CHECK(!a.skip());
        if (size < 4096) {
            OscMessage single;
            if (parse_message(p, single) == OscError::none) rewrite(single, p);
        }
    });
    if (e != OscError::none) CHECK(messages == 0);
    CHECK(std::strlen(to_string(e)) > 0);
    return 0;
}
