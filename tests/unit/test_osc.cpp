// The OSC 1.0 writer (dsp/include/niw/io/osc.hpp) against the byte listings worked by
// hand in the OSC 1.0 specification's examples page, and its refusals.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "alloc_count.hpp"
#include "niw/io/osc.hpp"

using niw::io::OscWriter;

namespace {

std::vector<uint8_t> bytes_of(const OscWriter& w)
{
    auto b = w.bytes();
    return {b.begin(), b.end()};
}

}  // namespace

// OSC 1.0 examples: "/oscillator/4/frequency" with the float 440.0, a 32-byte message.
TEST(OscWriter, SpecExampleOneFloat)
{
    std::array<uint8_t, 64> buf{};
    OscWriter w(buf);
    w.begin_message("/oscillator/4/frequency", "f");
    w.add_float(440.0f);
    w.end_message();
    ASSERT_TRUE(w.ok());
    const std::vector<uint8_t> expected = {
        0x2f, 0x6f, 0x73, 0x63, 0x69, 0x6c, 0x6c, 0x61, 0x74, 0x6f, 0x72, 0x2f, 0x34, 0x2f, 0x66, 0x72,
        0x65, 0x71, 0x75, 0x65, 0x6e, 0x63, 0x79, 0x00, 0x2c, 0x66, 0x00, 0x00, 0x43, 0xdc, 0x00, 0x00,
    };
    EXPECT_EQ(bytes_of(w), expected);
}

// OSC 1.0 examples: "/foo" with 1000, -1, "hello", 1.234, 5.678, a 40-byte message.
TEST(OscWriter, SpecExampleMixedArguments)
{
    std::array<uint8_t, 64> buf{};
    OscWriter w(buf);
    w.begin_message("/foo", "iisff");
    w.add_int(1000);
    w.add_int(-1);
    w.add_string("hello");
    w.add_float(1.234f);
    w.add_float(5.678f);
    w.end_message();
    ASSERT_TRUE(w.ok());
    const std::vector<uint8_t> expected = {
        0x2f, 0x66, 0x6f, 0x6f, 0x00, 0x00, 0x00, 0x00, 0x2c, 0x69, 0x69, 0x73, 0x66, 0x66, 0x00, 0x00,
        0x00, 0x00, 0x03, 0xe8, 0xff, 0xff, 0xff, 0xff, 0x68, 0x65, 0x6c, 0x6c, 0x6f, 0x00, 0x00, 0x00,
        0x3f, 0x9d, 0xf3, 0xb6, 0x40, 0xb5, 0xb2, 0x2d,
    };
    EXPECT_EQ(bytes_of(w), expected);
}

// OSC 1.0 examples: "OSC" is four bytes (one NUL), "data" eight (a NUL and three of padding);
// the empty string is four NULs.
TEST(OscWriter, StringsAreTerminatedAndPaddedToFourBytes)
{
    std::array<uint8_t, 64> buf{};
    OscWriter w(buf);
    w.begin_message("/s", "sss");
    w.add_string("OSC");
    w.add_string("data");
    w.add_string("");
    w.end_message();
    ASSERT_TRUE(w.ok());
    const std::vector<uint8_t> expected = {
        '/', 's', 0, 0, ',', 's', 's', 's', 0, 0, 0, 0,  // ",sss" + NUL needs a second word
        'O', 'S', 'C', 0, 'd', 'a', 't', 'a', 0, 0, 0, 0, 0, 0, 0, 0,
    };
    EXPECT_EQ(bytes_of(w), expected);
}

// OSC 1.0: "No arguments" has the type tag string ",".
TEST(OscWriter, MessageWithoutArguments)
{
    std::array<uint8_t, 16> buf{};
    OscWriter w(buf);
    w.begin_message("/x", "");
    w.end_message();
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(bytes_of(w), (std::vector<uint8_t>{'/', 'x', 0, 0, ',', 0, 0, 0}));
}

TEST(OscWriter, IntegersAndFloatsAreBigEndianTwosComplementAndIeee754)
{
    std::array<uint8_t, 64> buf{};
    OscWriter w(buf);
    w.begin_message("/n", "iiff");
    w.add_int(INT32_MIN);
    w.add_int(0x01020304);
    w.add_float(-1.0f);
    w.add_float(0.15625f);  // 1.01b x 2^-3
    w.end_message();
    ASSERT_TRUE(w.ok());
    const std::vector<uint8_t> expected = {
        '/', 'n', 0, 0, ',', 'i', 'i', 'f', 'f', 0, 0, 0,
        0x80, 0x00, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04, 0xbf, 0x80, 0x00, 0x00, 0x3e, 0x20, 0x00, 0x00,
    };
    EXPECT_EQ(bytes_of(w), expected);
}

// OSC 1.0 bundles: "#bundle", a timetag (1 = immediately), then each element as an int32
// size followed by that many bytes of message.
TEST(OscWriter, BundleOfTwoMessages)
{
    std::array<uint8_t, 128> buf{};
    OscWriter w(buf);
    w.begin_bundle();
    w.begin_message("/oscillator/4/frequency", "f");
    w.add_float(440.0f);
    w.end_message();
    w.begin_message("/x", "i");
    w.add_int(7);
    w.end_message();
    w.end_bundle();
    ASSERT_TRUE(w.ok());
    std::vector<uint8_t> expected = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 32};
    const std::vector<uint8_t> first = {
        0x2f, 0x6f, 0x73, 0x63, 0x69, 0x6c, 0x6c, 0x61, 0x74, 0x6f, 0x72, 0x2f, 0x34, 0x2f, 0x66, 0x72,
        0x65, 0x71, 0x75, 0x65, 0x6e, 0x63, 0x79, 0x00, 0x2c, 0x66, 0x00, 0x00, 0x43, 0xdc, 0x00, 0x00,
    };
    expected.insert(expected.end(), first.begin(), first.end());
    const std::vector<uint8_t> second = {0, 0, 0, 12, '/', 'x', 0, 0, ',', 'i', 0, 0, 0, 0, 0, 7};
    expected.insert(expected.end(), second.begin(), second.end());
    EXPECT_EQ(bytes_of(w), expected);
}

TEST(OscWriter, EmptyBundleIsHeaderAndTimetag)
{
    std::array<uint8_t, 16> buf{};
    OscWriter w(buf);
    w.begin_bundle();
    w.end_bundle();
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(bytes_of(w), (std::vector<uint8_t>{'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1}));
}

// The simulator's frame message: 20 bytes of address, 148 of type tags (",i" + 144 "f" +
// NUL, padded), 4 + 576 of arguments.
TEST(OscWriter, FloorFrameMessageIs748BytesAndAllocatesNothing)
{
    std::array<uint8_t, 1024> buf{};
    const std::string tags = "i" + std::string(144, 'f');
    OscWriter w(buf);
    niw::test::AllocationCounter count;
    for (int frame = 0; frame < 3; ++frame) {
        w.clear();
        w.begin_message("/niw/floor/frame", tags);
        w.add_int(frame);
        for (int k = 0; k < 144; ++k) w.add_float(static_cast<float>(k));
        w.end_message();
    }
    EXPECT_EQ(count.allocations(), 0u);
    ASSERT_TRUE(w.ok());
    ASSERT_EQ(w.bytes().size(), 748u);
    const auto b = w.bytes();
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()), 16), "/niw/floor/frame");
    EXPECT_EQ(b[20], ',');
    EXPECT_EQ(b[21], 'i');
    EXPECT_EQ(b[22 + 143], 'f');
    EXPECT_EQ(b[22 + 144], 0);
    EXPECT_EQ(b[171], 2);  // the frame number, big-endian, at 168
    // The last float, 143.0f = 0x430f0000.
    EXPECT_EQ(b[744], 0x43);
    EXPECT_EQ(b[745], 0x0f);
}

// The type tags are read back from the buffer, not from the caller's string.
TEST(OscWriter, TypeTagsNeedNotOutliveBeginMessage)
{
    std::array<uint8_t, 64> buf{};
    OscWriter w(buf);
    {
        std::string tags = "if";
        w.begin_message("/t", tags);
        tags = "ss";
    }
    w.add_int(1);
    w.add_float(2.0f);
    w.end_message();
    EXPECT_TRUE(w.ok());
}

// Exactly the needed size succeeds; one byte less fails and nothing past the span is
// touched.
TEST(OscWriter, BufferTooSmallFailsWithoutOverflowing)
{
    constexpr std::size_t kNeed = 40;  // the "/foo" example
    for (std::size_t size : {kNeed, kNeed - 1, std::size_t{20}, std::size_t{3}, std::size_t{0}}) {
        std::array<uint8_t, 64> buf;
        buf.fill(0xAA);
        OscWriter w(std::span<uint8_t>(buf.data(), size));
        w.begin_message("/foo", "iisff");
        w.add_int(1000);
        w.add_int(-1);
        w.add_string("hello");
        w.add_float(1.234f);
        w.add_float(5.678f);
        w.end_message();
        EXPECT_EQ(w.ok(), size == kNeed) << size;
        if (!w.ok()) {
            EXPECT_TRUE(w.bytes().empty()) << size;
        }
        for (std::size_t k = size; k < buf.size(); ++k) ASSERT_EQ(buf[k], 0xAA) << size << " " << k;
    }
}

TEST(OscWriter, BundleTooSmallFails)
{
    std::array<uint8_t, 40> buf{};
    OscWriter w(buf);  // 16 of header + 4 of size + 32 of message do not fit in 40
    w.begin_bundle();
    w.begin_message("/oscillator/4/frequency", "f");
    w.add_float(440.0f);
    w.end_message();
    w.end_bundle();
    EXPECT_FALSE(w.ok());
}

// Each misuse makes ok() false and bytes() empty; clear() makes the writer usable again.
TEST(OscWriter, MisuseIsRefused)
{
    std::array<uint8_t, 256> buf{};
    OscWriter w(buf);
    auto refused = [&](const char* what, auto&& body) {
        w.clear();
        body();
        EXPECT_FALSE(w.ok()) << what;
        EXPECT_TRUE(w.bytes().empty()) << what;
    };
    refused("argument of the wrong type", [&] { w.begin_message("/a", "i"); w.add_float(1); w.end_message(); });
    refused("too few arguments", [&] { w.begin_message("/a", "ii"); w.add_int(1); w.end_message(); });
    refused("too many arguments", [&] { w.begin_message("/a", "i"); w.add_int(1); w.add_int(2); w.end_message(); });
    refused("argument outside a message", [&] { w.add_int(1); });
    refused("end without begin", [&] { w.end_message(); });
    refused("address without /", [&] { w.begin_message("a", ""); w.end_message(); });
    refused("empty address", [&] { w.begin_message("", ""); w.end_message(); });
    refused("NUL in the address", [&] { w.begin_message(std::string_view("/a\0b", 4), ""); w.end_message(); });
    refused("unsupported type tag", [&] { w.begin_message("/a", "d"); });
    refused("NUL inside a string argument",
            [&] { w.begin_message("/a", "s"); w.add_string(std::string_view("a\0b", 3)); w.end_message(); });
    refused("two top-level messages", [&] {
        w.begin_message("/a", "");
        w.end_message();
        w.begin_message("/b", "");
        w.end_message();
    });
    refused("message begun inside a message", [&] { w.begin_message("/a", "i"); w.begin_message("/b", ""); });
    refused("nested bundle", [&] { w.begin_bundle(); w.begin_bundle(); });
    refused("bundle after a message", [&] { w.begin_message("/a", ""); w.end_message(); w.begin_bundle(); });
    refused("end_bundle without a bundle", [&] { w.end_bundle(); });
    refused("end_bundle inside an open message", [&] { w.begin_bundle(); w.begin_message("/a", "i"); w.end_bundle(); });
    refused("message after the bundle ended", [&] {
        w.begin_bundle();
        w.end_bundle();
        w.begin_message("/a", "");
        w.end_message();
    });

    w.clear();
    w.begin_message("/ok", "i");
    w.add_int(5);
    w.end_message();
    EXPECT_TRUE(w.ok());
    EXPECT_EQ(w.bytes().size(), 12u);
}
