// script, rate, causal RMS contact, all, smoothed all (m), contact state, wrong labels:
// filled from the figures measured (docs/tracking.md)
{FloorScript::stand, 20.0, 0.10, 0.10, 0.10, 0.9, 10},
