// niw: one program, git-style verbs (docs/formats.md, the command line).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "common.hpp"
#include "verbs.hpp"

namespace {

struct Verb {
    const char* words;  // "fsr decode"
    int (*run)(int, char**);
    const char* summary;
};

const Verb kVerbs[] = {
    {"fsr decode", niw::cli::fsr_decode, "shoe byte stream -> CSV t,ch0,ch1,ch2,ch3"},
    {"track", niw::cli::track, "force frames CSV -> feet CSV (SIR particle filter, seed section 3)"},
    {"navigate", niw::cli::navigate, "contacts CSV -> map pan and zoom (the paradigms of seed section 2.1)"},
    {"contacts", niw::cli::contacts, "force frames CSV -> contacts CSV t,id,x,y,force"},
    {"sim shoe", niw::cli::sim_shoe, "run the shoe firmware in simavr, emit its bytes"},
    {"sim floor", niw::cli::sim_floor, "people on the floor -> force frames (CSV or OSC/UDP) + truth"},
    {"locate", niw::cli::locate, "pavement recording -> steps CSV t,x,y,row,col,line,level,score (time reversal)"},
    {"sim pavement", niw::cli::sim_pavement, "footsteps on a slab -> footprint library, 8-channel walk WAV + truth"},
    {"eq design", niw::cli::eq_design, "tile impulse response -> its compensation filter WAV (seed section 4)"},
    {"eq sweep", niw::cli::eq_sweep, "an exponential sine sweep WAV to measure a tile with"},
    {"eq measure", niw::cli::eq_measure, "a tile's recorded response to the sweep -> its impulse response WAV"},
    {"params", niw::cli::params, "the Pd objects' settings: names, units, defaults, ranges"},
    {"sim tile", niw::cli::sim_tile, "a simulated vibrotactile tile's impulse response at a load -> WAV"},
    // "dtw train" before "dtw": the first verb whose words match runs.
    {"dtw train", niw::cli::dtw_train, "gesture examples -> a template CSV with its threshold"},
    {"dtw", niw::cli::dtw_match, "SPRING matches of templates in a signal -> CSV template,start,end,cost"},
};

void usage(std::FILE* out)
{
    std::fprintf(out, "usage: niw VERB [options]   (niw VERB --help for each)\n\nverbs:\n");
    for (const Verb& v : kVerbs) std::fprintf(out, "  niw %-14s %s\n", v.words, v.summary);
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        usage(stdout);
        return argc < 2 ? 2 : 0;
    }
    for (const Verb& v : kVerbs) {
        // A verb is one or two words; match them against argv[1] (and argv[2]).
        std::string words = v.words;
        auto space = words.find(' ');
        std::string w1 = words.substr(0, space);
        std::string w2 = space == std::string::npos ? "" : words.substr(space + 1);
        if (w1 != argv[1]) continue;
        int used = 1;
        if (!w2.empty()) {
            if (argc < 3 || w2 != argv[2]) continue;
            used = 2;
        }
        try {
            return v.run(argc - used, argv + used);
        } catch (const niw::cli::UsageError& e) {
            std::fprintf(stderr, "niw %s: %s\n", v.words, e.message.c_str());
            return 2;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "niw %s: %s\n", v.words, e.what());
            return 1;
        }
    }
    std::fprintf(stderr, "niw: unknown verb '%s%s%s' (niw --help lists them)\n", argv[1],
                 argc > 2 ? " " : "", argc > 2 ? argv[2] : "");
    return 2;
}
