// The niw command's verbs (docs/formats.md, the command line). Each verb lives in its own file,
// takes argv after the verb words, returns the exit status, and prints `--help`.
#pragma once

namespace niw::cli {

int fsr_decode(int argc, char** argv);  // niw fsr decode
int sim_shoe(int argc, char** argv);    // niw sim shoe
int sim_floor(int argc, char** argv);   // niw sim floor
int contacts(int argc, char** argv);    // niw contacts
int dtw_match(int argc, char** argv);   // niw dtw
int dtw_train(int argc, char** argv);   // niw dtw train
int track(int argc, char** argv);       // niw track
int navigate(int argc, char** argv);    // niw navigate
int locate(int argc, char** argv);      // niw locate
int sim_pavement(int argc, char** argv);  // niw sim pavement
int eq_design(int argc, char** argv);    // niw eq design
int eq_sweep(int argc, char** argv);     // niw eq sweep
int eq_measure(int argc, char** argv);   // niw eq measure
int sim_tile(int argc, char** argv);     // niw sim tile
int params(int argc, char** argv);       // niw params

}  // namespace niw::cli
