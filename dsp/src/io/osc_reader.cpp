#include "niw/io/osc_reader.hpp"

#include <cstring>

namespace niw::io {

namespace {

// A padded OSC string at pos: its length without padding, or npos when it is not
// terminated within the packet.
constexpr std::size_t npos = static_cast<std::size_t>(-1);

std::size_t string_at(std::span<const uint8_t> p, std::size_t pos, std::string_view& out)
{
    if (pos >= p.size()) return npos;
    const void* end = std::memchr(p.data() + pos, 0, p.size() - pos);
    if (!end) return npos;
    const std::size_t len = static_cast<std::size_t>(static_cast<const uint8_t*>(end) - (p.data() + pos));
    const std::size_t next = (pos + len + 4) & ~std::size_t{3};
    if (next > p.size()) return npos;
    out = std::string_view(reinterpret_cast<const char*>(p.data() + pos), len);
    return next;
}

uint32_t be32(const uint8_t* b)
{
    return (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | uint32_t{b[3]};
}

uint64_t be64(const uint8_t* b) { return (uint64_t{be32(b)} << 32) | be32(b + 4); }

// Bytes the argument of type `tag` takes at pos, or npos (truncated), or npos - 1 (unknown).
std::size_t arg_size(char tag, std::span<const uint8_t> d, std::size_t pos)
{
    switch (tag) {
    case 'i': case 'f': case 'c': case 'r': case 'm': return 4;
    case 'h': case 'd': case 't': return 8;
    case 'T': case 'F': case 'N': case 'I': return 0;
    case 's': case 'S': {
        std::string_view s;
        const std::size_t next = string_at(d, pos, s);
        return next == npos ? npos : next - pos;
    }
    case 'b': {
        if (pos + 4 > d.size()) return npos;
        const uint32_t n = be32(d.data() + pos);
        if (n > d.size()) return npos;
        return 4 + ((std::size_t{n} + 3) & ~std::size_t{3});
    }
    default: return npos - 1;
    }
}

}  // namespace

const char* to_string(OscError e)
{
    switch (e) {
    case OscError::none: return "no error";
    case OscError::empty: return "an empty packet";
    case OscError::misaligned: return "a packet whose size is not a multiple of 4";
    case OscError::address: return "no OSC address (no leading '/', or unterminated)";
    case OscError::type_tags: return "no type tags (no ',', or unterminated)";
    case OscError::truncated: return "arguments that run past the end of the packet";
    case OscError::unknown_tag: return "an unknown type tag";
    case OscError::trailing: return "bytes after the last argument";
    case OscError::bundle: return "a bundle element whose size does not fit";
    case OscError::too_deep: return "bundles nested too deep";
    }
    return "?";
}

OscError parse_message(std::span<const uint8_t> p, OscMessage& out)
{
    if (p.empty()) return OscError::empty;
    if (p.size() % 4) return OscError::misaligned;
    if (p[0] != '/') return OscError::address;
    std::string_view address, tags;
    const std::size_t at_tags = string_at(p, 0, address);
    if (at_tags == npos) return OscError::address;
    const std::size_t at_args = string_at(p, at_tags, tags);
    if (at_args == npos || tags.empty() || tags[0] != ',') return OscError::type_tags;
    tags.remove_prefix(1);
    const std::span<const uint8_t> d = p.subspan(at_args);
    std::size_t pos = 0;
    for (char t : tags) {
        const std::size_t n = arg_size(t, d, pos);
        if (n == npos - 1) return OscError::unknown_tag;
        if (n == npos || pos + n > d.size()) return OscError::truncated;
        pos += n;
    }
    if (pos != d.size()) return OscError::trailing;
    out = OscMessage{address, tags, d};
    return OscError::none;
}

namespace detail {

OscError walk(std::span<const uint8_t> p, int depth, void* context, void (*deliver)(void*, const OscMessage&))
{
    static constexpr uint8_t kBundle[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0};
    if (p.size() >= 8 && std::memcmp(p.data(), kBundle, 8) == 0) {
        if (depth >= kMaxOscDepth) return OscError::too_deep;
        if (p.size() < 16) return OscError::bundle;
        std::size_t pos = 16;
        while (pos < p.size()) {
            if (pos + 4 > p.size()) return OscError::bundle;
            const uint32_t n = be32(p.data() + pos);
            pos += 4;
            if (n == 0 || n % 4 || n > p.size() - pos) return OscError::bundle;
            if (OscError e = walk(p.subspan(pos, n), depth + 1, context, deliver); e != OscError::none) return e;
            pos += n;
        }
        return OscError::none;
    }
    OscMessage m;
    if (OscError e = parse_message(p, m); e != OscError::none) return e;
    if (deliver) deliver(context, m);
    return OscError::none;
}

}  // namespace detail

bool OscArgs::number(double& out)
{
    const char t = next_tag();
    const uint8_t* b = data_.data() + pos_;
    switch (t) {
    case 'i': out = static_cast<int32_t>(be32(b)); break;
    case 'f': {
        const uint32_t u = be32(b);
        float f;
        std::memcpy(&f, &u, 4);
        out = f;
        break;
    }
    case 'h': out = static_cast<double>(static_cast<int64_t>(be64(b))); break;
    case 't': out = static_cast<double>(be64(b)); break;
    case 'd': {
        const uint64_t u = be64(b);
        std::memcpy(&out, &u, 8);
        break;
    }
    case 'T': out = 1; break;
    case 'F': out = 0; break;
    default: return false;
    }
    return skip();
}

bool OscArgs::string(std::string_view& out)
{
    if (next_tag() != 's' && next_tag() != 'S') return false;
    string_at(data_, pos_, out);
    return skip();
}

bool OscArgs::skip()
{
    if (tag_ >= tags_.size()) return false;
    // parse_message has checked every size, so this stays inside the data.
    pos_ += arg_size(tags_[tag_], data_, pos_);
    ++tag_;
    return true;
}

}  // namespace niw::io
