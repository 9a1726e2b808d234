"""Designs: the runs of a study as a list of points {factor name: level}.

* grid: every combination of the levels (product over factors, in file order);
* ofat: the baseline (every factor at its baseline), then each factor through its other levels
  with the others at baseline: 1 + sum(n_i - 1) runs;
* lhs: ``samples`` points of a Latin hypercube (scipy.stats.qmc.LatinHypercube, ``seed``) scaled to
  each factor's range (``sampling = "log"``: uniform in the logarithm, for scale factors);
* points: the [[points]] tables, factors not named at their baseline.
"""

from __future__ import annotations

import itertools

import numpy as np


def expand(study) -> list[dict[str, float]]:
    fs = study.factors
    if study.design == "grid":
        return [
            dict(zip([f.name for f in fs], combo, strict=True))
            for combo in itertools.product(*(f.levels for f in fs))
        ]
    if study.design == "ofat":
        base = {f.name: f.baseline for f in fs}
        out = [dict(base)]
        for f in fs:
            out += [{**base, f.name: v} for v in f.levels if v != f.baseline]
        return out
    if study.design == "lhs":
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=len(fs), seed=np.random.default_rng(study.seed)).random(study.samples)
        log = np.array([f.sampling == "log" for f in fs])
        lo = np.array([np.log(f.range[0]) if g else f.range[0] for f, g in zip(fs, log, strict=True)])
        hi = np.array([np.log(f.range[1]) if g else f.range[1] for f, g in zip(fs, log, strict=True)])
        x = qmc.scale(u, lo, hi)
        x[:, log] = np.exp(x[:, log])
        return [{f.name: float(v) for f, v in zip(fs, row, strict=True)} for row in x]
    if study.design == "points":
        base = {f.name: f.baseline for f in fs}
        return [{**base, **p} for p in study.points]
    raise ValueError(f"unknown design {study.design}")
