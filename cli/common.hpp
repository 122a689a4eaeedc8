// Small helpers shared by the verbs: one-line errors, `-` as stdin/stdout, output files.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace niw::cli {

// Thrown by a verb for bad input; main prints "niw VERB: MESSAGE" and exits 2.
struct UsageError {
    std::string message;
};

// Opens IN for reading ("-" is stdin); throws UsageError naming the file on failure.
std::FILE* open_input(const std::string& path);
// Opens OUT for writing ("" or "-" is stdout); throws UsageError on failure.
std::FILE* open_output(const std::string& path);
void close_file(std::FILE* f);
// Closes such a file when it goes out of scope.
struct FileCloser {
    std::FILE* f;
    ~FileCloser() { close_file(f); }
};

// Appends v to s: with `decimals` digits after the point, or (decimals < 0) the shortest
// text that reads back as the same double; never "-0".
void append_number(std::string& s, double v, int decimals = -1);

// Parses a number or throws UsageError("OPTION: 'TEXT' is not a number").
double parse_number(std::string_view option, std::string_view text);
long parse_integer(std::string_view option, std::string_view text);
// The same, refusing NaN and infinities ("OPTION must be a finite number, not 'TEXT'").
double parse_finite(std::string_view option, const std::string& text);

// True when argv[i] is OPTION; then `value` takes argv[++i] (throws if missing).
bool take_option(int argc, char** argv, int& i, std::string_view option, std::string& value);

// What is left after a verb's options: `arg` is its one input (`-` is stdin), else an
// unknown option or a second input throws UsageError naming it ("niw VERB --help").
void take_input(std::string_view verb, const std::string& arg, std::string& in, bool& have_in);

// True (after printing `usage` to stdout) when any argument is --help or -h.
bool help_requested(int argc, char** argv, const char* usage);

// Directory of the running executable (for files installed beside it).
std::string executable_dir();

}  // namespace niw::cli
