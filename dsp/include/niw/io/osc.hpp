// Open Sound Control 1.0 encoding into a caller's buffer: messages with int32, float32
// and string arguments, and bundles of messages (timetag "immediately"), big-endian,
// every part padded to four bytes. The floor simulator sends /niw/floor/frame with it
// and [niw/tuio] builds TUIO 1.1 bundles, which vanilla [oscformat] cannot. Writing
// never allocates; a buffer too small makes ok() false instead of overflowing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace niw::io {

class OscWriter {
public:
    explicit OscWriter(std::span<uint8_t> buffer) : buf_(buffer) {}

    // A message: begin_message with its type tags ("iff", without the comma; i, f, s),
    // then exactly those arguments in order, then end_message. A mismatch makes ok() false.
    void begin_message(std::string_view address, std::string_view typetags);
    void add_int(int32_t v);
    void add_float(float v);
    void add_string(std::string_view s);
    void end_message();

    // A bundle: begin_bundle, then messages (each is sized automatically), end_bundle.
    void begin_bundle();
    void end_bundle();

    void clear();
    bool ok() const { return ok_; }
    std::span<const uint8_t> bytes() const { return buf_.first(ok_ ? size_ : 0); }

private:
    std::span<uint8_t> buf_;
    std::size_t size_ = 0;
    bool ok_ = true;
    // Implementation state; the implementer may change it. The type tags are read back
    // from the buffer, so the caller's string need not outlive begin_message.
    std::size_t msg_start_ = 0;  // where the open message (or its bundle size field) starts
    std::size_t tags_at_ = 0, tags_count_ = 0, next_tag_ = 0;
    bool in_bundle_ = false, in_message_ = false;
    bool expect_tag(char tag);  // the next argument's tag is `tag` (else ok() turns false)
};

}  // namespace niw::io
