# Shared by the shoe simulator's end-to-end tests (sourced, not run: no execute bit).
# Independent oracles written out here on purpose, so that a test does not check the
# simulator with the simulator's own code.

# The binary shoe stream (docs/formats.md, the shoes) as one sample per line,
# "channel value parity_ok", or "bad" for a byte out of place.
shoe_samples() {
  od -An -v -tu1 "$1" | awk '
    { for (i = 1; i <= NF; i++) {
        b = $i
        if (!have) { if (b < 128) { print "bad"; continue } hi = b; have = 1; continue }
        have = 0
        if (b >= 128) { print "bad"; hi = b; have = 1; continue }
        ch = int((hi - 128) / 16); p = int(hi / 8) % 2; v = (hi % 8) * 128 + b
        ones = 0; x = ch * 1024 + v
        while (x > 0) { ones += x % 2; x = int(x / 2) }
        print ch, v, ((ones + p) % 2 == 0) ? 1 : 0
    } }'
}

# awk function code(ch, force): adc_code of niw::fsr::default_front_end(ch)
# (dsp/src/fsr/fsr_model.cpp): Vcc -- FSR -- pin -- R1 -- GND, 10-bit ADC on AVcc.
fsr_model_awk='function code(ch, f,   k, n, rs, act, r, r1, v, c) {
  if (ch % 2 == 0) { k = 12e3; n = 1.0; rs = 1e3; act = 0.2; r1 = 10e3 }
  else             { k = 6e3;  n = 0.9; rs = 250; act = 0.1; r1 = 4.7e3 }
  r = (f >= act) ? rs + k * f ^ (-n) : 10e6
  v = 5.0 * r1 / (r1 + r)
  c = int(v / 5.0 * 1024.0)
  return c > 1023 ? 1023 : c
}'
