// Gain tables as files (seed section 4): a tile's load table (niw/eq/adaptive.hpp
// LoadGainTable) or a table of user presets (PresetTable), one CSV format for both, read
// by [niw/fbeq~]'s `table FILE`:
//
//   # comments and blank lines anywhere
//   load_n,db_0,db_1,...,db_31          <- the header: key columns, then the gains
//   0,2.5,1.0,...                       <- one row per measured configuration
//   500,1.9,0.7,...
//
// The gain columns are named db_0 .. db_{K-1}, in that order: subband gains in dB, band 0
// at DC (K = the equaliser's bands, 2 to 257). The columns before db_0 are the keys: the
// single key `load_n` (newtons on the tile) makes a load table; any other keys (e.g.
// mass_kg,area_m2) make a preset table whose rows are known users' parameters. Fields are
// comma-separated numbers (spaces around them are ignored); gains from -80 to +80 dB.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "niw/eq/adaptive.hpp"

namespace niw::eq {

struct GainTableFile {
    enum class Kind { loads, presets };
    Kind kind = Kind::loads;
    std::vector<std::string> keys;  // the key columns' names ({"load_n"} for a load table)
    std::size_t bands = 0;
    std::size_t rows = 0;
    LoadGainTable loads;            // kind == loads
    PresetTable presets;            // kind == presets
};

// Parses the text of a table; `name` prefixes the errors. Throws std::runtime_error
// "NAME:LINE: REASON" (or "NAME: REASON") on the first problem.
GainTableFile parse_gain_table(std::string_view text, const std::string& name);
// Reads and parses a file. Throws std::runtime_error "PATH: REASON".
GainTableFile read_gain_table(const std::string& path);

}  // namespace niw::eq
