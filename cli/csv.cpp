#include "csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "common.hpp"

namespace niw::cli {

NumberCsv::NumberCsv(std::FILE* f, std::string name, std::size_t columns, std::string_view header_start,
                     bool finite_only)
    : f_(f), name_(std::move(name)), columns_(columns), finite_only_(finite_only)
{
    if (!next_line()) throw UsageError{name_ + ": empty (expected a header line)"};
    std::size_t cols = 1;
    for (char c : line_) cols += c == ',';
    if (line_.rfind(header_start, 0) != 0 || cols != columns_)
        throw UsageError{name_ + " line 1: expected a header of " + std::to_string(columns_) + " columns starting '" +
                         std::string(header_start) + "', found " + std::to_string(cols) + " columns"};
}

bool NumberCsv::row(std::span<double> out)
{
    do {
        if (!next_line()) return false;
    } while (line_.empty());
    const char* p = line_.data();
    const char* end = p + line_.size();
    std::size_t k = 0;
    while (true) {
        const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
        const char* stop = comma ? comma : end;
        const char* a = p;
        const char* b = stop;
        while (a < b && (*a == ' ' || *a == '\t')) ++a;
        while (b > a && (b[-1] == ' ' || b[-1] == '\t')) --b;
        if (k < columns_) {
            double v = 0.0;
            const auto r = std::from_chars(a, b, v);
            if (r.ec != std::errc() || r.ptr != b || a == b)
                throw UsageError{where() + "column " + std::to_string(k + 1) + ": '" + std::string(a, b) +
                                 "' is not a number"};
            if (finite_only_ && !std::isfinite(v))
                throw UsageError{where() + "column " + std::to_string(k + 1) + ": '" + std::string(a, b) +
                                 "' is not finite"};
            out[k] = v;
        }
        ++k;
        if (!comma) break;
        p = comma + 1;
    }
    if (k != columns_)
        throw UsageError{where() + std::to_string(k) + " values, expected " + std::to_string(columns_)};
    return true;
}

std::string NumberCsv::where() const { return name_ + " line " + std::to_string(line_no_) + ": "; }

bool NumberCsv::next_line()
{
    line_.clear();
    int c;
    bool any = false;
    while ((c = std::getc(f_)) != EOF) {
        any = true;
        if (c == '\n') break;
        line_.push_back(static_cast<char>(c));
    }
    if (std::ferror(f_)) throw std::runtime_error(name_ + ": read failed: " + std::strerror(errno));
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    if (any) ++line_no_;
    return any;
}

}  // namespace niw::cli
