"""Exact rational reference of the contact sums and the grasp rule (TASK.md §6).

Weights are parsed from their decimal text with ``fractions.Fraction`` so every sum is exact;
batched sums use integer numerators over the common denominator of all weights.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np


def exact(value: float) -> Fraction:
    """The decimal a YAML author meant: Fraction(repr(0.65)) == 13/20 exactly."""
    return Fraction(repr(float(value)))


def grasp_exact(active, weights, thumb, threshold) -> bool:
    """One subset: thumb sensor in contact and exact non-thumb sum strictly above threshold."""
    nonthumb = sum(
        (exact(w) for a, w, t in zip(active, weights, thumb, strict=True) if a and not t), Fraction(0)
    )
    thumb_on = any(a and t for a, t in zip(active, thumb, strict=True))
    return thumb_on and nonthumb > exact(threshold)


def exact_sums(contact: np.ndarray, weights, thumb, threshold):
    """Exact sums for a batch of subsets.

    Args:
        contact: bool (N, S).
    Returns:
        dict of weighted, thumb_weighted, nonthumb_weighted as Fractions' numerators over ``den``
        (int64 arrays), ``den``, count (N,), grasp (N,) bool.
    """
    fracs = [exact(w) for w in weights] + [exact(threshold)]
    den = math.lcm(*(f.denominator for f in fracs))
    numer = np.array([int(f * den) for f in fracs[:-1]], dtype=np.int64)
    thr = int(fracs[-1] * den)
    thumb = np.asarray(thumb, dtype=bool)
    c = contact.astype(np.int64)
    weighted = c @ numer
    thumb_weighted = c[:, thumb] @ numer[thumb]
    nonthumb = weighted - thumb_weighted
    grasp = (c[:, thumb].sum(axis=1) > 0) & (nonthumb > thr)
    return {
        "den": den,
        "weighted": weighted,
        "thumb_weighted": thumb_weighted,
        "nonthumb_weighted": nonthumb,
        "count": c.sum(axis=1),
        "grasp": grasp,
    }


def nearest_float32(numerators: np.ndarray, den: int) -> np.ndarray:
    """Correctly rounded float32 of numerators / den, decided with exact rational comparisons."""
    values, inverse = np.unique(numerators, return_inverse=True)
    rounded = []
    for n in values:
        target = Fraction(int(n), den)
        guess = np.float32(float(target))
        candidates = [
            np.nextafter(guess, np.float32(-np.inf)),
            guess,
            np.nextafter(guess, np.float32(np.inf)),
        ]
        rounded.append(min(candidates, key=lambda f: abs(Fraction(float(f)) - target)))
    return np.array(rounded, dtype=np.float32)[inverse]


def all_subsets(sensor_count: int) -> np.ndarray:
    """Every subset of ``sensor_count`` sensors as a bool (2**S, S) array; row j has bit s of j."""
    j = np.arange(2**sensor_count, dtype=np.int64)[:, None]
    return ((j >> np.arange(sensor_count)) & 1).astype(bool)
