// Stream decoder for the sensing shoes (seed section 5.2, docs/formats.md, the shoes).
// Turns the firmware's byte stream, binary (2 bytes per sample, 8 per frame) or the
// legacy ASCII lines, into frames of four 10-bit ADC codes. It resynchronises on the
// next sync byte (binary) or newline (ASCII) after anything corrupt, and counts what it
// dropped. Feeding bytes never allocates.
//
// Binary acceptance rule. A frame is S0 D0 S1 D1 S2 D2 S3 D3 (S = sync byte, bit 7 set,
// channel k in bits 6..4; D = data byte, bit 7 clear) with every sample's parity even,
// AND the byte after D3 is a sync byte. That look-ahead is what catches a byte lost or
// inserted next to a frame's end: an inserted non-sync byte after a sync byte passes
// parity half of the time, but then the real data byte arrives dangling. So the last
// frame is delivered when the next frame's first byte arrives, or by flush() at the end.
// Any sync byte of channel 0 starts a new candidate frame, whatever came before, so a
// frame whose 8 bytes and follower arrive intact is always decoded, whatever corruption
// preceded it. The one corruption the protocol cannot see: a sync byte of channel 0
// inserted right after S0 whose parity happens to fit D0 (1 in 256 random insertions).
//
// ASCII rule. A line is exactly "v0 v1 v2 v3" + optional '\r' + '\n': one to four
// decimal digits per value, value <= 1023, one space between values, nothing else (so
// a line has at most 19 characters before its terminator). Anything else makes the line
// bad: it is counted in bad_lines and dropped up to and including the next '\n'.
//
// Counters: after flush(), bytes == (bytes of delivered frames) + dropped_bytes, and a
// binary frame is exactly 8 bytes, an ASCII one at least 8 ("0 0 0 0\n"). parity_errors
// counts every sync byte directly followed by a data byte whose parity fails, in or out
// of sync. resyncs counts runs of dropped bytes: each time the decoder lost sync and had
// to hunt for the next frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "niw/fsr/wire.h"

namespace niw::fsr {

inline constexpr int kChannels = NIW_FSR_CHANNELS;
inline constexpr int kAdcMax = NIW_FSR_ADC_MAX;

enum class Protocol { binary, ascii };

std::optional<Protocol> parse_protocol(std::string_view name);  // "binary", "ascii"
std::string_view to_string(Protocol p);

// One frame: the ADC code of channels 0..3 (left heel, left toe, right heel, right toe).
struct Frame {
    std::array<uint16_t, kChannels> code{};
};

struct DecoderStats {
    uint64_t bytes = 0;          // every byte fed
    uint64_t frames = 0;         // complete frames delivered
    uint64_t dropped_bytes = 0;  // bytes that belonged to no delivered frame
    uint64_t parity_errors = 0;  // binary samples whose parity failed
    uint64_t bad_lines = 0;      // ASCII lines that did not parse
    uint64_t resyncs = 0;        // times the decoder lost sync (runs of dropped bytes)
};

class StreamDecoder {
public:
    explicit StreamDecoder(Protocol protocol = Protocol::binary);

    // Switching protocol discards any partial frame; counters are kept.
    void set_protocol(Protocol protocol);
    Protocol protocol() const { return protocol_; }

    // Feeds one byte. Returns true and fills `out` when a frame is complete.
    bool push(uint8_t byte, Frame& out);

    // Feeds many bytes; calls on_frame(const Frame&) for every completed frame. Same
    // result as pushing the bytes one at a time, also when on_frame calls set_protocol,
    // resync, flush or reads stats(), but much faster: clean binary frames are checked
    // eight bytes at a time.
    template <class OnFrame>
    void push(std::span<const uint8_t> bytes, OnFrame&& on_frame)
    {
        const uint8_t* p = bytes.data();
        std::size_t n = bytes.size();
        Frame f;
        while (n > 0) {
            const std::size_t used = push_until_frame(p, n, f);
            p += used;
            n -= used;
            if (has_frame_) {
                has_frame_ = false;
                on_frame(static_cast<const Frame&>(f));
                settle_lookahead();
            }
        }
    }

    // End of stream: delivers a frame still held back for confirmation, if any.
    bool flush(Frame& out);

    const DecoderStats& stats() const { return stats_; }
    void reset_stats() { stats_ = {}; }
    // Forgets any partial frame (counted as dropped), keeps counters.
    void resync();

private:
    // Consumes bytes up to and including the one that completes a frame (then sets
    // has_frame_ and fills out) or all n; returns how many it consumed.
    std::size_t push_until_frame(const uint8_t* p, std::size_t n, Frame& out);
    bool push_binary(uint8_t byte, Frame& out);
    bool push_ascii(uint8_t byte, Frame& out);
    // The fast path reads a clean frame's 8 bytes in one go; until on_frame returns,
    // only the first of them counts as consumed. If on_frame changes the decoder's state,
    // the other 7 are replayed through the new state, as byte-by-byte pushing would.
    void settle_lookahead()
    {
        stats_.bytes += lookahead_;
        lookahead_ = 0;
    }
    void take_lookahead();
    void replay();
    void discard_partial();
    bool bad_line(uint8_t byte);
    void deliver_binary(Frame& out);
    void drop(uint32_t n);
    void clear_line();

    Protocol protocol_;
    DecoderStats stats_{};
    bool has_frame_ = false;  // set by push_until_frame
    uint32_t lookahead_ = 0;  // see settle_lookahead
    uint32_t replay_len_ = 0;
    std::array<uint8_t, 8> replay_{};
    bool in_gap_ = false;     // bytes dropped since the last delivered frame
    // Binary: bytes of the candidate frame (0..8; 8 = complete, waiting for the next
    // byte to confirm it), and a sync byte seen outside any candidate, kept one byte so
    // that its parity can still be checked and counted.
    uint32_t pending_ = 0;
    std::array<uint8_t, 8> held_{};
    bool stray_ = false;
    uint8_t stray_byte_ = 0;
    // ASCII: the line so far (pending_ counts its bytes).
    std::array<uint16_t, kChannels> line_codes_{};
    uint16_t value_ = 0;
    uint8_t field_ = 0;
    uint8_t digits_ = 0;
    bool cr_ = false;
    bool skipping_ = false;  // inside a bad line, waiting for '\n'
};

}  // namespace niw::fsr
