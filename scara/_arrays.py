"""Input checks that every layer uses (arrays of pairs, positive integers and numbers, seeds), and one index expansion."""

from __future__ import annotations

import numpy as np


def as_pairs(a, name: str) -> np.ndarray:
    """``a`` as a float array of shape (..., 2) with only finite values.

    Raises ``ValueError`` naming ``name`` otherwise, so that no NaN or
    infinity enters a computation unnoticed.
    """
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers of shape (..., 2), got {a!r}") from None
    if arr.ndim == 0 or arr.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values")
    return arr


def check_positive_int(value, name: str) -> int:
    """``value`` as an int, or a ``ValueError`` naming ``name`` unless it is an integer >= 1 (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def check_positive_float(value, name: str) -> float:
    """``value`` as a float, or a ``ValueError`` naming ``name`` unless it is a finite number > 0 (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {value!r}")
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def check_seed(seed, name: str = "seed") -> None:
    """A ``ValueError`` naming ``name`` unless ``seed`` is an integer >= 0 or a :class:`numpy.random.Generator`."""
    if isinstance(seed, np.random.Generator):
        return
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"{name} must be a non-negative integer or a numpy Generator, got {seed!r}")


def expand_counts(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For ``counts`` (M,), the owner ``i`` and the index ``0 .. counts[i] - 1`` of every one of ``sum(counts)``
    items, in order (int64 each): ``counts = [2, 1]`` gives owners ``[0, 0, 1]`` and indices ``[0, 1, 0]``."""
    owner = np.repeat(np.arange(len(counts), dtype=np.int64), counts)
    within = np.arange(len(owner), dtype=np.int64) - np.repeat(np.cumsum(counts) - counts, counts)
    return owner, within
