#include "niw/io/text.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace niw::io {

bool read_file(const std::string& path, std::string& text, std::string& error)
{
    // open + fstat rather than fopen: fopen succeeds on a directory on Linux and the
    // failure would only show as a confusing read error.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        error = std::strerror(errno);
        return false;
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        ::close(fd);
        error = "is a directory";
        return false;
    }
    text.clear();
    char buf[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n > 0) {
            text.append(buf, static_cast<std::size_t>(n));
        } else if (n == 0) {
            break;
        } else if (errno != EINTR) {
            error = std::strerror(errno);
            ::close(fd);
            return false;
        }
    }
    ::close(fd);
    return true;
}

std::string_view trim(std::string_view s)
{
    constexpr std::string_view ws = " \t\r\v\f";
    const auto b = s.find_first_not_of(ws);
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(ws);
    return s.substr(b, e - b + 1);
}

bool LineReader::next(std::string_view& line)
{
    if (done_) return false;
    const auto nl = rest_.find('\n');
    if (nl == std::string_view::npos) {
        done_ = true;
        if (rest_.empty()) return false;  // text ended with '\n': no extra empty line
        line = rest_;
        rest_ = {};
    } else {
        line = rest_.substr(0, nl);
        rest_.remove_prefix(nl + 1);
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number_;
    return true;
}

std::size_t split(std::string_view line, char sep, std::span<std::string_view> out)
{
    std::size_t count = 0;
    for (;;) {
        const auto at = line.find(sep);
        const std::string_view field = trim(line.substr(0, at));
        if (count < out.size()) out[count] = field;
        ++count;
        if (at == std::string_view::npos) return count;
        line.remove_prefix(at + 1);
    }
}

bool parse_double(std::string_view s, double& v)
{
    if (s.empty()) return false;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

bool parse_long(std::string_view s, long& v)
{
    if (s.empty()) return false;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

std::string printable(std::string_view s, std::size_t max)
{
    std::string out;
    for (std::size_t i = 0; i < s.size() && i < max; ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        out += (c < 0x20 || c == 0x7F) ? '?' : static_cast<char>(c);
    }
    if (s.size() > max) out += "...";
    return out;
}

}  // namespace niw::io
