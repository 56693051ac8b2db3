"""Interleaved timing for the benchmarks: every route warmed up first, repetitions interleaved,
min/median/max and ratios measured in one run (issue 22 item 6).

On a shared machine the load drifts while a benchmark runs; timing route A's repetitions, then
route B's, charges the drift to their ratio, and timing the first route cold charges it with the
warm-up.  Here each repetition times every route once, in turn, after one untimed call of each.
"""
from __future__ import annotations

import os
import statistics
import time
from typing import Callable, Mapping

__all__ = ["interleaved", "spread", "ratio_line", "children_cpu"]


def interleaved(routes: Mapping[str, Callable[[], object]], repeat: int, warmup: int = 1) -> dict[str, list[float]]:
    """Seconds of each of ``repeat`` calls of every route, the routes in turn each repetition."""
    for _ in range(warmup):
        for f in routes.values():
            f()
    samples = {name: [] for name in routes}
    for _ in range(repeat):
        for name, f in routes.items():
            start = time.perf_counter()
            f()
            samples[name].append(time.perf_counter() - start)
    return samples


def spread(values) -> str:
    """``min / median / max`` of ``values``."""
    values = list(values)
    return f"{min(values):.4g} / {statistics.median(values):.4g} / {max(values):.4g}"


def ratio_line(name: str, samples: list[float], base: list[float], unit: str = "s") -> str:
    """A route's seconds and its ratio to ``base``, each as min / median / max (the ratio of the
    repetitions timed side by side, so that the load both saw cancels)."""
    ratios = [a / b for a, b in zip(samples, base)]
    return f"{name}: {spread(samples)} {unit}; ratio {spread(ratios)}"


def children_cpu() -> float:
    """CPU seconds (user + system) of this process's finished children: a build timed as the
    difference around its ``subprocess.run``, latexmk's included; the machine's other load
    changes it far less than wall time."""
    t = os.times()
    return t.children_user + t.children_system
