"""Evaluations CMA-ES needs to reach f < 1e-8 on the 10-D sphere and Rosenbrock functions,
from the start of Hansen's tutorial code (purecmaes.m: x0 uniform in [0, 1)^10, sigma0 = 0.3),
median over 11 seeds, by pycma's purecma (the tutorial's algorithm) and by pycma's full
CMAEvolutionStrategy with its defaults."""
import random, statistics, warnings
warnings.filterwarnings("ignore")
import numpy as np
import cma
from cma.more_algorithms import purecma

def sphere(x): return sum(v * v for v in x)
def rosen(x): return sum(100 * (x[i] ** 2 - x[i + 1]) ** 2 + (x[i] - 1) ** 2 for i in range(len(x) - 1))

def pure(f, seed):
    random.seed(seed)
    x0 = [random.random() for _ in range(10)]
    es = purecma.CMAES(x0, 0.3, ftarget=1e-8, maxfevals=1e5)
    while not es.stop():
        X = es.ask(); es.tell(X, [f(x) for x in X])
    return es.counteval, es.best.f

def full(f, seed):
    rng = np.random.default_rng(seed)
    x0 = rng.random(10)
    es = cma.CMAEvolutionStrategy(x0, 0.3, {"seed": seed, "ftarget": 1e-8, "verbose": -9, "maxfevals": 1e5})
    while not es.stop():
        X = es.ask(); es.tell(X, [f(x) for x in X])
    return es.countevals, es.best.f

for name, f in [("sphere", sphere), ("rosenbrock", rosen)]:
    for label, run in [("purecma", pure), ("pycma", full)]:
        got = [run(f, s) for s in range(1, 12)]
        ev = [e for e, _ in got]
        print(name, label, "median", statistics.median(ev), "all", ev, "reached", sum(b < 1e-8 for _, b in got))
