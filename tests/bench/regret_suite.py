#!/usr/bin/env python3
"""Regret of methods over several test functions with `prefpush bench`, against issue 11's peers.

Runs one bench per (function, method) into DIR (kept: a second call only reads) and prints, per
function, each method's mean regret of the best push ± s.e., the recommendation's regret, the
mean number of pushes, the median time of a next duel, the median outputscale at the end (the
model's confidence in a vote; bo-ei: its regression GP's) and the share of the method's new pushes
that lie on a face of the box (a parameter at its bound), and marks each row:
  T / t   at or below / above the peer target (BoTorch's EUBO mean minus one s.e., or the
          figure of Takeno et al.'s code; noise-free oracle only, shared/reference)
  R / r   below / not below random's mean best regret (when random was run)
  P / p   below / not below random's mean best regret over as many pushes as the method made
          (per seed: random's best of its first n pushes, n = the method's pushes in that run)
With --against OTHER_DIR it also prints the geometric mean over common cells of this run's regret
divided by OTHER_DIR's, for the best push and the recommendation, how many cells got worse, and
per cell the mean over common seeds of this run's best regret minus OTHER_DIR's ± s.e. (both
start from the same initial duels), counting the cells beyond 2 s.e. either way.
With --takeno-runs RUNS_DIR (the output of tests/bench/takeno_reference.py, one RUNS_DIR/F-METHOD.jsonl
per function and method, e.g. branin-HB-UCB.jsonl) it prints beside each Takeno et al. method the
mean best regret ± s.e. of their code over the seeds in that file, and marks
  S / s   at or below / above that mean.
When that file was run with --initial-from (their method from our run's initial duels), it also
prints the mean over seeds of our best regret minus theirs ± s.e. ("paired").

  python3 tests/bench/regret_suite.py DIR [--methods a,b] [--functions f,g] [--iters 15]
      [--seeds 30] [--noise 5%] [--options JSON] [--against OTHER_DIR] [--takeno-runs RUNS_DIR]
      [--bin build/release/server/prefpush]
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import subprocess
import sys

from bench_stats import mean_se  # beside this script

BOTORCH = {('branin', 15): (0.909, 0.14), ('hartmann6', 15): (0.749, 0.082),
           ('ackley4', 15): (10.8, 0.69), ('levy4', 15): (1.47, 0.29),
           ('hartmann6', 50): (0.205, 0.032), ('branin', 50): (0.41, 0.099)}
TAKENO_FUNCTIONS = ('branin', 'hartmann6', 'levy4', 'ackley4')
TAKENO = {'la-ei': (1.82, 2, 5.02, 17.2), 'ep-muc': (0.519, 0.776, 2.2, 7.76),
          'duel-ts': (0.211, 2.18, 2.67, 15.3), 'duel-ucb': (0.356, 1.37, 2.04, 11),
          'eiig': (0.342, 1.14, 3.14, 8.2), 'hb-ei': (0.191, 0.851, 1.59, 11.1),
          'hb-ucb': (0.124, 1.15, 0.811, 11.6)}
# Our method names -> theirs (takeno_reference.py's --method).
TAKENO_NAMES = {'la-ei': 'LA-EI', 'ep-muc': 'EP-MUC', 'duel-ts': 'DuelTS', 'duel-ucb': 'DuelUCB',
                'eiig': 'EIIG', 'hb-ei': 'HB-EI', 'hb-ucb': 'HB-UCB'}
ALL = 'random,eubo,la-ei,ep-muc,duel-ts,duel-ucb,eiig,hb-ei,hb-ucb,bo-ei'


def parse():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('dir')
    p.add_argument('--methods', default=ALL)
    p.add_argument('--functions', default=','.join(TAKENO_FUNCTIONS))
    p.add_argument('--iters', type=int, default=15)
    p.add_argument('--seeds', type=int, default=30)
    p.add_argument('--noise', default=None)
    p.add_argument('--options', default=None)
    p.add_argument('--against', default=None)
    p.add_argument('--takeno-runs', default=None)
    p.add_argument('--bin', default='build/release/server/prefpush')
    return p.parse_args()


def result_path(d, fn, iters, method):
    return os.path.join(d, f'{fn}-{iters}-{method}.json')


def run(a, fn, method):
    out = result_path(a.dir, fn, a.iters, method)
    if not os.path.exists(out):
        cmd = [a.bin, 'bench', '--problem', fn, '--methods', method, '--seeds', str(a.seeds),
               '--init', '12', '--iters', str(a.iters), '--json', out + '.part']
        if a.options:
            cmd += ['--options', a.options]
        if a.noise:
            cmd += ['--oracle-noise', a.noise]
        print(' '.join(cmd), file=sys.stderr, flush=True)
        subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
        os.replace(out + '.part', out)
    return regrets(out)


# One bench result: regrets, pushes, median ms and outputscale, the share of the method's pushes
# on a face of the box (None in results written before the bench counted it), the runs by seed,
# f*.
Cell = collections.namedtuple('Cell', 'best se rec pushes ms scale face runs minimum')


def regrets(path):
    d = json.load(open(path))
    if d.get('interrupted'):  # a bench stopped by Ctrl-C: fewer seeds than the others
        sys.exit(f'{path}: an interrupted bench (seeds {d["seeds"]} of {d.get("seeds_requested")}); '
                 'run it again or remove it')
    m = d['methods'][0]
    f = d['minimum']
    seconds = sorted(t for r in m['runs'] for t in r['suggest_seconds'])
    scales = sorted(r['outputscale'] for r in m['runs'])
    runs = {r['seed']: r for r in m['runs']}
    return Cell(m['mean_best_cost'][-1] - f, m['stderr_best_cost'][-1],
                m['mean_recommended_cost'] - f, m['mean_experiments'],
                1000 * seconds[len(seconds) // 2], scales[len(scales) // 2],
                m.get('share_on_a_face'), runs, f)


def random_at_equal_pushes(cell, random_cell):
    """Random's mean best regret over as many pushes as the method made, seed by seed."""
    vals = [random_cell.runs[s]['best_cost_by_experiment'][r['experiments'][-1] - 1] - cell.minimum
            for s, r in cell.runs.items() if s in random_cell.runs]
    return sum(vals) / len(vals)


def takeno_runs(a, fn, method):
    """(mean, s.e., seeds, {seed: regret}, paired) of the best regret of Takeno et al.'s code, or
    None without a file."""
    if not a.takeno_runs or method not in TAKENO_NAMES:
        return None
    path = os.path.join(a.takeno_runs, f'{fn}-{TAKENO_NAMES[method]}.jsonl')
    if (path, a.iters) not in _TAKENO_READ:  # read once: the marks and the table both ask
        _TAKENO_READ[(path, a.iters)] = read_takeno_runs(path, a.iters)
    return _TAKENO_READ[(path, a.iters)]


_TAKENO_READ = {}


def read_takeno_runs(path, iters):
    if not os.path.exists(path):
        return None
    rows = [json.loads(line) for line in open(path) if line.startswith('{')]
    by_seed = {r['seed']: r['regret_best'][min(iters, len(r['regret_best']) - 1)] for r in rows}
    if not by_seed:
        return None
    mean, se = mean_se(list(by_seed.values()))
    return mean, se, len(by_seed), by_seed, all(r.get('initial_from_bench') for r in rows)


def paired_difference(cell, by_seed):
    """Mean over common seeds of our best regret minus theirs, its s.e., the seeds."""
    diffs = [cell.runs[s]['best_cost'][-1] - cell.minimum - v for s, v in by_seed.items()
             if s in cell.runs]
    return (*mean_se(diffs), len(diffs)) if diffs else None


def mark(a, fn, method, res):
    cell = res[(fn, method)]
    best = cell.best
    s = ''
    if not a.noise and method == 'eubo' and (fn, a.iters) in BOTORCH:
        mean, se = BOTORCH[(fn, a.iters)]
        s += 'T' if best <= mean - se else 't'
    elif not a.noise and a.iters == 15 and method in TAKENO and fn in TAKENO_FUNCTIONS:
        s += 'T' if best <= TAKENO[method][TAKENO_FUNCTIONS.index(fn)] else 't'
    theirs = None if a.noise else takeno_runs(a, fn, method)
    if theirs:
        s += 'S' if best <= theirs[0] else 's'
    if method != 'random' and (fn, 'random') in res:
        s += 'R' if best < res[(fn, 'random')].best else 'r'
        s += 'P' if best < random_at_equal_pushes(cell, res[(fn, 'random')]) else 'p'
    return s


def compare(a, res):
    logs, rec_logs, beyond = [], [], {'better': 0, 'worse': 0}
    lines = []
    for (fn, method), cell in res.items():
        other = result_path(a.against, fn, a.iters, method)
        if method == 'random' or not os.path.exists(other):
            continue
        o = regrets(other)
        if min(cell.best, o.best, cell.rec, o.rec) > 0:  # a zero regret has no ratio
            logs.append(math.log(cell.best / o.best))
            rec_logs.append(math.log(cell.rec / o.rec))
        # Seed by seed, this run's best regret minus the other's: both start from the same
        # initial duels, so the difference has a much smaller s.e. than either mean.
        common = sorted(set(cell.runs) & set(o.runs))
        note = '' if len(common) == len(cell.runs) == len(o.runs) else \
            f' (over {len(common)} common seeds of {len(cell.runs)} and {len(o.runs)})'
        diffs = [cell.runs[s]['best_cost'][-1] - o.runs[s]['best_cost'][-1] for s in common]
        if len(diffs) < 2:
            lines.append(f'  {fn} {method}: {o.best:.3g} -> {cell.best:.3g}, seed by seed: '
                         f'fewer than two common seeds{note}')
            continue
        mean, se = mean_se(diffs)
        if mean != 0 and abs(mean) > 2 * se:
            beyond['better' if mean < 0 else 'worse'] += 1
        lines.append(f'  {fn} {method}: {o.best:.3g} -> {cell.best:.3g}, seed by seed '
                     f'{mean:+.3g} ± {se:.2g}{note}')
    if logs:
        print(f'against {a.against}: {len(logs)} cells, best regret x'
              f'{math.exp(sum(logs) / len(logs)):.3f}, recommendation x'
              f'{math.exp(sum(rec_logs) / len(rec_logs)):.3f}, {sum(x > 0 for x in logs)} worse '
              f'({beyond["better"]} better and {beyond["worse"]} worse by more than 2 s.e. of the '
              'seed-by-seed difference)')
    if lines:
        print('\n'.join(lines))


def main():
    a = parse()
    os.makedirs(a.dir, exist_ok=True)
    functions, methods = a.functions.split(','), a.methods.split(',')
    jobs = [(fn, m) for fn in functions for m in methods]
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        res = dict(zip(jobs, ex.map(lambda j: run(a, *j), jobs)))
    print(f'# {a.iters} duels after 12 initial ones, {a.seeds} seeds, oracle noise '
          f'{a.noise or "none"}, options {a.options or "default"}')
    met = total = 0
    below = {'R': 0, 'P': 0}
    compared = 0
    for fn in functions:
        their_column = ' their code |' if a.takeno_runs else ''
        print(f'\n{fn}\n\n| method | best regret | recommendation regret | pushes | '
              f'median ms/duel | median outputscale | on a face |{their_column} |\n'
              f'|---|---|---|---|---|---|---|{"---|" if a.takeno_runs else ""}---|')
        for m in methods:
            c = res[(fn, m)]
            s = mark(a, fn, m, res)
            total += 'T' in s or 't' in s
            met += 'T' in s
            if m != 'bo-ei':  # the reference that reads costs is not counted
                compared += 'R' in s or 'r' in s
                below['R'] += 'R' in s
                below['P'] += 'P' in s
            face = '–' if c.face is None else f'{100 * c.face:.0f} %'
            theirs = ''
            if a.takeno_runs:
                t = takeno_runs(a, fn, m)
                theirs = f' {t[0]:.3g} ± {t[1]:.2g} ({t[2]} seeds)' if t else ' –'
                pair = paired_difference(c, t[3]) if t and t[4] else None
                if pair:
                    theirs += f'; paired: ours − theirs {pair[0]:+.3g} ± {pair[1]:.2g}'
                theirs += ' |'
            print(f'| {m} | {c.best:.3g} ± {c.se:.2g} | {c.rec:.3g} | {c.pushes:.1f} | '
                  f'{c.ms:.2f} | {c.scale:.3g} | {face} |{theirs} {s} |')
    print(f'\npeer targets met: {met} of {total} (T met, t not; R below random, r not; P below '
          'random at equal pushes, p not)')
    if a.takeno_runs:
        level = [mark(a, fn, m, res) for fn in functions for m in methods]
        print(f'at or below the mean of Takeno et al.\'s code over its seeds in {a.takeno_runs}: '
              f'{sum("S" in x for x in level)} of {sum("S" in x or "s" in x for x in level)}')
    if compared:
        print(f'preference methods below random: {below["R"]} of {compared} cells by duel, '
              f'{below["P"]} at equal pushes')
    if a.against:
        compare(a, res)


if __name__ == '__main__':
    main()
