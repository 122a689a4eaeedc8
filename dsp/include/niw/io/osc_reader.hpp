// Open Sound Control 1.0 decoding of one UDP packet, without allocation: a message or a
// bundle (nested bundles flattened, in order, timetags ignored, as [oscparse] does).
// Every length is checked against the packet, so a malformed packet is refused with a
// reason and never read past its end. Argument types: i f s b, and h d t (64-bit), T F N I
// (no data). The data server reads /niw/floor/frame and /niw/floor/tile with it, so that a
// flood of malformed packets is counted rather than printed one line each.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace niw::io {

enum class OscError {
    none,
    empty,          // no bytes
    misaligned,     // size not a multiple of 4
    address,        // no leading '/' (or an unterminated address)
    type_tags,      // missing ',' or unterminated type tags
    truncated,      // the arguments run past the end
    unknown_tag,    // a type tag this reader does not know
    trailing,       // bytes after the last argument
    bundle,         // a bundle element size that does not fit
    too_deep,       // bundles nested deeper than kMaxOscDepth
};
const char* to_string(OscError e);

inline constexpr int kMaxOscDepth = 8;

// One message; its arguments are read in order with an OscArgs.
struct OscMessage {
    std::string_view address;
    std::string_view tags;  // without the leading ','
    std::span<const uint8_t> data;  // the argument bytes
};

// Reads the arguments of a message in order.
class OscArgs {
public:
    explicit OscArgs(const OscMessage& m) : tags_(m.tags), data_(m.data) {}
    std::size_t remaining() const { return tags_.size() - tag_; }
    char next_tag() const { return tag_ < tags_.size() ? tags_[tag_] : '\0'; }
    // The next argument as a number (i, f, h, d, t; T = 1, F = 0); false, consuming
    // nothing, when it is not a number or there is none.
    bool number(double& out);
    // The next argument as a string (s); false when it is not one.
    bool string(std::string_view& out);
    // Skips the next argument of any type.
    bool skip();

private:
    std::string_view tags_;
    std::span<const uint8_t> data_;
    std::size_t tag_ = 0, pos_ = 0;
};

// Checks one message (not a bundle) and describes it.
OscError parse_message(std::span<const uint8_t> packet, OscMessage& out);

// Calls on_message(const OscMessage&) for every message of a packet, in order. The whole
// packet is checked first: a malformed one delivers nothing and returns why.
template <class F>
OscError for_each_message(std::span<const uint8_t> packet, F&& on_message);

namespace detail {
OscError walk(std::span<const uint8_t> packet, int depth, void* context,
              void (*deliver)(void*, const OscMessage&));
}

template <class F>
OscError for_each_message(std::span<const uint8_t> packet, F&& on_message)
{
    if (OscError e = detail::walk(packet, 0, nullptr, nullptr); e != OscError::none) return e;
    return detail::walk(packet, 0, &on_message, [](void* f, const OscMessage& m) { (*static_cast<F*>(f))(m); });
}

}  // namespace niw::io
