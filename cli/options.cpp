#include "options.hpp"

namespace niw::cli {

namespace {

constexpr std::size_t kIndent = 22;  // where the option lines' text starts
constexpr std::size_t kWidth = 90;

// "  NAME METAVAR      text..." wrapped at kWidth, later lines indented to kIndent; the
// text's kKeep characters are spaces the lines do not break at.
void option_line(std::string& out, const std::string& left, const std::string& text)
{
    std::string line = "  " + left;
    const auto flush = [&] {
        for (char& ch : line)
            if (ch == kKeep) ch = ' ';
        out += line + '\n';
    };
    if (line.size() + 1 >= kIndent) {
        flush();
        line.clear();
    }
    line.resize(kIndent, ' ');
    std::size_t at = 0;
    bool first = true;
    while (at < text.size()) {
        const std::size_t end = text.find(' ', at);
        const std::string word = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
        at = end == std::string::npos ? text.size() : end + 1;
        if (!first && line.size() + 1 + word.size() > kWidth) {
            flush();
            line.assign(kIndent, ' ');
            first = true;
        }
        if (!first) line += ' ';
        line += word;
        first = false;
    }
    flush();
}

}  // namespace

CommandLine::CommandLine(std::string verb, std::string usage, std::string notes)
    : verb_(std::move(verb)), head_(std::move(usage)), notes_(std::move(notes))
{
}

CommandLine& CommandLine::input(const char* name, const char* help)
{
    input_name_ = name;
    input_help_ = help;
    return *this;
}

CommandLine& CommandLine::option(const char* name, const char* meta, const char* help,
                                 std::function<void(const std::string&)> take)
{
    entries_.push_back({.name = name, .metavar = meta, .help = help, .take = std::move(take)});
    return *this;
}

CommandLine& CommandLine::flag(const char* name, const char* help, std::function<void()> set)
{
    entries_.push_back({.name = name, .help = help, .is_flag = true, .set = std::move(set)});
    return *this;
}

CommandLine& CommandLine::heading(const char* text)
{
    entries_.push_back({.name = text, .is_heading = true});
    return *this;
}

const char* CommandLine::metavar(std::string_view unit, bool whole)
{
    if (unit == "Hz") return "HZ";
    if (unit == "m") return "M";
    if (unit == "s") return "S";
    if (unit == "m/s") return "V";
    if (unit == "N" || unit == "frames" || whole) return "N";
    return "X";
}

std::string CommandLine::usage() const
{
    std::string out = head_;
    if (!out.empty() && out.back() != '\n') out += '\n';
    out += '\n';
    if (!input_name_.empty()) option_line(out, input_name_, input_help_);
    for (const Entry& e : entries_) {
        if (e.is_heading) {
            out += '\n' + e.name + '\n';
            continue;
        }
        option_line(out, e.metavar.empty() ? e.name : e.name + ' ' + e.metavar, e.help);
    }
    option_line(out, "--help", "this text");
    if (!notes_.empty()) out += '\n' + notes_;
    if (!out.empty() && out.back() != '\n') out += '\n';
    return out;
}

bool CommandLine::parse(int argc, char** argv)
{
    for (int i = 1; i < argc; ++i)
        if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
            std::fputs(usage().c_str(), stdout);
            return false;
        }
    bool have_in = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const Entry* hit = nullptr;
        for (const Entry& e : entries_)
            if (!e.is_heading && e.name == a) hit = &e;
        if (!hit) {
            take_input(verb_, a, input_, have_in);
            continue;
        }
        if (hit->is_flag) {
            hit->set();
        } else {
            std::string value;
            take_option(argc, argv, i, hit->name, value);
            hit->take(value);
        }
        given_.push_back(a);
    }
    if (!have_in && !input_name_.empty())
        throw UsageError{"no input: give " + input_name_ + ", or - for stdin"};
    return true;
}

bool CommandLine::given(std::string_view option) const
{
    for (const std::string& g : given_)
        if (g == option) return true;
    return false;
}

}  // namespace niw::cli
