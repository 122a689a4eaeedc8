#include "niw/fsr/decoder.hpp"

#include <bit>
#include <cstring>

namespace niw::fsr {

namespace {

constexpr uint8_t kSync = NIW_FSR_SYNC_BIT;

bool parity_ok(uint8_t b0, uint8_t b1)
{
    const auto channel = static_cast<uint8_t>((b0 >> 4) & 7u);
    const auto value = static_cast<uint16_t>(((b0 & 7u) << 7) | (b1 & 0x7Fu));
    return niw_fsr_parity(channel, value) == ((b0 >> 3) & 1u);
}

uint16_t code_of(uint8_t b0, uint8_t b1)
{
    return static_cast<uint16_t>(((b0 & 7u) << 7) | (b1 & 0x7Fu));
}

// The eight bytes at p, little-endian, are one clean frame: sync bits where they belong,
// channels 0,1,2,3, every sample's parity even. Even parity over channel, parity and
// value bits plus the sync bit (1) and byte 1's clear bit 7 means each 16-bit lane has
// an odd number of ones; the xor-folds below leave each lane's parity in its bit 0.
inline bool clean_frame(uint64_t x)
{
    constexpr uint64_t kMask = 0x80F080F080F080F0ull;   // bit 7 of all, channel of byte 0s
    constexpr uint64_t kWant = 0x00B000A000900080ull;   // S0 D0 S1 D1 S2 D2 S3 D3
    constexpr uint64_t kLaneBit0 = 0x0001000100010001ull;
    uint64_t y = x ^ (x >> 8);
    y ^= y >> 4;
    y ^= y >> 2;
    y ^= y >> 1;
    return ((x & kMask) == kWant) & ((y & kLaneBit0) == kLaneBit0);
}

inline uint64_t load64(const uint8_t* p)
{
    uint64_t x;
    std::memcpy(&x, p, sizeof x);
    if constexpr (std::endian::native == std::endian::big) x = __builtin_bswap64(x);
    return x;
}

}  // namespace

std::optional<Protocol> parse_protocol(std::string_view name)
{
    if (name == "binary") return Protocol::binary;
    if (name == "ascii") return Protocol::ascii;
    return std::nullopt;
}

std::string_view to_string(Protocol p)
{
    return p == Protocol::binary ? "binary" : "ascii";
}

StreamDecoder::StreamDecoder(Protocol protocol) : protocol_(protocol) {}

void StreamDecoder::set_protocol(Protocol protocol)
{
    if (protocol == protocol_) return;
    take_lookahead();
    discard_partial();
    protocol_ = protocol;
    replay();
}

void StreamDecoder::drop(uint32_t n)
{
    stats_.dropped_bytes += n;
    if (!in_gap_) {
        in_gap_ = true;
        ++stats_.resyncs;
    }
}

void StreamDecoder::clear_line()
{
    pending_ = 0;
    value_ = 0;
    field_ = 0;
    digits_ = 0;
    cr_ = false;
}

void StreamDecoder::discard_partial()
{
    if (pending_ > 0) drop(pending_);
    if (stray_) drop(1);
    stray_ = false;
    skipping_ = false;
    clear_line();
}

// Byte by byte, on_frame would run right after the held frame's confirming byte (the
// next frame's S0), with that frame's other bytes still unread: go back to that state
// and keep the unread bytes for replay().
void StreamDecoder::take_lookahead()
{
    if (lookahead_ == 0) return;
    replay_ = held_;
    replay_len_ = lookahead_;
    pending_ = 8 - lookahead_;
    lookahead_ = 0;
}

void StreamDecoder::replay()
{
    Frame unused;  // after a discard, 7 bytes cannot complete a frame in either protocol
    for (uint32_t k = 8 - replay_len_; k < 8; ++k) {
        ++stats_.bytes;
        if (protocol_ == Protocol::binary) push_binary(replay_[k], unused);
        else push_ascii(replay_[k], unused);
    }
    replay_len_ = 0;
}

void StreamDecoder::resync()
{
    take_lookahead();
    discard_partial();
    replay();
}

bool StreamDecoder::flush(Frame& out)
{
    if (lookahead_ > 0) {  // called from on_frame: the stream "ends" after the S0
        resync();
        return false;
    }
    if (protocol_ == Protocol::binary && pending_ == 8) {
        deliver_binary(out);
        return true;
    }
    // A partial ASCII line at the end may be a truncated longer line: not a frame.
    discard_partial();
    return false;
}

bool StreamDecoder::push(uint8_t byte, Frame& out)
{
    settle_lookahead();
    ++stats_.bytes;
    return protocol_ == Protocol::binary ? push_binary(byte, out) : push_ascii(byte, out);
}

void StreamDecoder::deliver_binary(Frame& out)
{
    for (int c = 0; c < kChannels; ++c) out.code[c] = code_of(held_[2 * c], held_[2 * c + 1]);
    pending_ = 0;
    ++stats_.frames;
    in_gap_ = false;
}

bool StreamDecoder::push_binary(uint8_t b, Frame& out)
{
    if (b & kSync) {
        bool delivered = false;
        if (pending_ & 1u) {  // the candidate's last sync byte never got its data byte
            drop(pending_);
            pending_ = 0;
        } else if (pending_ == 8) {  // confirmed: the byte after D3 is a sync byte
            deliver_binary(out);
            delivered = true;
        } else if (stray_) {
            drop(1);
            stray_ = false;
        }
        const uint32_t channel = (b >> 4) & 7u;
        if (channel != pending_ / 2) {
            if (pending_ > 0) {
                drop(pending_);
                pending_ = 0;
            }
            if (channel != 0) {  // not the frame's start: wait for channel 0
                stray_ = true;
                stray_byte_ = b;
                return delivered;
            }
        }
        held_[pending_++] = b;
        return delivered;
    }
    if (pending_ & 1u) {
        if (parity_ok(held_[pending_ - 1], b)) {
            held_[pending_++] = b;
            return false;
        }
        ++stats_.parity_errors;
        drop(pending_ + 1);
        pending_ = 0;
        return false;
    }
    if (stray_) {
        if (!parity_ok(stray_byte_, b)) ++stats_.parity_errors;
        drop(2);
        stray_ = false;
        return false;
    }
    // A data byte with no sync byte before it: the candidate (if any) loses its
    // confirmation, and this byte belongs to nothing.
    drop(pending_ + 1);
    pending_ = 0;
    return false;
}

bool StreamDecoder::bad_line(uint8_t b)
{
    ++stats_.bad_lines;
    drop(pending_);
    clear_line();
    skipping_ = (b != '\n');
    return false;
}

bool StreamDecoder::push_ascii(uint8_t b, Frame& out)
{
    if (skipping_) {
        drop(1);
        if (b == '\n') skipping_ = false;
        return false;
    }
    ++pending_;
    if (b >= '0' && b <= '9') {
        if (cr_ || digits_ == 4) return bad_line(b);
        value_ = static_cast<uint16_t>(value_ * 10 + (b - '0'));
        ++digits_;
        return value_ > kAdcMax ? bad_line(b) : false;
    }
    if (b == ' ') {
        if (digits_ == 0 || field_ == kChannels - 1) return bad_line(b);
        line_codes_[field_++] = value_;
        value_ = 0;
        digits_ = 0;
        return false;
    }
    if (b == '\r') {
        if (cr_ || digits_ == 0 || field_ != kChannels - 1) return bad_line(b);
        cr_ = true;
        return false;
    }
    if (b == '\n') {
        if (digits_ == 0 || field_ != kChannels - 1) return bad_line(b);
        line_codes_[kChannels - 1] = value_;
        out.code = line_codes_;
        ++stats_.frames;
        in_gap_ = false;
        clear_line();
        return true;
    }
    return bad_line(b);
}

std::size_t StreamDecoder::push_until_frame(const uint8_t* p, std::size_t n, Frame& out)
{
    settle_lookahead();  // in case an on_frame threw
    std::size_t i = 0;
    bool got = false;
    if (protocol_ == Protocol::binary) {
        while (i < n) {
            // Steady state: a complete frame is held and the next eight bytes are a clean
            // frame, which confirms it (its first byte is a sync byte) and is held in
            // turn, exactly what push_binary would do byte by byte on such input.
            if (pending_ == 8 && n - i >= 8) {
                const uint64_t x = load64(p + i);
                if (clean_frame(x)) {
                    deliver_binary(out);
                    std::memcpy(held_.data(), p + i, 8);
                    pending_ = 8;
                    i += 8;
                    lookahead_ = 7;
                    got = true;
                    break;
                }
            }
            if (push_binary(p[i++], out)) {
                got = true;
                break;
            }
        }
    } else {
        while (i < n)
            if (push_ascii(p[i++], out)) {
                got = true;
                break;
            }
    }
    stats_.bytes += i - lookahead_;
    has_frame_ = got;
    return i;
}

}  // namespace niw::fsr
