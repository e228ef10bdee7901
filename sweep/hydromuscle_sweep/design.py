"""Designs of a group's parameters: each turns the group's parameter specs into a list of
cases (dicts name -> value).

- ``grid``: the cartesian product of the axes (lists, or ``{from, to, count}`` evenly
  spaced; a key naming several variables, ``"a, b"``, varies them together over a list
  of tuples);
- ``list``: the axes zipped (all the same length): case i takes every axis's i-th value;
- ``latin_hypercube``: ``samples`` cases, each axis cut into ``samples`` equal strata
  (``{min, max}``) or its list cycled over the strata, one draw per stratum, strata
  shuffled per axis (``seed``);
- ``random``: ``samples`` independent uniform draws in ``{min, max}`` or choices from a
  list (``seed``).

Integer variables drawn from a range are rounded to the nearest integer. Generated
floats are rounded to 12 significant digits so that a grid's 0.8 is 0.8 in the table.
"""

import itertools

import numpy as np

DESIGNS = ("grid", "list", "latin_hypercube", "random")


def tidy(x):
    """A generated float rounded to 12 significant digits."""
    return float(f"{x:.12g}")


class Axis:
    """One parameter axis: the variables it sets (`names`, several for a joint axis) and
    either `values` (tuples, one entry per name) or a range (`lo`, `hi`, and for a grid
    `count`). `integer` marks integer variables (single-name ranges only)."""

    def __init__(self, names, values=None, lo=None, hi=None, count=None, integer=False):
        self.names, self.values, self.lo, self.hi, self.count, self.integer = names, values, lo, hi, count, integer

    def grid_values(self):
        """The axis's values as tuples, a range spread evenly over `count` points."""
        if self.values is not None:
            return self.values
        if self.count == 1:
            pts = [self.lo]
        else:
            pts = [self.lo + i * (self.hi - self.lo) / (self.count - 1) for i in range(self.count)]
        return [(self._cast(p),) for p in pts]

    def _cast(self, x):
        return int(round(x)) if self.integer else tidy(x)

    def draw(self, u):
        """The value at `u` in [0, 1) (a tuple)."""
        if self.values is not None:
            return self.values[min(int(u * len(self.values)), len(self.values) - 1)]
        return (self._cast(self.lo + u * (self.hi - self.lo)),)

    def __len__(self):
        return len(self.grid_values())


def expand(design, axes, samples=None, seed=None):
    """The cases of one group: a list of dicts name -> value."""
    if not axes:
        return [{}]
    if design == "grid":
        combos = itertools.product(*[a.grid_values() for a in axes])
    elif design == "list":
        combos = zip(*[a.grid_values() for a in axes])
    elif design == "latin_hypercube":
        rng = np.random.default_rng(seed)
        cols = []
        for a in axes:
            u = (rng.permutation(samples) + rng.random(samples)) / samples
            cols.append([a.draw(x) for x in u])
        combos = zip(*cols)
    elif design == "random":
        rng = np.random.default_rng(seed)
        cols = [[a.draw(x) for x in rng.random(samples)] for a in axes]
        combos = zip(*cols)
    else:
        raise ValueError(design)
    out = []
    for combo in combos:
        case = {}
        for a, vals in zip(axes, combo):
            case.update(zip(a.names, vals))
        out.append(case)
    return out
