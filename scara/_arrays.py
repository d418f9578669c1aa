"""Input checks that every layer uses: arrays of pairs, positive integers, seeds."""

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


def check_seed(seed, name: str = "seed") -> None:
    """A ``ValueError`` naming ``name`` unless ``seed`` is an integer >= 0 or a :class:`numpy.random.Generator`."""
    if isinstance(seed, np.random.Generator):
        return
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"{name} must be a non-negative integer or a numpy Generator, got {seed!r}")
