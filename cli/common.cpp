#include "common.hpp"

#include <cmath>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <limits.h>
#include <unistd.h>

namespace niw::cli {

std::FILE* open_input(const std::string& path)
{
    if (path == "-") return stdin;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw UsageError{"cannot open '" + path + "': " + std::strerror(errno)};
    return f;
}

std::FILE* open_output(const std::string& path)
{
    if (path.empty() || path == "-") return stdout;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw UsageError{"cannot write '" + path + "': " + std::strerror(errno)};
    return f;
}

void close_file(std::FILE* f)
{
    if (f && f != stdin && f != stdout) std::fclose(f);
}

double parse_number(std::string_view option, std::string_view text)
{
    double v = 0;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || p != text.data() + text.size() || text.empty())
        throw UsageError{std::string(option) + ": '" + std::string(text) + "' is not a number"};
    return v;
}

long parse_integer(std::string_view option, std::string_view text)
{
    long v = 0;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || p != text.data() + text.size() || text.empty())
        throw UsageError{std::string(option) + ": '" + std::string(text) + "' is not an integer"};
    return v;
}

bool take_option(int argc, char** argv, int& i, std::string_view option, std::string& value)
{
    if (option != argv[i]) return false;
    if (i + 1 >= argc) throw UsageError{std::string(option) + " needs a value"};
    value = argv[++i];
    return true;
}

double parse_finite(std::string_view option, const std::string& text)
{
    const double x = parse_number(option, text);
    if (!std::isfinite(x)) throw UsageError{std::string(option) + " must be a finite number, not '" + text + "'"};
    return x;
}

void take_input(std::string_view verb, const std::string& arg, std::string& in, bool& have_in)
{
    if (arg.size() > 1 && arg[0] == '-')
        throw UsageError{"unknown option '" + arg + "' (niw " + std::string(verb) + " --help)"};
    if (have_in) throw UsageError{"one input only ('" + in + "' and '" + arg + "')"};
    in = arg;
    have_in = true;
}

bool help_requested(int argc, char** argv, const char* usage)
{
    for (int i = 1; i < argc; ++i)
        if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
            std::fputs(usage, stdout);
            return true;
        }
    return false;
}

std::string executable_dir()
{
    char buf[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return ".";
    std::string s(buf, static_cast<size_t>(n));
    auto slash = s.rfind('/');
    return slash == std::string::npos ? "." : s.substr(0, slash);
}

void append_number(std::string& s, double v, int decimals)
{
    char buf[64];
    const auto r = decimals < 0 ? std::to_chars(buf, buf + sizeof buf, v + 0.0)
                                : std::to_chars(buf, buf + sizeof buf, v + 0.0, std::chars_format::fixed, decimals);
    s.append(buf, r.ptr);
}

}  // namespace niw::cli
