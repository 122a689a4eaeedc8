// The parameter model: each configuration struct's settings declared once, as data (name,
// unit, range, what a change does, a line of description, the Pd and command-line names),
// beside the struct. validate(), the Pd objects' methods, status lines and errors, and the
// `niw` verbs' options and --help are generated from that one table (docs/architecture.md,
// the parameter model). Defaults are the struct's own member initialisers. No Pd headers.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <span>
#include <string_view>
#include <tuple>
#include <type_traits>

namespace niw::params {

enum class Kind : unsigned char {
    real,     // a double member
    integer,  // an int member: whole numbers only
    odd,      // an int member: odd whole numbers only
    flag,     // a bool member: 0 or 1 (any number but 0 is 1)
};

// What happens when the setting changes on a running object.
enum class Change : unsigned char {
    at_once,  // takes effect from the next frame; the state carries on
    rebuild,  // part of the state is rebuilt at message time (e.g. a window restarted)
    ramp,     // glides from the old value to the new one
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// The configuration's defaults: its member initialisers.
template <class C> inline constexpr C kDefaults{};

// One setting. Exactly one of real / integer / flag is set (with Kind to match).
template <class C> struct Param {
    const char* name;            // the member's name, as errors say it: "median_window"
    const char* pd = nullptr;    // the Pd method and status selector, nullptr if none
    const char* cli = nullptr;   // the command-line option ("--median"), nullptr if none
    const char* unit = "";       // "Hz", "N", "s", "m", "frames" ... ("" for none)
    Kind kind = Kind::real;
    double lo = -kInf, hi = kInf;
    bool lo_open = false, hi_open = false;  // lo < x rather than lo <= x; x < hi
    double off = kNone;          // the value that switches the stage off, if any
    const char* desc = "";       // one line: what it does
    Change change = Change::at_once;
    double C::*real = nullptr;
    int C::*integer = nullptr;
    bool C::*flag = nullptr;
    // An upper bound that depends on other settings: x < below(c).
    double (*below)(const C&) = nullptr;
    const char* below_text = nullptr;  // how errors and help say it: "half the frame rate"
    int arg = 0;                 // position among the Pd object's creation arguments (1..), 0: none

    constexpr double get(const C& c) const
    {
        if (real) return c.*real;
        if (integer) return static_cast<double>(c.*integer);
        return (c.*flag) ? 1.0 : 0.0;
    }
    // False (and c unchanged) when v cannot be this setting's type at all: not a whole
    // number for an integer, NaN or beyond int for either. The range is validate()'s.
    bool set(C& c, double v) const
    {
        if (real) {
            c.*real = v;
            return true;
        }
        if (flag) {
            if (std::isnan(v)) return false;
            c.*flag = v != 0.0;
            return true;
        }
        if (!(v >= -2147483648.0 && v <= 2147483647.0) || v != std::floor(v)) return false;
        c.*integer = static_cast<int>(v);
        return true;
    }
    // This setting's own bounds (not the one on another setting).
    bool admits(double v) const
    {
        if (!std::isfinite(v)) return false;
        if (kind == Kind::flag) return v == 0.0 || v == 1.0;
        if (kind != Kind::real && v != std::floor(v)) return false;
        if (kind == Kind::odd && std::fmod(v, 2.0) == 0.0) return false;
        if (lo_open ? !(v > lo) : !(v >= lo)) return false;
        if (hi_open ? !(v < hi) : !(v <= hi)) return false;
        return true;
    }
    bool admits(const C& c) const
    {
        const double v = get(c);
        if (!admits(v)) return false;
        return !below || v < below(c);
    }
    constexpr double default_value() const { return get(kDefaults<C>); }
};

// A configuration's settings, in the order Pd's status and the --help list them.
template <class C, std::size_t N> using Table = std::array<Param<C>, N>;

// A table's rows are consistent: each names one member, of its kind; names, Pd names and
// options are unique; the default lies in its own range. For a static_assert beside each
// table, so a slip is a compile error rather than a wrong message.
template <class C, std::size_t N> constexpr bool well_formed(const Table<C, N>& t)
{
    for (std::size_t i = 0; i < N; ++i) {
        const Param<C>& p = t[i];
        if (!p.name || !p.desc || !p.unit) return false;
        if (int(p.real != nullptr) + int(p.integer != nullptr) + int(p.flag != nullptr) != 1) return false;
        if ((p.real != nullptr) != (p.kind == Kind::real) || (p.flag != nullptr) != (p.kind == Kind::flag))
            return false;
        const double d = p.default_value();
        if (p.kind != Kind::flag && (p.lo_open ? !(d > p.lo) : !(d >= p.lo))) return false;
        if (p.kind != Kind::flag && (p.hi_open ? !(d < p.hi) : !(d <= p.hi))) return false;
        for (std::size_t j = 0; j < i; ++j) {
            const Param<C>& q = t[j];
            if (std::string_view(p.name) == q.name) return false;
            if (p.pd && q.pd && std::string_view(p.pd) == q.pd) return false;
            if (p.cli && q.cli && std::string_view(p.cli) == q.cli) return false;
        }
    }
    return true;
}

// Writes a number as the tables' texts show it: the shortest of up to 10 digits, never
// an exponent for whole numbers up to 1e10 ("1000000", "0.3048", "1e-06").
inline void number_text(double v, char* out, std::size_t size)
{
    if (v == std::floor(v) && std::fabs(v) < 1e10) std::snprintf(out, size, "%.0f", v + 0.0);
    else std::snprintf(out, size, "%.10g", v);
}

// The admitted values, as a phrase: "odd, 1 to 31 frames (1 = off)", "> 0 m",
// ">= 0 Hz and below half the frame rate (0 = off)", "0 or 1". Returns out.
template <class C> const char* range_text(const Param<C>& p, char* out, std::size_t size)
{
    char lo[32], hi[32];
    number_text(p.lo, lo, sizeof lo);
    number_text(p.hi, hi, sizeof hi);
    const char* unit = p.unit[0] ? p.unit : "";
    const char* sp = p.unit[0] ? " " : "";
    const char* what = p.kind == Kind::odd ? "odd, " : p.kind == Kind::integer ? "whole, " : "";
    const bool has_lo = std::isfinite(p.lo), has_hi = std::isfinite(p.hi);
    int n = 0;
    if (p.kind == Kind::flag) n = std::snprintf(out, size, "0 or 1");
    else if (has_lo && has_hi && !p.lo_open && !p.hi_open)
        n = std::snprintf(out, size, "%s%s to %s%s%s", what, lo, hi, sp, unit);
    else if (has_lo && has_hi)
        n = std::snprintf(out, size, "%s%s %s and %s %s%s%s", what, p.lo_open ? ">" : ">=", lo,
                          p.hi_open ? "<" : "<=", hi, sp, unit);
    else if (has_lo) n = std::snprintf(out, size, "%s%s %s%s%s", what, p.lo_open ? ">" : ">=", lo, sp, unit);
    else if (has_hi) n = std::snprintf(out, size, "%s%s %s%s%s", what, p.hi_open ? "<" : "<=", hi, sp, unit);
    else n = std::snprintf(out, size, "%sfinite%s%s", what, sp, unit);
    const auto at = [&] { return n < 0 ? size : std::min(size, static_cast<std::size_t>(n)); };
    if (p.below && at() < size) n += std::snprintf(out + at(), size - at(), " and below %s", p.below_text);
    if (!std::isnan(p.off) && at() < size) {
        char off[32];
        number_text(p.off, off, sizeof off);
        std::snprintf(out + at(), size - at(), " (%s = off)", off);
    }
    return out;
}

// One line that says why a value is refused: "median_window must be odd, 1 to 31 frames
// (1 = off)". Returns out.
template <class C> const char* refusal_text(const Param<C>& p, char* out, std::size_t size)
{
    char range[160];
    std::snprintf(out, size, "%s must be %s", p.name, range_text(p, range, sizeof range));
    return out;
}

// The first setting of c that its table refuses, or nullptr. No allocation, no I/O: fit
// for a real-time path.
template <class C, std::size_t N> const Param<C>* first_refused(const C& c, const Table<C, N>& t)
{
    for (const Param<C>& p : t)
        if (!p.admits(c)) return &p;
    return nullptr;
}

template <class C, std::size_t N> constexpr const Param<C>* find(const Table<C, N>& t, std::string_view name)
{
    for (const Param<C>& p : t)
        if (name == p.name || (p.pd && name == p.pd) || (p.cli && name == p.cli)) return &p;
    return nullptr;
}

// Every entry's refusal_text(), written once into fixed buffers.
template <class C, std::size_t N> class Refusals {
public:
    explicit Refusals(const Table<C, N>& t)
    {
        for (std::size_t i = 0; i < N; ++i) refusal_text(t[i], text_[i].data(), text_[i].size());
    }
    const char* operator[](std::size_t i) const { return text_[i].data(); }

private:
    std::array<std::array<char, 192>, N> text_{};
};

// validate() from a table: nullptr when every setting is admitted, else refusal_text()
// of the first that is not. The texts are written once, on the first call, so later
// calls, on any path, neither allocate nor format.
template <auto& T, class C> const char* validate(const C& c)
{
    static const Refusals<C, std::tuple_size_v<std::remove_cvref_t<decltype(T)>>> texts(T);
    const Param<C>* p = first_refused(c, T);
    return p ? texts[static_cast<std::size_t>(p - T.data())] : nullptr;
}

}  // namespace niw::params
