// Reading the number CSVs the verbs take (frames, feet): one header line, a fixed column
// count, one-line errors that name the file, the line and the column.
#pragma once

#include <cstddef>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

namespace niw::cli {

class NumberCsv {
public:
    // Reads the header: it must start with `header_start` and have `columns` columns
    // (throws UsageError naming the file). With finite_only, NaN and infinities are
    // refused as bad input; otherwise they are read as they are (for the caller to skip).
    NumberCsv(std::FILE* f, std::string name, std::size_t columns, std::string_view header_start,
              bool finite_only = false);

    // The next row into out (columns values), or false at the end; blank lines are skipped.
    bool row(std::span<double> out);
    long line() const { return line_no_; }

private:
    std::string where() const;
    bool next_line();

    std::FILE* f_;
    std::string name_;
    std::size_t columns_;
    bool finite_only_;
    std::string line_;
    long line_no_ = 0;
};

}  // namespace niw::cli
