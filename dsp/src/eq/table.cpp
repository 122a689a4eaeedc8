// Gain tables as CSV files (niw/eq/table.hpp).
#include "niw/eq/table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace niw::eq {

namespace {

std::string_view trim(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> fields(std::string_view line)
{
    std::vector<std::string_view> out;
    for (;;) {
        const auto comma = line.find(',');
        out.push_back(trim(line.substr(0, comma)));
        if (comma == std::string_view::npos) return out;
        line.remove_prefix(comma + 1);
    }
}

bool number(std::string_view s, double& v)
{
    if (s.empty()) return false;
    if (s.front() == '+') s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

GainTableFile parse_gain_table(std::string_view text, const std::string& name)
{
    GainTableFile t;
    std::size_t first_gain = 0;
    bool header = false;
    int lineno = 0;
    auto fail = [&](const std::string& why) {
        throw std::runtime_error(name + ":" + std::to_string(lineno) + ": " + why);
    };
    std::vector<double> keys, gains;
    while (!text.empty()) {
        const auto nl = text.find('\n');
        const std::string_view raw = text.substr(0, nl);
        text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
        ++lineno;
        const std::string_view line = trim(raw);
        if (line.empty() || line.front() == '#') continue;
        const auto f = fields(line);
        if (!header) {
            while (first_gain < f.size() && f[first_gain] != "db_0") ++first_gain;
            if (first_gain == f.size())
                fail("the header has no gain columns db_0, db_1, ... (expected e.g. load_n,db_0,db_1,...)");
            if (first_gain == 0) fail("the header has no key column before db_0 (load_n, or user parameters)");
            for (std::size_t i = first_gain; i < f.size(); ++i)
                if (f[i] != "db_" + std::to_string(i - first_gain))
                    fail("gain column " + std::to_string(i - first_gain + 1) + " is '" + std::string(f[i]) +
                         "', expected db_" + std::to_string(i - first_gain));
            t.bands = f.size() - first_gain;
            if (t.bands < 2 || t.bands > 257) fail(std::to_string(t.bands) + " gain columns; an equaliser has 2 to 257 bands");
            for (std::size_t i = 0; i < first_gain; ++i) {
                if (f[i].empty()) fail("key column " + std::to_string(i + 1) + " has no name");
                t.keys.emplace_back(f[i]);
            }
            t.kind = (t.keys.size() == 1 && t.keys[0] == "load_n") ? GainTableFile::Kind::loads
                                                                    : GainTableFile::Kind::presets;
            header = true;
            continue;
        }
        if (f.size() != t.keys.size() + t.bands)
            fail(std::to_string(f.size()) + " fields, the header has " + std::to_string(t.keys.size() + t.bands));
        keys.clear();
        gains.clear();
        for (std::size_t i = 0; i < f.size(); ++i) {
            double v = 0.0;
            if (!number(f[i], v)) fail("field " + std::to_string(i + 1) + " '" + std::string(f[i]) + "' is not a finite number");
            if (i < first_gain) {
                keys.push_back(v);
            } else {
                if (v < -80.0 || v > 80.0)
                    fail("gain " + std::string(f[i]) + " dB is outside -80 to +80 dB");
                gains.push_back(std::pow(10.0, v / 20.0));
            }
        }
        try {
            if (t.kind == GainTableFile::Kind::loads) t.loads.add(keys[0], gains);
            else t.presets.add(keys, gains);
        } catch (const std::invalid_argument& e) {
            fail(e.what());
        }
        ++t.rows;
    }
    if (!header) throw std::runtime_error(name + ": no header line (expected e.g. load_n,db_0,db_1,...)");
    if (t.rows == 0) throw std::runtime_error(name + ": a header but no rows");
    return t;
}

GainTableFile read_gain_table(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open it");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw std::runtime_error(path + ": cannot read it");
    return parse_gain_table(s.str(), path);
}

}  // namespace niw::eq
