// The shoe stream decoder (dsp/include/niw/fsr/decoder.hpp): exact round trips through
// wire.h, every single-bit flip / lost / inserted byte around a frame, exact counters,
// long corrupted streams against expectations built from the protocol, ASCII edge cases,
// and no heap allocation per byte.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "alloc_count.hpp"
#include "niw/fsr/decoder.hpp"

using niw::fsr::DecoderStats;
using niw::fsr::Frame;
using niw::fsr::Protocol;
using niw::fsr::StreamDecoder;
using Bytes = std::vector<uint8_t>;

namespace {

bool operator==(const Frame& a, const Frame& b) { return a.code == b.code; }

Frame frame(uint16_t a, uint16_t b, uint16_t c, uint16_t d) { return Frame{{a, b, c, d}}; }

void append(Bytes& out, const Frame& f)
{
    for (uint8_t ch = 0; ch < 4; ++ch) {
        out.push_back(niw_fsr_byte0(ch, f.code[ch]));
        out.push_back(niw_fsr_byte1(f.code[ch]));
    }
}

Bytes encode(const std::vector<Frame>& frames)
{
    Bytes out;
    for (const Frame& f : frames) append(out, f);
    return out;
}

Bytes ascii(const std::string& s) { return Bytes(s.begin(), s.end()); }

std::vector<Frame> random_frames(std::size_t n, uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> code(0, 1023);
    std::vector<Frame> v(n);
    for (Frame& f : v)
        for (auto& c : f.code) c = static_cast<uint16_t>(code(rng));
    return v;
}

struct Decoded {
    std::vector<Frame> frames;
    DecoderStats stats;
};

enum class Feed { bytewise, span, chunks };

// Feeds the whole stream, then flush(), as a program reading a file would.
Decoded decode(const Bytes& bytes, Protocol p, Feed feed = Feed::span)
{
    StreamDecoder d(p);
    Decoded r;
    Frame f;
    auto keep = [&](const Frame& g) { r.frames.push_back(g); };
    if (feed == Feed::bytewise) {
        for (uint8_t b : bytes)
            if (d.push(b, f)) r.frames.push_back(f);
    } else if (feed == Feed::span) {
        d.push(std::span<const uint8_t>(bytes), keep);
    } else {
        std::mt19937 rng(7);
        std::uniform_int_distribution<std::size_t> len(0, 40);
        for (std::size_t i = 0; i < bytes.size();) {
            const std::size_t n = std::min(len(rng), bytes.size() - i);
            d.push(std::span<const uint8_t>(bytes.data() + i, n), keep);
            i += n;
        }
    }
    if (d.flush(f)) r.frames.push_back(f);
    r.stats = d.stats();
    return r;
}

void expect_stats(const DecoderStats& s, uint64_t bytes, uint64_t frames, uint64_t dropped,
                  uint64_t parity, uint64_t resyncs, uint64_t bad_lines = 0)
{
    EXPECT_EQ(s.bytes, bytes);
    EXPECT_EQ(s.frames, frames);
    EXPECT_EQ(s.dropped_bytes, dropped);
    EXPECT_EQ(s.parity_errors, parity);
    EXPECT_EQ(s.resyncs, resyncs);
    EXPECT_EQ(s.bad_lines, bad_lines);
}

// The binary rule of decoder.hpp written as plainly as possible, over the whole buffer:
// a frame starts at i when bytes i..i+7 are S0 D0 .. S3 D3 with good parity and byte
// i+8 is a sync byte or the end. Everything else is dropped.
struct Reference {
    std::vector<Frame> frames;
    std::vector<std::size_t> offsets;
    DecoderStats stats;
};

bool sample_ok(const Bytes& b, std::size_t i, int channel)
{
    const uint8_t s = b[i], d = b[i + 1];
    if (!(s & 0x80) || (d & 0x80) || ((s >> 4) & 7) != channel) return false;
    const uint16_t v = static_cast<uint16_t>(((s & 7) << 7) | d);
    return niw_fsr_parity(static_cast<uint8_t>(channel), v) == ((s >> 3) & 1);
}

Reference reference_binary(const Bytes& b)
{
    Reference r;
    r.stats.bytes = b.size();
    std::vector<bool> used(b.size(), false);
    for (std::size_t i = 0; i < b.size();) {
        bool ok = i + 8 <= b.size() && (i + 8 == b.size() || (b[i + 8] & 0x80));
        for (int c = 0; ok && c < 4; ++c) ok = sample_ok(b, i + 2 * c, c);
        if (!ok) {
            ++i;
            continue;
        }
        Frame f;
        for (int c = 0; c < 4; ++c)
            f.code[c] = static_cast<uint16_t>(((b[i + 2 * c] & 7) << 7) | b[i + 2 * c + 1]);
        r.frames.push_back(f);
        r.offsets.push_back(i);
        for (int k = 0; k < 8; ++k) used[i + k] = true;
        i += 8;
    }
    r.stats.frames = r.frames.size();
    for (std::size_t i = 0; i < b.size(); ++i) {
        if (used[i]) continue;
        ++r.stats.dropped_bytes;
        if (i == 0 || used[i - 1]) ++r.stats.resyncs;
    }
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
        const uint8_t s = b[i], d = b[i + 1];
        if (!(s & 0x80) || (d & 0x80)) continue;
        const uint16_t v = static_cast<uint16_t>(((s & 7) << 7) | d);
        if (niw_fsr_parity((s >> 4) & 7, v) != ((s >> 3) & 1)) ++r.stats.parity_errors;
    }
    return r;
}

void expect_same_stats(const DecoderStats& a, const DecoderStats& b)
{
    EXPECT_EQ(a.bytes, b.bytes);
    EXPECT_EQ(a.frames, b.frames);
    EXPECT_EQ(a.dropped_bytes, b.dropped_bytes);
    EXPECT_EQ(a.parity_errors, b.parity_errors);
    EXPECT_EQ(a.resyncs, b.resyncs);
    EXPECT_EQ(a.bad_lines, b.bad_lines);
}

bool parity_fails(uint8_t s, uint8_t d)
{
    const uint16_t v = static_cast<uint16_t>(((s & 7) << 7) | (d & 0x7F));
    return niw_fsr_parity((s >> 4) & 7, v) != ((s >> 3) & 1);
}

}  // namespace

TEST(FsrDecoder, ProtocolNames)
{
    EXPECT_EQ(niw::fsr::parse_protocol("binary"), Protocol::binary);
    EXPECT_EQ(niw::fsr::parse_protocol("ascii"), Protocol::ascii);
    EXPECT_FALSE(niw::fsr::parse_protocol("Binary").has_value());
    EXPECT_FALSE(niw::fsr::parse_protocol("").has_value());
    EXPECT_EQ(niw::fsr::to_string(Protocol::binary), "binary");
    EXPECT_EQ(niw::fsr::to_string(Protocol::ascii), "ascii");
}

TEST(FsrDecoder, RoundTripIsExactWhicheverWayBytesArrive)
{
    const auto frames = random_frames(5000, 1);
    const Bytes bytes = encode(frames);
    for (Feed feed : {Feed::bytewise, Feed::span, Feed::chunks}) {
        const Decoded r = decode(bytes, Protocol::binary, feed);
        ASSERT_EQ(r.frames.size(), frames.size());
        for (std::size_t i = 0; i < frames.size(); ++i) ASSERT_TRUE(r.frames[i] == frames[i]) << i;
        expect_stats(r.stats, bytes.size(), frames.size(), 0, 0, 0);
    }
}

TEST(FsrDecoder, EveryCodeOnEveryChannel)
{
    std::vector<Frame> frames;
    for (uint16_t c = 0; c <= 1023; ++c)
        frames.push_back(frame(c, static_cast<uint16_t>(1023 - c), static_cast<uint16_t>((c * 7) % 1024),
                               static_cast<uint16_t>((c * 389) % 1024)));
    const Decoded r = decode(encode(frames), Protocol::binary);
    ASSERT_EQ(r.frames.size(), frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(r.frames[i] == frames[i]) << i;
}

TEST(FsrDecoder, LastFrameIsHeldUntilTheNextSyncByteOrFlush)
{
    const Frame a = frame(1, 2, 3, 1023), b = frame(0, 512, 77, 900);
    Bytes bytes = encode({a, b});
    StreamDecoder d;
    Frame f;
    for (int i = 0; i < 8; ++i) EXPECT_FALSE(d.push(bytes[static_cast<std::size_t>(i)], f)) << i;
    EXPECT_EQ(d.stats().frames, 0u);
    ASSERT_TRUE(d.push(bytes[8], f));  // b's first byte confirms a
    EXPECT_TRUE(f == a);
    for (std::size_t i = 9; i < 16; ++i) EXPECT_FALSE(d.push(bytes[i], f)) << i;
    ASSERT_TRUE(d.flush(f));
    EXPECT_TRUE(f == b);
    EXPECT_FALSE(d.flush(f));
    expect_stats(d.stats(), 16, 2, 0, 0, 0);
}

TEST(FsrDecoder, DataByteAfterTheLastFrameRejectsIt)
{
    Bytes bytes = encode({frame(5, 6, 7, 8)});
    bytes.push_back(0x15);
    const Decoded r = decode(bytes, Protocol::binary);
    EXPECT_TRUE(r.frames.empty());
    expect_stats(r.stats, 9, 0, 9, 0, 1);
}

// Frames A B C; one bit of B flipped. B is never delivered, C always is, A too unless
// the flip clears B's first sync bit (A then loses its confirmation).
TEST(FsrDecoder, EverySingleBitFlipOfAFrameIsDetected)
{
    const Frame a = frame(100, 200, 300, 400), b = frame(1023, 0, 341, 682), c = frame(9, 99, 999, 5);
    for (int bit = 0; bit < 64; ++bit) {
        for (Feed feed : {Feed::bytewise, Feed::span}) {
            Bytes bytes = encode({a, b, c});
            bytes[8 + bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
            const Decoded r = decode(bytes, Protocol::binary, feed);
            const bool a_lost = bit == 7;  // byte 0 of B, bit 7
            std::vector<Frame> want;
            if (!a_lost) want.push_back(a);
            want.push_back(c);
            ASSERT_EQ(r.frames.size(), want.size()) << "bit " << bit;
            for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(r.frames[i] == want[i]) << bit;
            const uint64_t parity = (bit % 8 == 7) ? 0 : 1;  // bit 7 changes framing, not parity
            expect_stats(r.stats, 24, want.size(), 24 - 8 * want.size(), parity, 1);
        }
    }
}

TEST(FsrDecoder, EveryDroppedByteOfAFrameIsDetected)
{
    const Frame a = frame(100, 200, 300, 400), b = frame(1023, 0, 341, 682), c = frame(9, 99, 999, 5);
    for (int pos = 0; pos < 8; ++pos) {
        Bytes bytes = encode({a, b, c});
        bytes.erase(bytes.begin() + 8 + pos);
        const Decoded r = decode(bytes, Protocol::binary);
        std::vector<Frame> want;
        if (pos != 0) want.push_back(a);  // losing B's first byte leaves A unconfirmed
        want.push_back(c);
        ASSERT_EQ(r.frames.size(), want.size()) << pos;
        for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(r.frames[i] == want[i]) << pos;
        expect_stats(r.stats, 23, want.size(), 23 - 8 * want.size(), 0, 1);
    }
}

// Every byte value inserted at every place in and around B (before B's byte q, q = 0..8;
// q = 8 is between B and C).
TEST(FsrDecoder, EveryInsertedByteIsDetectedOrHarmless)
{
    const Frame a = frame(100, 200, 300, 400), b = frame(1023, 0, 341, 682), c = frame(9, 99, 999, 5);
    const Bytes clean = encode({a, b, c});
    int false_frames = 0;
    for (int q = 0; q <= 8; ++q) {
        for (int x = 0; x < 256; ++x) {
            Bytes bytes = clean;
            const auto X = static_cast<uint8_t>(x);
            bytes.insert(bytes.begin() + 8 + q, X);
            const Decoded r = decode(bytes, Protocol::binary);
            const bool sync = X & 0x80;
            std::vector<Frame> want;
            uint64_t parity = 0;
            if (q > 0 || sync) want.push_back(a);  // A needs a sync byte after it
            if (q == 0 || (q == 8 && sync)) want.push_back(b);
            if (q % 2 == 1) {
                // After B's sync byte k: X pairs with it (data) or with B's data byte (sync).
                const uint8_t s = clean[static_cast<std::size_t>(8 + q - 1)];
                const uint8_t d = clean[static_cast<std::size_t>(8 + q)];
                parity = sync ? parity_fails(X, d) : parity_fails(s, X);
                // The protocol's blind spot: a channel-0 sync byte right after S0 whose
                // parity fits D0 starts a frame of its own.
                if (q == 1 && sync && ((X >> 4) & 7) == 0 && !parity_fails(X, d)) {
                    Frame f = b;
                    f.code[0] = static_cast<uint16_t>(((X & 7) << 7) | d);
                    want.push_back(f);
                    ++false_frames;
                }
            }
            want.push_back(c);
            ASSERT_EQ(r.frames.size(), want.size()) << "q " << q << " x " << x;
            for (std::size_t i = 0; i < want.size(); ++i)
                EXPECT_TRUE(r.frames[i] == want[i]) << "q " << q << " x " << x;
            expect_stats(r.stats, 25, want.size(), 25 - 8 * want.size(), parity, 1);
        }
    }
    EXPECT_EQ(false_frames, 8);  // 16 channel-0 sync bytes, half with fitting parity
}

TEST(FsrDecoder, CountersOnConstructedStreams)
{
    const Frame a = frame(1, 2, 3, 4), b = frame(1000, 900, 800, 700);
    const Bytes fa = encode({a}), fb = encode({b});
    {  // joined mid-frame: the tail of a frame, then two frames
        Bytes s(fa.begin() + 5, fa.end());
        s.insert(s.end(), fa.begin(), fa.end());
        s.insert(s.end(), fb.begin(), fb.end());
        const Decoded r = decode(s, Protocol::binary);
        ASSERT_EQ(r.frames.size(), 2u);
        EXPECT_TRUE(r.frames[0] == a);
        EXPECT_TRUE(r.frames[1] == b);
        expect_stats(r.stats, 19, 2, 3, 0, 1);
    }
    {  // out of sync, a stray channel-2 sample with bad parity still counts
        Bytes s = fa;
        s.push_back(static_cast<uint8_t>(niw_fsr_byte0(2, 5) ^ 0x08));
        s.push_back(niw_fsr_byte1(5));
        s.push_back(0x00);
        s.insert(s.end(), fb.begin(), fb.end());
        const Decoded r = decode(s, Protocol::binary);
        ASSERT_EQ(r.frames.size(), 2u);
        expect_stats(r.stats, 19, 2, 3, 1, 1);
    }
    {  // two separate gaps are two resyncs; sync bytes (which confirm) between frames
        Bytes s = {0x01, 0xFF};
        s.insert(s.end(), fa.begin(), fa.end());
        s.insert(s.end(), {0xC0, 0xC0});
        s.insert(s.end(), fb.begin(), fb.end());
        s.insert(s.end(), fa.begin(), fa.end());
        const Decoded r = decode(s, Protocol::binary);
        ASSERT_EQ(r.frames.size(), 3u);
        expect_stats(r.stats, 28, 3, 4, 0, 2);
    }
    {  // but a data byte after a frame takes the frame with it
        Bytes s = fa;
        s.insert(s.end(), {0x01, 0x02});
        s.insert(s.end(), fb.begin(), fb.end());
        const Decoded r = decode(s, Protocol::binary);
        ASSERT_EQ(r.frames.size(), 1u);
        EXPECT_TRUE(r.frames[0] == b);
        expect_stats(r.stats, 18, 1, 10, 0, 1);
    }
    {  // a frame cut short at the end is dropped by flush
        Bytes s = fa;
        s.insert(s.end(), fb.begin(), fb.begin() + 5);
        const Decoded r = decode(s, Protocol::binary);
        ASSERT_EQ(r.frames.size(), 1u);
        expect_stats(r.stats, 13, 1, 5, 0, 1);
    }
    {  // channels out of order: 0 1 3 2 is no frame
        Bytes s;
        for (uint8_t ch : {0, 1, 3, 2}) {
            s.push_back(niw_fsr_byte0(ch, 10));
            s.push_back(niw_fsr_byte1(10));
        }
        s.insert(s.end(), fa.begin(), fa.end());
        const Decoded r = decode(s, Protocol::binary);
        ASSERT_EQ(r.frames.size(), 1u);
        expect_stats(r.stats, 16, 1, 8, 0, 1);
    }
}

TEST(FsrDecoder, ResyncAndProtocolSwitchDropThePartialFrame)
{
    const Bytes fa = encode({frame(1, 2, 3, 4)});
    StreamDecoder d;
    Frame f;
    for (std::size_t i = 0; i < 5; ++i) d.push(fa[i], f);
    d.resync();
    EXPECT_EQ(d.stats().dropped_bytes, 5u);
    EXPECT_EQ(d.stats().resyncs, 1u);
    for (uint8_t x : fa) d.push(x, f);
    d.set_protocol(Protocol::binary);  // unchanged: keeps the held frame
    ASSERT_TRUE(d.flush(f));
    for (uint8_t x : fa) d.push(x, f);
    d.set_protocol(Protocol::ascii);  // the held frame was not confirmed: dropped
    EXPECT_EQ(d.protocol(), Protocol::ascii);
    EXPECT_EQ(d.stats().dropped_bytes, 13u);
    EXPECT_EQ(d.stats().frames, 1u);
    for (uint8_t x : ascii("12 0 1023 7\n")) d.push(x, f);
    EXPECT_TRUE(f == frame(12, 0, 1023, 7));
    d.reset_stats();
    EXPECT_EQ(d.stats().bytes, 0u);
    EXPECT_EQ(d.stats().frames, 0u);
}

// A callback that switches protocol mid-span sees the same as byte-by-byte pushing.
TEST(FsrDecoder, SpanPushStopsAtEachFrameSoCallbacksCanSwitchProtocol)
{
    Bytes s = encode({frame(1, 2, 3, 4), frame(5, 6, 7, 8)});
    const Bytes tail = ascii("9 10 11 12\n");
    s.insert(s.end(), tail.begin(), tail.end());
    StreamDecoder d;
    std::vector<Frame> got;
    d.push(std::span<const uint8_t>(s), [&](const Frame& f) {
        got.push_back(f);
        d.set_protocol(Protocol::ascii);
    });
    // Frame 1 arrives with frame 2's first byte, which the switch drops; as ASCII the
    // rest of frame 2 is one bad line that runs up to the newline of "9 10 11 12\n".
    ASSERT_EQ(got.size(), 1u);
    EXPECT_TRUE(got[0] == frame(1, 2, 3, 4));
    EXPECT_EQ(d.stats().bad_lines, 1u);
    EXPECT_EQ(d.stats().frames, 1u);
    EXPECT_EQ(d.stats().dropped_bytes, 1u + 7u + 11u);
}

// Whatever on_frame does to the decoder (switch protocol, resync, flush, read counters),
// span pushing sees exactly what byte-by-byte pushing sees.
TEST(FsrDecoder, SpanPushMatchesBytewiseWhenCallbacksActOnTheDecoder)
{
    const auto frames = random_frames(10000, 12);
    Bytes s = encode(frames);
    std::mt19937 rng(13);
    for (std::size_t i = 0; i < s.size(); i += 1 + rng() % 200) s[i] ^= static_cast<uint8_t>(1u << (rng() % 8));
    for (std::size_t i = 0; i < s.size(); i += 1 + rng() % 300) {  // some ASCII lines too
        const Bytes line = ascii("\n1 2 3 4\n");
        s.insert(s.begin() + static_cast<long>(i), line.begin(), line.end());
    }
    struct Seen {
        Frame f;
        DecoderStats stats;
    };
    auto act = [](StreamDecoder& d, std::size_t k) {
        switch (k % 7) {
        case 1: d.set_protocol(d.protocol() == Protocol::binary ? Protocol::ascii : Protocol::binary); break;
        case 3: d.resync(); break;
        case 5: {
            Frame g;
            d.flush(g);
            break;
        }
        default: break;
        }
    };
    auto same = [](const std::vector<Seen>& a, const std::vector<Seen>& b) {
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            ASSERT_TRUE(a[i].f == b[i].f) << i;
            expect_same_stats(a[i].stats, b[i].stats);
        }
    };
    std::vector<Seen> bytewise, span;
    {
        StreamDecoder d;
        Frame f;
        for (uint8_t b : s)
            if (d.push(b, f)) {
                bytewise.push_back({f, d.stats()});
                act(d, bytewise.size());
            }
    }
    {
        StreamDecoder d;
        d.push(std::span<const uint8_t>(s), [&](const Frame& f) {
            span.push_back({f, d.stats()});
            act(d, span.size());
        });
        same(bytewise, span);
        expect_same_stats(d.stats(), [&] {
            StreamDecoder e;
            Frame f;
            std::size_t k = 0;
            for (uint8_t b : s)
                if (e.push(b, f)) act(e, ++k);
            return e.stats();
        }());
    }
    EXPECT_GT(bytewise.size(), 800u);
}

// ~1% of bytes hit by flips, drops and insertions anywhere (events may overlap): the
// decoder agrees exactly with the plain reference, and every frame that arrived intact
// (its 8 bytes untouched, followed by a sync byte or the end) is decoded exactly.
TEST(FsrDecoder, LongCorruptedStreamMatchesReferenceAndKeepsIntactFrames)
{
    const auto frames = random_frames(100000, 2);
    const Bytes clean = encode(frames);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> kind(0, 2), bit(0, 7), byte(0, 255);
    Bytes s;
    std::vector<bool> touched(frames.size(), false);
    std::vector<std::size_t> start(frames.size());  // output offset of each frame's byte 0
    std::vector<long> origin;  // per output byte: its unmodified source byte, or -1
    for (std::size_t j = 0; j < clean.size(); ++j) {
        const std::size_t fi = j / 8;
        if (j % 8 == 0) start[fi] = s.size();
        if (u(rng) < 0.01) {
            switch (kind(rng)) {
            case 0:
                s.push_back(static_cast<uint8_t>(clean[j] ^ (1u << bit(rng))));
                origin.push_back(-1);
                touched[fi] = true;
                continue;
            case 1:
                touched[fi] = true;
                continue;
            default:
                s.push_back(static_cast<uint8_t>(byte(rng)));
                origin.push_back(-1);
                if (j % 8 == 0) start[fi] = s.size();
                else touched[fi] = true;
                break;
            }
        }
        s.push_back(clean[j]);
        origin.push_back(static_cast<long>(j));
    }
    std::vector<Frame> intact;
    for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        if (touched[fi]) continue;
        const std::size_t next = start[fi] + 8;
        if (next == s.size() || (s[next] & 0x80)) intact.push_back(frames[fi]);
    }
    const Reference ref = reference_binary(s);
    for (Feed feed : {Feed::bytewise, Feed::span, Feed::chunks}) {
        const Decoded r = decode(s, Protocol::binary, feed);
        ASSERT_EQ(r.frames.size(), ref.frames.size());
        for (std::size_t i = 0; i < ref.frames.size(); ++i) ASSERT_TRUE(r.frames[i] == ref.frames[i]) << i;
        expect_same_stats(r.stats, ref.stats);
        EXPECT_EQ(r.stats.bytes, 8 * r.stats.frames + r.stats.dropped_bytes);
        // Intact frames form a subsequence of the output, in order.
        std::size_t k = 0;
        for (const Frame& f : r.frames)
            if (k < intact.size() && f == intact[k]) ++k;
        EXPECT_EQ(k, intact.size());
    }
    // Every delivered frame made only of untouched bytes is one of the intact frames: the
    // decoder never assembles a frame out of misaligned clean data. The others each
    // contain a corrupted byte (several events in one sample, or the blind spot).
    std::size_t clean_windows = 0;
    for (std::size_t o : ref.offsets) {
        bool pristine = origin[o] >= 0 && origin[o] % 8 == 0;
        for (std::size_t k = 1; pristine && k < 8; ++k) pristine = origin[o + k] == origin[o] + static_cast<long>(k);
        clean_windows += pristine;
    }
    EXPECT_EQ(clean_windows, intact.size());
    std::printf("corrupted stream: %zu frames, %zu intact, %zu delivered, %zu from corrupted bytes\n",
                frames.size(), intact.size(), ref.frames.size(), ref.frames.size() - clean_windows);
    EXPECT_GT(ref.stats.parity_errors, 100u);
    EXPECT_GT(intact.size(), frames.size() * 85 / 100);
}

// Spaced events (at least 3 frames apart, about 1% of bytes): each one's effect follows
// from the protocol alone, so the whole output and every counter are known exactly.
// With NIW_CORRUPT_STREAM_DIR set, also writes the stream and the expectations for
// tests/e2e/corrupt_stream.sh.
TEST(FsrDecoder, SpacedCorruptionGivesExactlyThePredictedFramesAndCounters)
{
    const auto frames = random_frames(60000, 4);
    const Bytes clean = encode(frames);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> kind(0, 2), bit(0, 7), byte(0, 255);
    std::vector<int> lost(frames.size(), 0);
    std::vector<Frame> replaced(frames);
    uint64_t parity = 0, events = 0;
    Bytes s;
    std::size_t next_allowed = 0;
    auto lose = [&](std::size_t fi) { lost[fi] = 1; };
    for (std::size_t j = 0; j < clean.size(); ++j) {
        const std::size_t fi = j / 8, q = j % 8;
        if (j >= next_allowed && u(rng) < 0.012) {
            next_allowed = j + 24;
            ++events;
            const int k = kind(rng);
            if (k == 0) {  // flip
                const int b = bit(rng);
                s.push_back(static_cast<uint8_t>(clean[j] ^ (1u << b)));
                lose(fi);
                if (q == 0 && b == 7 && fi > 0) lose(fi - 1);
                if (b != 7) ++parity;
                continue;
            }
            if (k == 1) {  // drop
                lose(fi);
                if (q == 0 && fi > 0) lose(fi - 1);
                continue;
            }
            const auto X = static_cast<uint8_t>(byte(rng));  // insert X before byte j
            const bool sync = X & 0x80;
            s.push_back(X);
            if (q == 0) {
                if (!sync && fi > 0) lose(fi - 1);
            } else {
                lose(fi);
                if (q % 2 == 1) {
                    const bool bad = sync ? parity_fails(X, clean[j]) : parity_fails(clean[j - 1], X);
                    parity += bad;
                    if (q == 1 && sync && ((X >> 4) & 7) == 0 && !bad) {
                        lost[fi] = 0;
                        replaced[fi].code[0] = static_cast<uint16_t>(((X & 7) << 7) | clean[j]);
                    }
                }
            }
        }
        s.push_back(clean[j]);
    }
    std::vector<Frame> want;
    for (std::size_t fi = 0; fi < frames.size(); ++fi)
        if (!lost[fi]) want.push_back(replaced[fi]);

    for (Feed feed : {Feed::bytewise, Feed::span, Feed::chunks}) {
        const Decoded r = decode(s, Protocol::binary, feed);
        ASSERT_EQ(r.frames.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i) ASSERT_TRUE(r.frames[i] == want[i]) << i;
        expect_stats(r.stats, s.size(), want.size(), s.size() - 8 * want.size(), parity, events);
    }
    EXPECT_GT(events, s.size() / 200);  // about 1% of bytes, as asked
    const double rate = static_cast<double>(events) / static_cast<double>(s.size());
    EXPECT_GT(rate, 0.005);
    EXPECT_LT(rate, 0.02);

    if (const char* dir = std::getenv("NIW_CORRUPT_STREAM_DIR")) {
        const std::string d = dir;
        FILE* f = std::fopen((d + "/stream.bin").c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fwrite(s.data(), 1, s.size(), f);
        std::fclose(f);
        f = std::fopen((d + "/expected.csv").c_str(), "w");
        ASSERT_NE(f, nullptr);
        std::fprintf(f, "ch0,ch1,ch2,ch3\n");
        for (const Frame& w : want)
            std::fprintf(f, "%u,%u,%u,%u\n", w.code[0], w.code[1], w.code[2], w.code[3]);
        std::fclose(f);
        f = std::fopen((d + "/expected_counters.txt").c_str(), "w");
        ASSERT_NE(f, nullptr);
        std::fprintf(f, "frames %zu, bytes %zu, dropped bytes %zu, parity errors %llu, bad lines 0, resyncs %llu\n",
                     want.size(), s.size(), s.size() - 8 * want.size(),
                     static_cast<unsigned long long>(parity), static_cast<unsigned long long>(events));
        std::fclose(f);
    }
}

TEST(FsrDecoder, FeedingBytesNeverAllocates)
{
    const auto frames = random_frames(20000, 6);
    Bytes bin = encode(frames);
    std::mt19937 rng(8);
    for (std::size_t i = 0; i < bin.size(); i += 97) bin[i] ^= static_cast<uint8_t>(1u << (rng() % 8));
    Bytes asc;
    for (const Frame& f : frames) {
        char line[32];
        std::snprintf(line, sizeof line, "%u %u %u %u\r\n", f.code[0], f.code[1], f.code[2], f.code[3]);
        for (const char* p = line; *p; ++p) asc.push_back(static_cast<uint8_t>(*p));
    }
    for (std::size_t i = 0; i < asc.size(); i += 101) asc[i] = static_cast<uint8_t>(rng());
    StreamDecoder d;
    uint64_t seen = 0;
    Frame f;
    niw::test::AllocationCounter count;
    for (uint8_t b : bin) seen += d.push(b, f);
    d.push(std::span<const uint8_t>(bin), [&](const Frame& g) { seen += g.code[0] <= 1023; });
    d.flush(f);
    d.set_protocol(Protocol::ascii);
    for (uint8_t b : asc) seen += d.push(b, f);
    d.push(std::span<const uint8_t>(asc), [&](const Frame& g) { seen += g.code[3] <= 1023; });
    d.flush(f);
    d.resync();
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_GT(seen, 30000u);
}

// ---- ASCII ----

TEST(FsrDecoderAscii, ValidLines)
{
    const Decoded r = decode(ascii("0 0 0 0\n1023 1023 1023 1023\r\n12 345 6 789\n"), Protocol::ascii);
    ASSERT_EQ(r.frames.size(), 3u);
    EXPECT_TRUE(r.frames[0] == frame(0, 0, 0, 0));
    EXPECT_TRUE(r.frames[1] == frame(1023, 1023, 1023, 1023));
    EXPECT_TRUE(r.frames[2] == frame(12, 345, 6, 789));
    expect_stats(r.stats, 8 + 21 + 13, 3, 0, 0, 0);
}

TEST(FsrDecoderAscii, EachMalformedLineIsDroppedAndCounted)
{
    const std::vector<std::string> bad = {
        "1024 0 0 0\n",         // value too big
        "0 0 0 10000\n",        // five digits
        "00000 1 2 3\n",        // five digits, even if small
        "1  2 3 4\n",           // two spaces
        " 1 2 3 4\n",           // leading space
        "1 2 3 4 \n",           // trailing space
        "1 2 3\n",              // three values
        "1 2 3 4 5\n",          // five values
        "\n",                   // empty line
        "\r\n",                 // empty line with CR
        "1 2 3 4\r\r\n",        // two CRs
        "1 2\r 3 4\n",          // CR inside
        "1\t2 3 4\n",           // tab
        "-1 2 3 4\n",           // sign
        "1 2 3 4x\n",           // junk
        "1 2 3 4\r5\n",         // digit after CR
        "1023 1023 1023 10230\n",  // 21 characters
        "1 2 3 \n",             // empty last value
    };
    const std::string good = "7 8 9 10\n";
    for (const std::string& line : bad) {
        const Decoded r = decode(ascii(good + line + good), Protocol::ascii);
        ASSERT_EQ(r.frames.size(), 2u) << line;
        EXPECT_TRUE(r.frames[0] == frame(7, 8, 9, 10));
        EXPECT_TRUE(r.frames[1] == frame(7, 8, 9, 10));
        expect_stats(r.stats, 2 * good.size() + line.size(), 2, line.size(), 0, 1, 1);
    }
}

TEST(FsrDecoderAscii, LeadingZerosWithinFourDigitsAreValues)
{
    const Decoded r = decode(ascii("0007 0 0100 1023\n"), Protocol::ascii);
    ASSERT_EQ(r.frames.size(), 1u);
    EXPECT_TRUE(r.frames[0] == frame(7, 0, 100, 1023));
}

TEST(FsrDecoderAscii, JoiningMidLineAndEndingMidLine)
{
    // The first, partial line is bad; the unterminated last one is dropped at flush.
    const Decoded r = decode(ascii("3 4\n1 2 3 4\n5 6 7 8"), Protocol::ascii);
    ASSERT_EQ(r.frames.size(), 1u);
    EXPECT_TRUE(r.frames[0] == frame(1, 2, 3, 4));
    expect_stats(r.stats, 19, 1, 4 + 7, 0, 2, 1);
}

TEST(FsrDecoderAscii, ConsecutiveBadLinesAreOneResync)
{
    const Decoded r = decode(ascii("x\ny\n1 2 3 4\nzz\n"), Protocol::ascii);
    ASSERT_EQ(r.frames.size(), 1u);
    expect_stats(r.stats, 4 + 8 + 3, 1, 7, 0, 2, 3);
}

// Every other binary byte has bit 7 set, so no eight valid ASCII characters in a row.
TEST(FsrDecoderAscii, BinaryStreamReadAsAsciiYieldsNothing)
{
    const Bytes bin = encode(random_frames(1000, 9));
    const Decoded r = decode(bin, Protocol::ascii);
    EXPECT_TRUE(r.frames.empty());
    EXPECT_EQ(r.stats.bytes, bin.size());
    EXPECT_EQ(r.stats.dropped_bytes, bin.size());
    EXPECT_GT(r.stats.bad_lines, 0u);
    EXPECT_EQ(r.stats.parity_errors, 0u);
}

namespace {

// The ASCII grammar of decoder.hpp applied to one line (without its '\n').
bool grammar(std::string line, Frame& f)
{
    if (!line.empty() && line.back() == '\r') line.pop_back();
    int field = 0;
    std::size_t begin = 0;
    for (;;) {
        const std::size_t sp = line.find(' ', begin);
        const std::string v = line.substr(begin, sp == std::string::npos ? std::string::npos : sp - begin);
        if (field == 4 || v.empty() || v.size() > 4 || v.find_first_not_of("0123456789") != std::string::npos)
            return false;
        const int code = std::stoi(v);
        if (code > 1023) return false;
        f.code[static_cast<std::size_t>(field++)] = static_cast<uint16_t>(code);
        if (sp == std::string::npos) break;
        begin = sp + 1;
    }
    return field == 4;
}

}  // namespace

// Random damage to an ASCII stream against the rule applied line by line.
TEST(FsrDecoderAscii, CorruptedStreamMatchesLineByLineRule)
{
    const auto frames = random_frames(30000, 10);
    std::string text;
    std::mt19937 rng(11);
    for (const Frame& f : frames) {
        char line[32];
        std::snprintf(line, sizeof line, "%u %u %u %u%s\n", f.code[0], f.code[1], f.code[2], f.code[3],
                      rng() % 2 ? "\r" : "");
        text += line;
    }
    const std::string chars = "0123456789 \r\n\tx-";
    std::string damaged;
    for (char ch : text) {
        const unsigned r = rng() % 1000;
        if (r < 4) continue;                                      // dropped
        if (r < 8) damaged += chars[rng() % chars.size()];        // inserted
        damaged += (r >= 8 && r < 12) ? chars[rng() % chars.size()] : ch;  // replaced
    }
    // Expected: split at '\n'; a line is a frame iff it matches the grammar exactly.
    std::vector<Frame> want;
    uint64_t bad = 0, dropped = 0, resyncs = 0;
    bool gap = false;
    std::size_t begin = 0;
    for (;;) {
        const std::size_t nl = damaged.find('\n', begin);
        const bool terminated = nl != std::string::npos;
        const std::string line = damaged.substr(begin, terminated ? nl - begin : std::string::npos);
        const std::size_t len = line.size() + (terminated ? 1 : 0);
        if (len == 0) break;
        Frame f;
        if (terminated && grammar(line, f)) {
            want.push_back(f);
            gap = false;
        } else {
            if (terminated) ++bad;
            dropped += len;
            if (!gap) ++resyncs;
            gap = true;
        }
        if (!terminated) break;
        begin = nl + 1;
    }
    // An unterminated last line is dropped at flush; if it already showed an error it
    // was counted as bad when the error appeared.
    const std::size_t last_nl = damaged.rfind('\n');
    const Bytes bytes = ascii(damaged);
    for (Feed feed : {Feed::bytewise, Feed::span, Feed::chunks}) {
        const Decoded r = decode(bytes, Protocol::ascii, feed);
        ASSERT_EQ(r.frames.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i) ASSERT_TRUE(r.frames[i] == want[i]) << i;
        EXPECT_EQ(r.stats.frames, want.size());
        EXPECT_EQ(r.stats.dropped_bytes, dropped);
        EXPECT_EQ(r.stats.resyncs, resyncs);
        if (last_nl + 1 == damaged.size()) {
            EXPECT_EQ(r.stats.bad_lines, bad);
        }
        EXPECT_EQ(r.stats.parity_errors, 0u);
    }
    EXPECT_GT(bad, 500u);
}
