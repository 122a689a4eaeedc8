// Small text helpers for the line-oriented inputs the core reads (calibration CSV and
// the like): whole-file reads, line iteration with 1-based numbers, field splitting and
// strict number parsing. Not a CSV library: the project's files are plain numbers with
// no quoting, so one separator character and trimmed fields are all that is needed.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace niw::io {

// Reads the whole file into `text`. On failure returns false and sets `error` to the
// reason (strerror text, or "is a directory").
bool read_file(const std::string& path, std::string& text, std::string& error);

// Strips spaces, tabs, \r, \v and \f at both ends.
std::string_view trim(std::string_view s);

// Iterates over the lines of a text; a trailing '\r' is removed, the last line need not
// end with '\n'. number() is the 1-based number of the line last returned.
class LineReader {
public:
    explicit LineReader(std::string_view text) : rest_(text) {}
    bool next(std::string_view& line);
    int number() const { return number_; }

private:
    std::string_view rest_;
    int number_ = 0;
    bool done_ = false;
};

// Splits `line` on `sep` into trimmed fields. Returns the number of fields found; only
// the first out.size() are stored.
std::size_t split(std::string_view line, char sep, std::span<std::string_view> out);

// Whole-field parses (no leading '+', no trailing characters). parse_double accepts what
// std::from_chars accepts, including "nan" and "inf": callers check isfinite.
bool parse_double(std::string_view s, double& v);
bool parse_long(std::string_view s, long& v);

// `s` made safe to quote inside a one-line message: control characters become '?', and
// anything past `max` characters becomes "...".
std::string printable(std::string_view s, std::size_t max = 40);

}  // namespace niw::io
