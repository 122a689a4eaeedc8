#include "niw/dtw/template.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "niw/io/text.hpp"

namespace niw::dtw {

namespace {

[[noreturn]] void refuse(const std::string& why) { throw std::invalid_argument(why); }

std::string num(double v)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

}  // namespace

const char* to_string(Normalisation n)
{
    switch (n) {
    case Normalisation::none: return "none";
    case Normalisation::body_weight: return "body_weight";
    case Normalisation::z_score: return "z_score";
    }
    return "none";
}

Normalisation normalisation_from_string(std::string_view s)
{
    if (s == "none") return Normalisation::none;
    if (s == "body_weight" || s == "bodyweight" || s == "weight") return Normalisation::body_weight;
    if (s == "z" || s == "z_score" || s == "zscore") return Normalisation::z_score;
    refuse("unknown normalisation '" + io::printable(s) + "' (none, body_weight or z_score)");
}

void validate(const MatchOptions& o)
{
    if (!(o.threshold > 0) || !std::isfinite(o.threshold))
        refuse("threshold must be a finite number > 0 (got " + num(o.threshold) + ")");
    if (!std::isfinite(o.max_stretch) || (o.max_stretch != 0 && !(o.max_stretch >= 1)))
        refuse("max_stretch must be 0 (no limit) or >= 1 (got " + num(o.max_stretch) + ")");
    if (o.min_length < 1) refuse("min_length must be at least 1");
    if (o.max_length != 0 && o.max_length < o.min_length)
        refuse("max_length (" + std::to_string(o.max_length) + ") is below min_length (" +
               std::to_string(o.min_length) + ")");
    if (o.max_length > (std::size_t{1} << 30)) refuse("max_length is over 2^30 samples");
}

void validate(const Template& t)
{
    const std::string who = t.name.empty() ? "template" : "template '" + io::printable(t.name) + "'";
    if (t.channels < 1 || t.channels > kMaxChannels)
        refuse(who + ": channels must be 1 to " + std::to_string(kMaxChannels) + " (got " +
               std::to_string(t.channels) + ")");
    if (t.values.empty()) refuse(who + " is empty");
    if (t.values.size() % t.channels != 0)
        refuse(who + ": " + std::to_string(t.values.size()) + " values are not a whole number of " +
               std::to_string(t.channels) + "-channel samples");
    if (t.length() > kMaxTemplateLength)
        refuse(who + " has " + std::to_string(t.length()) + " samples, over the limit of " +
               std::to_string(kMaxTemplateLength));
    for (std::size_t i = 0; i < t.values.size(); ++i)
        if (!std::isfinite(t.values[i]))
            refuse(who + ": sample " + std::to_string(i / t.channels) + " is not a finite number");
    try {
        validate(t.options);
    } catch (const std::invalid_argument& e) {
        refuse(who + ": " + e.what());
    }
}

namespace {

void parse_settings(std::string_view rest, Template& t, const std::string& where)
{
    // rest: "key=value key=value ..."
    while (!rest.empty()) {
        rest = io::trim(rest);
        if (rest.empty()) break;
        const auto sp = rest.find_first_of(" \t");
        const std::string_view kv = rest.substr(0, sp);
        rest = sp == std::string_view::npos ? std::string_view{} : rest.substr(sp);
        const auto eq = kv.find('=');
        if (eq == std::string_view::npos) refuse(where + ": setting '" + io::printable(kv) + "' is not key=value");
        const std::string_view key = kv.substr(0, eq), val = kv.substr(eq + 1);
        double d = 0;
        long l = 0;
        auto need_double = [&] {
            if (!io::parse_double(val, d) || !std::isfinite(d))
                refuse(where + ": " + std::string(key) + " '" + io::printable(val) + "' is not a number");
            return d;
        };
        auto need_count = [&] {
            if (!io::parse_long(val, l) || l < 0)
                refuse(where + ": " + std::string(key) + " '" + io::printable(val) + "' is not a count");
            return static_cast<std::size_t>(l);
        };
        if (key == "name") t.name = std::string(val);
        else if (key == "threshold") t.options.threshold = need_double();
        else if (key == "max_stretch") t.options.max_stretch = need_double();
        else if (key == "min_length") t.options.min_length = need_count();
        else if (key == "max_length") t.options.max_length = need_count();
        else if (key == "normalisation") {
            try {
                t.normalisation = normalisation_from_string(val);
            } catch (const std::invalid_argument& e) {
                refuse(where + ": " + e.what());
            }
        } else if (key == "channels") {
            // informative only: the data rows decide; checked below
        } else refuse(where + ": unknown setting '" + io::printable(key) + "'");
    }
}

}  // namespace

Template parse_template_csv(std::string_view text, const std::string& source)
{
    Template t;
    t.channels = 0;
    io::LineReader lines(text);
    std::string_view line;
    bool header_seen = false, data_seen = false;
    std::array<std::string_view, kMaxChannels + 1> fields;
    while (lines.next(line)) {
        const std::string where = source + " line " + std::to_string(lines.number());
        line = io::trim(line);
        if (line.empty()) continue;
        if (line.front() == '#') {
            std::string_view rest = line.substr(1);
            rest = io::trim(rest);
            if (rest.substr(0, 7) == "niw-dtw") parse_settings(rest.substr(7), t, where);
            continue;
        }
        const std::size_t n = io::split(line, ',', fields);
        if (n > kMaxChannels) refuse(where + ": more than " + std::to_string(kMaxChannels) + " channels");
        double v0 = 0;
        if (!data_seen && !header_seen && !io::parse_double(fields[0], v0)) {
            // the header: names, one per channel
            for (std::size_t c = 0; c < n; ++c)
                if (fields[c].empty()) refuse(where + ": empty column name in the header");
            t.channels = n;
            header_seen = true;
            continue;
        }
        if (t.channels == 0) t.channels = n;
        if (n != t.channels)
            refuse(where + ": " + std::to_string(n) + " fields, expected " + std::to_string(t.channels));
        for (std::size_t c = 0; c < n; ++c) {
            double v = 0;
            if (!io::parse_double(fields[c], v))
                refuse(where + ": '" + io::printable(fields[c]) + "' is not a number");
            if (!std::isfinite(v)) refuse(where + ": '" + io::printable(fields[c]) + "' is not finite");
            if (std::fabs(v) > 3.0e38) refuse(where + ": " + io::printable(fields[c]) + " is out of range");
            t.values.push_back(static_cast<float>(v));
        }
        data_seen = true;
        if (t.values.size() / t.channels > kMaxTemplateLength)
            refuse(source + ": more than " + std::to_string(kMaxTemplateLength) + " samples (the limit)");
    }
    if (!data_seen) refuse(source + ": no samples");
    return t;
}

Template load_template_csv(const std::string& path)
{
    std::string text, error;
    if (!io::read_file(path, text, error)) refuse(path + ": " + error);
    return parse_template_csv(text, path);
}

std::string format_template_csv(const Template& t)
{
    std::string s = "# niw-dtw";
    if (!t.name.empty()) {
        std::string name = t.name;   // one word in the settings line
        for (char& c : name)
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n') c = '_';
        s += " name=" + name;
    }
    s += " threshold=" + num(t.options.threshold);
    s += " max_stretch=" + num(t.options.max_stretch);
    s += " min_length=" + std::to_string(t.options.min_length);
    s += " max_length=" + std::to_string(t.options.max_length);
    s += " normalisation=" + std::string(to_string(t.normalisation));
    s += " channels=" + std::to_string(t.channels) + "\n";
    if (t.channels == 1) {
        s += "value\n";
    } else {
        for (std::size_t c = 0; c < t.channels; ++c) s += (c ? ",ch" : "ch") + std::to_string(c);
        s += "\n";
    }
    char buf[32];
    for (std::size_t i = 0; i < t.length(); ++i) {
        for (std::size_t c = 0; c < t.channels; ++c) {
            std::snprintf(buf, sizeof buf, c ? ",%.9g" : "%.9g", static_cast<double>(t.at(i, c)));
            s += buf;
        }
        s += "\n";
    }
    return s;
}

void save_template_csv(const Template& t, const std::string& path)
{
    const std::string text = format_template_csv(t);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) refuse(path + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) refuse(path + ": write failed");
}

}  // namespace niw::dtw
