"""Input coercion shared by the numeric modules."""

from __future__ import annotations

import numpy as np


def as_pairs(a, name: str) -> np.ndarray:
    """``a`` as a float array of shape (..., 2) with only finite values.

    Raises ``ValueError`` naming ``name`` otherwise, so that no NaN or
    infinity enters a computation unnoticed.
    """
    arr = np.asarray(a, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values")
    return arr
