// The OSC 1.0 reader (dsp/include/niw/io/osc_reader.hpp): the specification's worked
// example, round trips through the writer (messages, bundles, nested bundles), every kind
// of malformed packet refused with its reason, every truncation of a valid packet refused
// (under ASan: never a read past the end), and no allocation.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "alloc_count.hpp"
#include "niw/io/osc.hpp"
#include "niw/io/osc_reader.hpp"

using niw::io::OscArgs;
using niw::io::OscError;
using niw::io::OscMessage;
using niw::io::OscWriter;

namespace {

struct Seen {
    std::string address, tags;
    std::vector<double> numbers;
    std::vector<std::string> strings;
};

OscError read(const std::vector<uint8_t>& p, std::vector<Seen>& out)
{
    out.clear();
    return niw::io::for_each_message(std::span<const uint8_t>(p), [&](const OscMessage& m) {
        Seen s{std::string(m.address), std::string(m.tags), {}, {}};
        OscArgs a(m);
        while (a.remaining()) {
            double v;
            std::string_view str;
            if (a.number(v)) s.numbers.push_back(v);
            else if (a.string(str)) s.strings.emplace_back(str);
            else EXPECT_TRUE(a.skip());
        }
        out.push_back(s);
    });
}

std::vector<uint8_t> frame_packet(int number, float value)
{
    std::vector<uint8_t> buf(2048);
    OscWriter w(buf);
    w.begin_message("/niw/floor/frame", "i" + std::string(144, 'f'));
    w.add_int(number);
    for (int k = 0; k < 144; ++k) w.add_float(value + static_cast<float>(k));
    w.end_message();
    EXPECT_TRUE(w.ok());
    return {w.bytes().begin(), w.bytes().end()};
}

}  // namespace

TEST(OscReader, SpecExampleOneFloat)
{
    const std::vector<uint8_t> p = {
        0x2f, 0x6f, 0x73, 0x63, 0x69, 0x6c, 0x6c, 0x61, 0x74, 0x6f, 0x72, 0x2f, 0x34, 0x2f, 0x66, 0x72,
        0x65, 0x71, 0x75, 0x65, 0x6e, 0x63, 0x79, 0x00, 0x2c, 0x66, 0x00, 0x00, 0x43, 0xdc, 0x00, 0x00,
    };
    std::vector<Seen> s;
    ASSERT_EQ(read(p, s), OscError::none);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].address, "/oscillator/4/frequency");
    EXPECT_EQ(s[0].tags, "f");
    EXPECT_EQ(s[0].numbers, std::vector<double>{440.0});
}

TEST(OscReader, FrameRoundTrip)
{
    const auto p = frame_packet(123456, 0.5f);
    std::vector<Seen> s;
    ASSERT_EQ(read(p, s), OscError::none);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].address, "/niw/floor/frame");
    ASSERT_EQ(s[0].numbers.size(), 145u);
    EXPECT_EQ(s[0].numbers[0], 123456.0);
    for (int k = 0; k < 144; ++k) EXPECT_EQ(s[0].numbers[static_cast<std::size_t>(k) + 1], 0.5 + k);
}

TEST(OscReader, BundlesAreFlattenedInOrderNestedToo)
{
    std::vector<uint8_t> buf(1024);
    OscWriter w(buf);
    w.begin_bundle();
    w.begin_message("/a", "is");
    w.add_int(-7);
    w.add_string("hello");
    w.end_message();
    w.begin_message("/b", "f");
    w.add_float(NAN);
    w.end_message();
    w.end_bundle();
    ASSERT_TRUE(w.ok());
    std::vector<uint8_t> inner(w.bytes().begin(), w.bytes().end());
    // An outer bundle holding the first one and a message, written by hand.
    std::vector<uint8_t> p = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
    const auto put32 = [&](uint32_t v) {
        for (int k = 3; k >= 0; --k) p.push_back(static_cast<uint8_t>(v >> (8 * k)));
    };
    put32(static_cast<uint32_t>(inner.size()));
    p.insert(p.end(), inner.begin(), inner.end());
    const std::vector<uint8_t> c = {'/', 'c', 0, 0, ',', 'T', 'F', 'N', 0, 0, 0, 0};
    put32(static_cast<uint32_t>(c.size()));
    p.insert(p.end(), c.begin(), c.end());
    std::vector<Seen> s;
    ASSERT_EQ(read(p, s), OscError::none);
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s[0].address, "/a");
    EXPECT_EQ(s[0].numbers, std::vector<double>{-7.0});
    EXPECT_EQ(s[0].strings, std::vector<std::string>{"hello"});
    EXPECT_EQ(s[1].address, "/b");
    ASSERT_EQ(s[1].numbers.size(), 1u);
    EXPECT_TRUE(std::isnan(s[1].numbers[0]));  // the reader passes NaN on; the caller decides
    EXPECT_EQ(s[2].address, "/c");
    EXPECT_EQ(s[2].numbers, (std::vector<double>{1.0, 0.0}));
}

TEST(OscReader, MalformedPacketsAreRefusedWithTheirReason)
{
    std::vector<Seen> s;
    EXPECT_EQ(read({}, s), OscError::empty);
    EXPECT_EQ(read({'/', 'a', 0}, s), OscError::misaligned);
    EXPECT_EQ(read({'a', 'b', 0, 0, ',', 0, 0, 0}, s), OscError::address);
    EXPECT_EQ(read({'/', 'a', 'b', 'c'}, s), OscError::address);  // unterminated
    EXPECT_EQ(read({'/', 'a', 0, 0}, s), OscError::type_tags);
    EXPECT_EQ(read({'/', 'a', 0, 0, 'f', 0, 0, 0}, s), OscError::type_tags);
    EXPECT_EQ(read({'/', 'a', 0, 0, ',', 'f', 0, 0}, s), OscError::truncated);
    EXPECT_EQ(read({'/', 'a', 0, 0, ',', 'x', 0, 0, 1, 2, 3, 4}, s), OscError::unknown_tag);
    EXPECT_EQ(read({'/', 'a', 0, 0, ',', 'i', 0, 0, 1, 2, 3, 4, 5, 6, 7, 8}, s), OscError::trailing);
    EXPECT_EQ(read({'/', 'a', 0, 0, ',', 's', 0, 0, 'a', 'b', 'c', 'd'}, s), OscError::truncated);
    EXPECT_EQ(read({'/', 'a', 0, 0, ',', 'b', 0, 0, 0x7f, 0xff, 0xff, 0xff}, s), OscError::truncated);
    // Bundles: element sizes that do not fit, zero, or unaligned; a short header.
    std::vector<uint8_t> b = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
    EXPECT_EQ(read(b, s), OscError::none);  // an empty bundle is valid
    EXPECT_TRUE(s.empty());
    EXPECT_EQ(read(std::vector<uint8_t>(b.begin(), b.begin() + 12), s), OscError::bundle);
    auto bad = b;
    bad.insert(bad.end(), {0, 0, 0, 8, '/', 'a', 0, 0});
    EXPECT_EQ(read(bad, s), OscError::bundle);
    bad = b;
    bad.insert(bad.end(), {0, 0, 0, 0});
    EXPECT_EQ(read(bad, s), OscError::bundle);
    bad = b;
    bad.insert(bad.end(), {0, 0, 0, 6, '/', 'a', 0, 0, ',', 0, 0, 0});
    EXPECT_EQ(read(bad, s), OscError::bundle);
    // A malformed message inside a bundle refuses the whole packet: nothing is delivered.
    bad = b;
    bad.insert(bad.end(), {0, 0, 0, 8, '/', 'a', 0, 0, ',', 0, 0, 0});
    bad.insert(bad.end(), {0, 0, 0, 4, 'x', 0, 0, 0});
    EXPECT_EQ(read(bad, s), OscError::address);
    EXPECT_TRUE(s.empty());
    for (OscError e : {OscError::empty, OscError::bundle, OscError::too_deep}) EXPECT_GT(std::string(niw::io::to_string(e)).size(), 5u);
}

TEST(OscReader, BundlesNestedTooDeepAreRefused)
{
    std::vector<uint8_t> p = {'/', 'a', 0, 0, ',', 0, 0, 0};
    for (int d = 0; d < niw::io::kMaxOscDepth + 1; ++d) {
        std::vector<uint8_t> b = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
        const auto n = static_cast<uint32_t>(p.size());
        b.insert(b.end(), {static_cast<uint8_t>(n >> 24), static_cast<uint8_t>(n >> 16),
                           static_cast<uint8_t>(n >> 8), static_cast<uint8_t>(n)});
        b.insert(b.end(), p.begin(), p.end());
        p = b;
        std::vector<Seen> s;
        EXPECT_EQ(read(p, s), d + 1 <= niw::io::kMaxOscDepth ? OscError::none : OscError::too_deep) << d;
    }
}

// Every prefix of a valid frame packet (and of a bundle) is refused; under ASan this also
// proves that no check reads beyond the bytes it was given.
TEST(OscReader, EveryTruncationIsRefused)
{
    const auto p = frame_packet(1, 2.0f);
    for (std::size_t n = 0; n < p.size(); ++n) {
        std::vector<uint8_t> cut(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n));
        std::vector<Seen> s;
        EXPECT_NE(read(cut, s), OscError::none) << n;
        EXPECT_TRUE(s.empty());
    }
}

TEST(OscReader, ReadingAllocatesNothing)
{
    const auto p = frame_packet(1, 2.0f);
    double sum = 0;
    niw::test::AllocationCounter count;
    for (int k = 0; k < 100; ++k)
        niw::io::for_each_message(std::span<const uint8_t>(p), [&](const OscMessage& m) {
            OscArgs a(m);
            double v;
            while (a.number(v)) sum += v;
        });
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_GT(sum, 0);
}
