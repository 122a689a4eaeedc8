// Stream decoder for the sensing shoes (seed section 5.2, CONTRACTS.md section 2).
// Turns the firmware's byte stream, binary (2 bytes per sample, 8 per frame) or the
// legacy ASCII lines, into frames of four 10-bit ADC codes. It resynchronises on the
// next sync byte (binary) or newline (ASCII) after anything corrupt, and counts what it
// dropped. Feeding bytes never allocates.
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
    uint64_t resyncs = 0;        // times the decoder lost and regained sync
};

class StreamDecoder {
public:
    explicit StreamDecoder(Protocol protocol = Protocol::binary);

    // Switching protocol discards any partial frame; counters are kept.
    void set_protocol(Protocol protocol);
    Protocol protocol() const { return protocol_; }

    // Feeds one byte. Returns true and fills `out` when a frame is complete.
    bool push(uint8_t byte, Frame& out);

    // Feeds many bytes; calls on_frame(const Frame&) for every completed frame.
    template <class OnFrame>
    void push(std::span<const uint8_t> bytes, OnFrame&& on_frame)
    {
        Frame f;
        for (uint8_t b : bytes)
            if (push(b, f)) on_frame(static_cast<const Frame&>(f));
    }

    // End of stream: delivers a frame still held back for confirmation, if any.
    bool flush(Frame& out);

    const DecoderStats& stats() const { return stats_; }
    void reset_stats() { stats_ = {}; }
    // Forgets any partial frame (counted as dropped), keeps counters.
    void resync();

private:
    bool push_binary(uint8_t byte, Frame& out);
    bool push_ascii(uint8_t byte, Frame& out);

    Protocol protocol_;
    DecoderStats stats_{};
    // Implementation state; the decoder owns no heap memory.
    std::array<uint8_t, 32> state_{};
    uint32_t state_len_ = 0;
    uint32_t aux_[8]{};
};

}  // namespace niw::fsr
