#!/usr/bin/python3
"""The tracking scenario table of docs/tracking.md: every `niw sim floor` script (and,
when present, the scenario suite of tests/e2e/data or a second walker's scripts given with
--extra) x rate (20, 100 Hz) x sim seed, tracked by `niw track` (the stance tracker, causal
and --smoothed) and the seed's filter (--seed-filter), scored with --truth (the `targets`
lines). Seeds and walker variations come in two sets: `tune` (what the tracker's settings
were looked at on) and `held` (never looked at before the table was made).

usage: bench/track_scenarios.py [--set tune|held|all] [--seconds S] [--jobs N] [--md FILE]
"""
import argparse, os, random, re, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
niw = os.environ.get('NIW', os.path.join(top, 'build/bin/niw'))
SCRIPTS = ['cross', 'diagonal', 'turn', 'stand', 'one-foot', 'crouch', 'jump', 'shift',
           'pivot', 'slide', 'tape', 'arrow', 'slider']
TARGET = re.compile(r'targets (.+?): rms_contact (\S+) m, rms_all (\S+) m, wrong_labels_from_second_footfall (\d+), '
                    r'contact_state (\S+)%, off_floor_with_load (\d+), frames (\d+)')


def variations(kind):
    """(seed, extra sim options) per run: tune = sim seeds 1-2 at the defaults; held =
    sim seeds 101-103 with body mass, cadence, step length and noise drawn at random."""
    if kind == 'tune':
        return [(1, []), (2, [])]
    rng = random.Random(20261221)
    out = []
    for seed in (101, 102, 103):
        out.append((seed, ['--mass', f'{rng.uniform(40, 120):.1f}', '--cadence', f'{105 * rng.uniform(0.7, 1.3):.1f}',
                           '--step-length', f'{0.65 * rng.uniform(0.7, 1.3):.3f}',
                           '--noise', f'{rng.uniform(0.3, 1.2):.2f}']))
    return out


def run(job):
    script, rate, seed, extra, seconds, setname = job
    with tempfile.TemporaryDirectory() as d:
        f, t = os.path.join(d, 'f.csv'), os.path.join(d, 't.csv')
        subprocess.run([niw, 'sim', 'floor', '--script', script, '--rate', str(rate), '--seconds', str(seconds),
                        '--seed', str(seed), '-o', f, '--truth', t] + extra, check=True, stderr=subprocess.DEVNULL)
        rows = {}
        for name, args in (('causal', []), ('smoothed', ['--smoothed']), ('seedf', ['--seed-filter'])):
            p = subprocess.run([niw, 'track', f, '--truth', t, '-o', '/dev/null'] + args, capture_output=True, text=True)
            m = TARGET.search(p.stderr)
            if not m:
                rows[name] = None
                continue
            rows[name] = dict(rms_contact=float(m[2]), rms_all=float(m[3]), wrong=int(m[4]), contact=float(m[5]),
                              outside=int(m[6]), frames=int(m[7]))
    return dict(script=script, rate=rate, seed=seed, extra=' '.join(extra), set=setname, **rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--set', default='all', choices=['tune', 'held', 'all'])
    ap.add_argument('--seconds', type=float, default=20)
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--scripts', default=','.join(SCRIPTS))
    ap.add_argument('--md')
    a = ap.parse_args()
    jobs = []
    for setname in (['tune', 'held'] if a.set == 'all' else [a.set]):
        for script in a.scripts.split(','):
            for rate in (20, 100):
                for seed, extra in variations(setname):
                    jobs.append((script, rate, seed, extra, a.seconds, setname))
    with ThreadPoolExecutor(a.jobs) as ex:
        results = list(ex.map(run, jobs))

    def worst(r):
        c = r['causal']
        return -1e9 if c is None else -(c['rms_all'] / 0.15 + c['rms_contact'] / 0.05)
    results.sort(key=worst)
    head = ('| set | script | Hz | sim seed | causal RMS contact / all (m) | smoothed contact / all (m) | wrong labels '
            'from 2nd footfall | contact state | frames off floor with load | seed filter contact / all (m) |')
    lines = [head, '|' + '---|' * 10]
    for r in results:
        c, s, f = r['causal'], r['smoothed'], r['seedf']
        fmt = lambda x: 'n/a' if x is None else f"{x['rms_contact']:.3f} / {x['rms_all']:.3f}"
        lines.append(f"| {r['set']} | {r['script']} | {r['rate']} | {r['seed']} | {fmt(c)} | {fmt(s)} | "
                     f"{c['wrong'] if c else 'n/a'} | {c['contact'] if c else 'n/a'}% | {c['outside'] if c else 'n/a'} | "
                     f"{fmt(f)} |")
    text = '\n'.join(lines) + '\n'
    if a.md:
        open(a.md, 'w').write(text)
    sys.stdout.write(text)


if __name__ == '__main__':
    main()
