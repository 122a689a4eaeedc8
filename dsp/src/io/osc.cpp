#include "niw/io/osc.hpp"

#include <bit>
#include <cstring>

namespace niw::io {

namespace {

constexpr char kBundleTag[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};

constexpr std::size_t padded(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

bool tags_supported(std::string_view tags)
{
    for (char t : tags)
        if (t != 'i' && t != 'f' && t != 's') return false;
    return true;
}

// Appends to the buffer. Each put either fits entirely or sets `ok` false and writes
// nothing, so a short buffer is never overrun and a failed packet stays failed.
struct Cursor {
    std::span<uint8_t> buf;
    std::size_t& size;
    bool& ok;

    bool room(std::size_t n)
    {
        if (ok && buf.size() - size < n) ok = false;
        return ok;
    }
    void put_u32(uint32_t v)
    {
        if (!room(4)) return;
        buf[size++] = static_cast<uint8_t>(v >> 24);
        buf[size++] = static_cast<uint8_t>(v >> 16);
        buf[size++] = static_cast<uint8_t>(v >> 8);
        buf[size++] = static_cast<uint8_t>(v);
    }
    void put_bytes(const void* p, std::size_t n)
    {
        if (!room(n)) return;
        if (n) std::memcpy(buf.data() + size, p, n);
        size += n;
    }
    // An OSC-string: the bytes, a NUL, then NULs up to a multiple of four; `prefix`
    // (the type tags' ',') goes first when given.
    void put_string(std::string_view s, char prefix = '\0')
    {
        const std::size_t n = s.size() + (prefix ? 1 : 0);
        const std::size_t total = padded(n + 1);
        if (!room(total)) return;
        uint8_t* p = buf.data() + size;
        if (prefix) *p++ = static_cast<uint8_t>(prefix);
        if (!s.empty()) std::memcpy(p, s.data(), s.size());
        std::memset(buf.data() + size + n, 0, total - n);
        size += total;
    }
};

}  // namespace

void OscWriter::begin_message(std::string_view address, std::string_view typetags)
{
    if (!ok_) return;
    // A packet is one message or one bundle: a second top-level message would not be OSC.
    if (in_message_ || (!in_bundle_ && size_ != 0) || address.empty() || address[0] != '/' ||
        address.find('\0') != std::string_view::npos || !tags_supported(typetags)) {
        ok_ = false;
        return;
    }
    Cursor c{buf_, size_, ok_};
    msg_start_ = size_;
    if (in_bundle_) c.put_u32(0);  // the element's size, filled in by end_message
    c.put_string(address);
    tags_at_ = size_ + 1;          // just after the ','
    tags_count_ = typetags.size();
    next_tag_ = 0;
    c.put_string(typetags, ',');
    in_message_ = ok_;
}

bool OscWriter::expect_tag(char tag)
{
    if (!ok_) return false;
    if (!in_message_ || next_tag_ >= tags_count_ || buf_[tags_at_ + next_tag_] != static_cast<uint8_t>(tag)) {
        ok_ = false;
        return false;
    }
    ++next_tag_;
    return true;
}

void OscWriter::add_int(int32_t v)
{
    if (expect_tag('i')) Cursor{buf_, size_, ok_}.put_u32(static_cast<uint32_t>(v));
}

void OscWriter::add_float(float v)
{
    if (expect_tag('f')) Cursor{buf_, size_, ok_}.put_u32(std::bit_cast<uint32_t>(v));
}

void OscWriter::add_string(std::string_view s)
{
    // An embedded NUL would end the OSC-string early and shift every later argument.
    if (s.find('\0') != std::string_view::npos) {
        ok_ = false;
        return;
    }
    if (expect_tag('s')) Cursor{buf_, size_, ok_}.put_string(s);
}

void OscWriter::end_message()
{
    if (!ok_) return;
    if (!in_message_ || next_tag_ != tags_count_) {
        ok_ = false;
        return;
    }
    in_message_ = false;
    if (in_bundle_) {
        // The size field counts the message's bytes, not itself.
        std::size_t at = msg_start_;
        Cursor{buf_, at, ok_}.put_u32(static_cast<uint32_t>(size_ - msg_start_ - 4));
    }
}

void OscWriter::begin_bundle()
{
    if (!ok_) return;
    // No niw packet nests bundles, so a bundle always starts a packet.
    if (in_bundle_ || in_message_ || size_ != 0) {
        ok_ = false;
        return;
    }
    Cursor c{buf_, size_, ok_};
    if (!c.room(16)) return;
    c.put_bytes(kBundleTag, sizeof kBundleTag);
    // Timetag 1, "immediately" (OSC 1.0: the 64-bit NTP value 0x0000000000000001).
    c.put_u32(0);
    c.put_u32(1);
    in_bundle_ = true;
}

void OscWriter::end_bundle()
{
    if (!ok_) return;
    if (!in_bundle_ || in_message_) {
        ok_ = false;
        return;
    }
    in_bundle_ = false;
}

void OscWriter::clear()
{
    size_ = 0;
    ok_ = true;
    msg_start_ = tags_at_ = tags_count_ = next_tag_ = 0;
    in_bundle_ = in_message_ = false;
}

}  // namespace niw::io
