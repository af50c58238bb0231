#!/usr/bin/env python3
"""Where the methods' first points and final winners stand, read from the duel logs of bench JSON.

For each file (a `prefpush bench --json` result) and method it prints:
  first = best   runs whose first point chosen by the method is the best push of the initial duels
                 (a winner-stays method starts from a stored push; ep-muc and free eubo from a new
                 point, which never counts)
  no better      runs whose method duels found no push better than the best initial one, and the
                 share of the mean regret (of the best push) those runs make
  best / rec / last winner
                 mean regret (cost when the minimum is unknown) of the best push, of the
                 recommendation, and of the winner of the last duel (its observed cost; on the
                 noisy pusher that is one noisy push, so the column is left out there)

  python3 tests/bench/incumbents.py RESULT.json [MORE.json ...]
"""
import json
import statistics
import sys


def winner(duel):
    return ('a', duel['a']) if duel['outcome'] == 'a_better' else ('b', duel['b'])


def method_rows(result):
    minimum = result['minimum']
    shift = minimum if minimum is not None else 0.0
    noisy_pushes = result['problem'].startswith('pusher')
    for m in result['methods']:
        runs = m['runs']
        first_best = no_better = 0
        no_better_regret = 0.0
        last = []
        for r in runs:
            initial = [d for d in r['duels'] if not d['by_method']]
            chosen = [d for d in r['duels'] if d['by_method']]
            best_initial = min(min(d['cost_a'], d['cost_b']) for d in initial)
            if chosen and not chosen[0]['a_is_new'] and chosen[0]['cost_a'] == best_initial:
                first_best += 1
            if r['best_cost'][-1] == r['best_cost'][0]:
                no_better += 1
                no_better_regret += r['best_cost'][-1] - shift
            if chosen:
                side, _ = winner(r['duels'][-1])
                last.append(r['duels'][-1]['cost_' + side] - shift)
        n = len(runs)
        best = statistics.mean(r['best_cost'][-1] - shift for r in runs)
        rec = statistics.mean(r['recommended_cost'] - shift for r in runs)
        yield {
            'method': m['name'], 'runs': n, 'first_best': first_best, 'no_better': no_better,
            'no_better_share': no_better_regret / n, 'best': best, 'rec': rec,
            'last': None if noisy_pushes or not last else statistics.mean(last)}


def main(paths):
    if not paths:
        print(__doc__, file=sys.stderr)
        return 2
    for path in paths:
        with open(path) as f:
            result = json.load(f)
        unit = 'regret' if result['minimum'] is not None else 'cost'
        print(f'\n{path} ({result["problem"]}, {unit})\n')
        print('| method | first = best | no better | their share of the mean | best | rec |'
              ' last winner |')
        print('|---|---|---|---|---|---|---|')
        for row in method_rows(result):
            last = '-' if row['last'] is None else f'{row["last"]:.3g}'
            print(f'| {row["method"]} | {row["first_best"]}/{row["runs"]} | {row["no_better"]} |'
                  f' {row["no_better_share"]:.3g} | {row["best"]:.3g} | {row["rec"]:.3g} |'
                  f' {last} |')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
