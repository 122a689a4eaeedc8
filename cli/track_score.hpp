// The scoring of `niw track` (cli/track.cpp): seed Table 3.1 (RMS position errors with
// and without contact, windowed), labels and contact state against ground truth, the
// figures docs/tracking.md reports (errors counted with the nearer labelling before the
// second footfall, wrong labels after it, estimates off the floor while it carries load),
// and seed Figure 3.7 as a plot.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace niw::cli {

struct FeetRow {
    double t = 0.0;
    std::array<double, 2> x{}, y{}, theta{};
    std::array<bool, 2> contact{};
};

// Seed Table 3.1 and the labelling and contact scores of `est` against `truth` (row by
// row; the shorter decides). Only frames with the walker on the floor are scored: at
// least one true foot in contact (walking always has one; the seed's recordings were of
// pedestrians crossing the apparatus). Frames with nobody on the floor (the cross walk
// turns round beyond the floor's edge) leave nothing to observe; they are counted apart
// with their error, for information.
struct Scores {
    // [foot 0 left, 1 right][0 no contact, 1 contact, 2 all]: RMS error and windowed RMS.
    double rms[2][3] = {}, windowed[2][3] = {};
    long count[2][3] = {};
    long labels_ok = 0, contact_ok = 0, frames = 0;
    long swaps = 0;             // scored frames where the labels turn from right to wrong
    long off_floor = 0;         // frames not scored: no true foot in contact
    double off_floor_rms = NAN; // both feet, those frames
    int shift = 0;
    // The figures of docs/tracking.md: before the second footfall of an entry onto the floor
    // (any foot; an entry: after the floor was empty for a second) errors count with the
    // nearer labelling (which foot is which cannot be seen yet); from it on, labels wrong in
    // `wrong_labels` frames; estimates off the floor while a true foot is on it.
    double target_rms[2] = {NAN, NAN};  // [0 feet in contact, 1 all feet], both feet pooled
    long wrong_labels = 0, second_footfall = -1, off_floor_estimates = 0;
};

Scores score(const std::vector<FeetRow>& est, const std::vector<FeetRow>& truth, double rate_hz);
// Table 3.1's rows for one filter or several side by side (names over the columns).
void print_scores(const Scores* s, const char* const* names, int filters);
// One line per filter, `targets NAME: ...`, with the figures docs/tracking.md tabulates.
void print_targets(const Scores* s, const char* const* names, int filters);
// Seed Figure 3.7 into a PNG (gnuplot).
void plot(const std::string& path, const std::vector<FeetRow>& truth, const std::vector<FeetRow>* const* est,
          const char* const* names, int filters, const Scores* s);

}  // namespace niw::cli
