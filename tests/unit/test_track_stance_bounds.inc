// script, rate, bounds on: causal RMS with contact, over all frames, smoothed over all frames (m),
// contact state (share of foot-frames), frames with wrong labels from the second footfall.
// Measured (sim seed 3, 8 s; TrackStance.DISABLED_PrintFigures prints them) x 1.25 + 1 cm, the
// contact state less 2 points, wrong labels x 1.5 + 3: regression bounds on the figures
// reached, not the targets (docs/tracking.md has both). Each bound is the smaller of the
// figures measured then and now (cross, diagonal and turn tightened after the hand-over and
// entry fixes of the stance tracker).
{FloorScript::cross, 20.0, 0.30, 0.48, 0.35, 0.78, 39},
{FloorScript::cross, 100.0, 0.28, 0.45, 0.32, 0.77, 95},
{FloorScript::diagonal, 20.0, 0.40, 0.52, 0.31, 0.70, 27},
{FloorScript::diagonal, 100.0, 0.39, 0.51, 0.31, 0.66, 123},
{FloorScript::turn, 20.0, 0.37, 0.51, 0.26, 0.87, 12},
{FloorScript::turn, 100.0, 0.37, 0.50, 0.25, 0.87, 56},
{FloorScript::stand, 20.0, 0.03, 0.03, 0.02, 0.98, 3},
{FloorScript::stand, 100.0, 0.03, 0.03, 0.02, 0.98, 3},
{FloorScript::one_foot, 20.0, 0.04, 0.04, 0.04, 0.97, 3},
{FloorScript::one_foot, 100.0, 0.04, 0.06, 0.06, 0.97, 3},
{FloorScript::crouch, 20.0, 0.03, 0.03, 0.03, 0.98, 3},
{FloorScript::crouch, 100.0, 0.03, 0.03, 0.03, 0.98, 3},
{FloorScript::jump, 20.0, 0.07, 0.07, 0.07, 0.96, 3},
{FloorScript::jump, 100.0, 0.06, 0.06, 0.06, 0.97, 3},
{FloorScript::shift, 20.0, 0.03, 0.03, 0.03, 0.98, 3},
{FloorScript::shift, 100.0, 0.04, 0.04, 0.03, 0.98, 3},
{FloorScript::pivot, 20.0, 0.06, 0.09, 0.03, 0.97, 3},
{FloorScript::pivot, 100.0, 0.05, 0.09, 0.03, 0.97, 3},
{FloorScript::slide, 20.0, 0.06, 0.10, 0.03, 0.97, 3},
{FloorScript::slide, 100.0, 0.05, 0.09, 0.03, 0.97, 3},
{FloorScript::tape, 20.0, 0.12, 0.20, 0.04, 0.96, 27},
{FloorScript::tape, 100.0, 0.08, 0.17, 0.05, 0.96, 52},
{FloorScript::arrow, 20.0, 0.05, 0.07, 0.03, 0.97, 3},
{FloorScript::arrow, 100.0, 0.04, 0.07, 0.03, 0.97, 3},
{FloorScript::slider, 20.0, 0.09, 0.14, 0.04, 0.97, 3},
{FloorScript::slider, 100.0, 0.08, 0.15, 0.07, 0.97, 3},
