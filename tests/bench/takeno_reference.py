#!/usr/bin/env python3
"""Takeno et al.'s own optimisers on issue 11's protocol, for as many seeds as ours.

The Takeno et al. figures of shared/reference/peer-results.md are means over seeds 0-4 of their
code (CyberAgentAILab/preferentialBO) with 12 initial duels of 24 uniform points and 15
iterations. This script runs their optimisers on that protocol for any seeds, so their mean over
the 30 seeds `tests/bench/regret_suite.py` runs of ours can be set beside it. It carries none of
their code: it imports the src/ package of a checkout of their repository, stands in for the part
of GPy that package uses (an ARD RBF kernel of variance 1) and for tqdm and matplotlib, and brings
its own test functions, the standard ones as in engine/testfunc. (Their test_functions.Levy
computes its middle sum and does not add it; peer-results' levy4 figures are those of the standard
function: with it this script prints their 0.811 ± 0.241 for HB-UCB, seeds 0-4.)

The loop is their experiments/preferential_bayesopt_exp.py's, in the same order of random draws:
numpy's global seed, the 24 initial points drawn uniformly, the winner of each pair by the
noise-free function, lengthscales selected before the loop and after every 10th duel, at each
iteration the duel of `next_input`. Per seed it prints one JSON line: the regret of the first point
x1 at each iteration (what their script records; x1 is the current best or the training point of
highest posterior mean) and of the best point evaluated so far (initial points included, what the
peer figures and our bench report), and the seconds it took. At the end: the mean ± s.e. of both.
With --initial-from, the initial duels of each seed are those of one of our bench runs, so their
method and ours start from the same 24 points and can be compared seed by seed.

Needs python3-numpy and python3-scipy (Debian packages). For example:
  python3 tests/bench/takeno_reference.py ~/preferentialBO --function branin --method HB-UCB \
      --seeds 0-29 > hb-ucb-branin.jsonl
"""
import argparse
import importlib
import importlib.util
import json
import math
import os
import sys
import time
import types
import warnings

import numpy as np

from bench_stats import mean_se  # beside this script

# Method -> (optimiser class, GP model, first acquisition, second acquisition), as their script.
METHODS = {
    'LA-EI': ('PreferentialBO_GaussApprox', 'Laplace', 'max_mean', 'EI'),
    'EP-MUC': ('PreferentialBO_GaussApprox', 'EP', 'max_mean', 'MUC'),
    'HB-EI': ('PreferentialBO_HallucinationBeliever', 'Gibbs', 'current_best', 'EI'),
    'HB-UCB': ('PreferentialBO_HallucinationBeliever', 'Gibbs', 'current_best', 'UCB'),
    'DuelTS': ('PreferentialBO_HallucinationBeliever', 'Gibbs', 'current_best', 'TS'),
    'DuelUCB': ('PreferentialBO_MCMC', 'Gibbs', 'current_best', 'UCB'),
    'EIIG': ('PreferentialBO_MCMC', 'Gibbs', 'current_best', 'EIIG'),
}


def branin(x):
    b, c, t = 5.1 / (4 * math.pi ** 2), 5 / math.pi, 1 / (8 * math.pi)
    return (x[:, 1] - b * x[:, 0] ** 2 + c * x[:, 0] - 6) ** 2 + 10 * (1 - t) * np.cos(x[:, 0]) + 10


HARTMANN6_A = np.array([[10, 3, 17, 3.5, 1.7, 8], [0.05, 10, 17, 0.1, 8, 14],
                        [3, 3.5, 1.7, 10, 17, 8], [17, 8, 0.05, 10, 0.1, 14]])
HARTMANN6_P = 1e-4 * np.array([[1312, 1696, 5569, 124, 8283, 5886],
                               [2329, 4135, 8307, 3736, 1004, 9991],
                               [2348, 1451, 3522, 2883, 3047, 6650],
                               [4047, 8828, 8732, 5743, 1091, 381]])
HARTMANN6_ALPHA = np.array([1.0, 1.2, 3.0, 3.2])


def hartmann6(x):
    inner = ((x[:, None, :] - HARTMANN6_P[None]) ** 2 * HARTMANN6_A[None]).sum(axis=2)
    return -(HARTMANN6_ALPHA * np.exp(-inner)).sum(axis=1)


def levy(x):
    w = 1 + (x - 1) / 4
    middle = ((w[:, :-1] - 1) ** 2 * (1 + 10 * np.sin(np.pi * w[:, :-1] + 1) ** 2)).sum(axis=1)
    last = (w[:, -1] - 1) ** 2 * (1 + np.sin(2 * np.pi * w[:, -1]) ** 2)
    return np.sin(np.pi * w[:, 0]) ** 2 + middle + last


def ackley(x):
    d = x.shape[1]
    return (-20 * np.exp(-0.2 * np.sqrt((x ** 2).sum(axis=1) / d))
            - np.exp(np.cos(2 * np.pi * x).sum(axis=1) / d) + 20 + math.e)


# name -> (cost to minimise, lower bound, upper bound, dimension, minimum)
FUNCTIONS = {
    'branin': (branin, np.array([-5.0, 0.0]), np.array([10.0, 15.0]), 0.397887357729738),
    'hartmann6': (hartmann6, np.zeros(6), np.ones(6), -3.32236801141551),
    'levy4': (levy, -10 * np.ones(4), 10 * np.ones(4), 0.0),
    'ackley4': (ackley, -32.768 * np.ones(4), 32.768 * np.ones(4), 0.0),
}


class _Param:
    """GPy's Param as their package reads it: `.values` and arithmetic."""

    def __init__(self, v):
        self.values = np.asarray(v, dtype=float)

    def __array__(self, dtype=None):
        return self.values if dtype is None else self.values.astype(dtype)

    def __sub__(self, o):
        return self.values - o

    def __rsub__(self, o):
        return o - self.values


class _Rbf:
    """GPy.kern.RBF: variance * exp(-|(x - y) / lengthscale|^2 / 2), ARD."""

    def __init__(self, input_dim, lengthscale=1.0, variance=1.0, ARD=True):
        scales = np.asarray(lengthscale, dtype=float).ravel()
        if scales.size == 1:
            scales = np.full(input_dim, scales[0])
        self.lengthscale = _Param(scales)
        self.variance = _Param(np.array(variance, dtype=float))

    def K(self, X, X2=None):
        a = np.atleast_2d(X) / self.lengthscale.values
        b = a if X2 is None else np.atleast_2d(X2) / self.lengthscale.values
        d2 = (a ** 2).sum(1)[:, None] + (b ** 2).sum(1)[None, :] - 2 * a @ b.T
        return self.variance.values * np.exp(-0.5 * np.maximum(d2, 0))

    def Kdiag(self, X):
        return np.full(np.atleast_2d(X).shape[0], float(self.variance.values))


def install_stand_ins():
    gpy = types.ModuleType('GPy')
    gpy.kern = types.SimpleNamespace(RBF=_Rbf)
    tqdm = types.ModuleType('tqdm')
    tqdm.tqdm = lambda it=None, *a, **k: it
    mpl = types.ModuleType('matplotlib')
    mpl.use = lambda *a, **k: None
    pyplot = types.ModuleType('matplotlib.pyplot')
    mpl.pyplot = pyplot
    for name, mod in (('GPy', gpy), ('tqdm', tqdm), ('matplotlib', mpl),
                      ('matplotlib.pyplot', pyplot)):
        sys.modules.setdefault(name, mod)


def load_their_package(checkout):
    src = os.path.join(checkout, 'src')
    init = os.path.join(src, '__init__.py')
    if not os.path.isfile(os.path.join(src, 'preferential_bayesian_opt.py')):
        sys.exit(f'takeno_reference: {checkout} is not a checkout of CyberAgentAILab/preferentialBO '
                 '(no src/preferential_bayesian_opt.py)')
    install_stand_ins()
    spec = importlib.util.spec_from_file_location('takeno_src', init,
                                                  submodule_search_locations=[src])
    package = importlib.util.module_from_spec(spec)
    sys.modules['takeno_src'] = package
    spec.loader.exec_module(package)
    return importlib.import_module('takeno_src.preferential_bayesian_opt')


def initial_points_of(bench_json):
    """seed -> the 2K points of the initial duels of a `prefpush bench` run (a, b of each)."""
    d = json.load(open(bench_json))
    out = {}
    for run in d['methods'][0]['runs']:
        out[run['seed']] = np.array([p for du in run['duels'] if not du['by_method']
                                     for p in (du['a'], du['b'])], dtype=float)
    return d['problem'], out


def run_seed(bo, function, method, seed, duels, iters, given=None):
    cost, lo, hi, minimum = FUNCTIONS[function]
    utility = lambda x: -cost(np.atleast_2d(x)).reshape(-1, 1)  # their functions are maximised
    d = lo.size
    bounds = np.array([lo, hi])
    interval = hi - lo
    kernel_bounds = np.array([interval * 1e-1, interval / 2.0])
    np.random.seed(seed)
    x_init = np.random.rand(2 * duels, d) * interval + lo
    if given is not None:  # the same draws are made, so what follows draws the same numbers
        x_init = given
    y_init = utility(x_init)
    order = np.argsort(y_init.reshape(duels, 2, 1), axis=1)
    x_sorted = np.take_along_axis(x_init.reshape(duels, 2, d), order, axis=1)[:, ::-1, :]
    x_sorted = x_sorted.reshape(duels, 2 * d)
    kernel = _Rbf(d, lengthscale=0.5 * (kernel_bounds[1] - kernel_bounds[0]) + kernel_bounds[0])
    class_name, model, first, second = METHODS[method]
    optimiser = getattr(bo, class_name)(x_sorted, bounds, kernel, kernel_bounds, 1e-2,
                                        GPmodel=model)
    optimiser.GPmodel.model_selection()
    best = float(y_init.max())
    regret_x1, regret_best = [], []
    start = time.time()
    for i in range(iters + 1):
        x1, x2 = optimiser.next_input(first_acq=first, second_acq=second)
        regret_x1.append(float(cost(np.atleast_2d(x1))[0] - minimum))
        regret_best.append(-best - minimum)
        if i == iters:
            break
        y = utility(np.r_[x1, x2]).ravel()
        best = max(best, float(y.max()))
        if y[0] > y[1]:
            optimiser.update(X_win=x1, X_loo=x2)
        else:
            optimiser.update(X_win=x2, X_loo=x1)
        if (i + 1) % 10 == 0:
            optimiser.GPmodel.model_selection()
        print(f'  seed {seed}: duel {i + 1}/{iters}', file=sys.stderr, flush=True)
    return {'function': function, 'method': method, 'seed': seed, 'regret_x1': regret_x1,
            'regret_best': regret_best, 'seconds': time.time() - start,
            'initial_from_bench': given is not None}


def seed_range(text):
    try:
        if '-' in text:
            lo, hi = (int(v) for v in text.split('-', 1))
            if lo <= hi:
                return range(lo, hi + 1)
        else:
            return range(int(text), int(text) + 1)
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f'seeds must be N or N-M with N <= M, not {text!r}')


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('checkout', help='a checkout of CyberAgentAILab/preferentialBO')
    p.add_argument('--function', required=True, choices=sorted(FUNCTIONS))
    p.add_argument('--method', required=True, choices=sorted(METHODS))
    p.add_argument('--seeds', type=seed_range, default=seed_range('0-29'))
    p.add_argument('--duels', type=int, default=12, help='initial duels (default 12)')
    p.add_argument('--iters', type=int, default=15, help='duels after them (default 15)')
    p.add_argument('--initial-from', metavar='BENCH_JSON',
                   help='take each seed\'s initial duels from this `prefpush bench --json` result '
                        'of the same function (a paired comparison with our method), instead of '
                        'drawing them as their script does')
    a = p.parse_args()
    if a.duels < 1 or a.iters < 0:
        p.error('--duels must be at least 1 and --iters at least 0')
    given = {}
    if a.initial_from:
        problem, given = initial_points_of(a.initial_from)
        if problem != a.function:
            p.error(f'--initial-from holds a run of {problem}, not of {a.function}')
        for seed in a.seeds:
            if seed not in given or given[seed].shape != (2 * a.duels, FUNCTIONS[a.function][1].size):
                p.error(f'--initial-from has no {a.duels} initial duels for seed {seed}')
    # Their code divides by zero in far tails and draws 20 d Sobol points (not a power of 2);
    # numpy's and scipy's warnings about it would bury the progress lines.
    np.seterr(all='ignore')
    warnings.filterwarnings('ignore', message='The balance properties of Sobol')
    bo = load_their_package(a.checkout)
    x1, best = [], []
    for seed in a.seeds:
        r = run_seed(bo, a.function, a.method, seed, a.duels, a.iters, given.get(seed))
        print(json.dumps(r), flush=True)
        x1.append(r['regret_x1'][-1])
        best.append(r['regret_best'][-1])
        print(f'seed {seed}: regret of x1 {x1[-1]:.4g}, of the best point {best[-1]:.4g} '
              f'({r["seconds"]:.0f} s)', file=sys.stderr, flush=True)
    (mx, sx), (mb, sb) = mean_se(x1), mean_se(best)
    print(f'{a.method} on {a.function}, {len(best)} seeds, after {a.iters} duels: regret of the '
          f'best point {mb:.3g} ± {sb:.2g}, of x1 {mx:.3g} ± {sx:.2g}', file=sys.stderr)


if __name__ == '__main__':
    main()
