"""Roadmap files: a planner's roadmap written to ``.npz`` and read back, bit for bit, on the same problem only.

A file holds the samples in draw order, the node numbering, every candidate
edge with what is known of it (checked, accepted, the blocking obstacle),
the planner and its settings, the sampler's counts, and where the sample
stream started (the seed's generator state), so that a loaded roadmap can
grow on with the samples a roadmap never saved would have drawn. Everything
else (the embedding, the KD-tree, the edge lengths and the adjacency) is
computed again from these, in the same order as when the roadmap was built,
so a loaded roadmap answers a query with the same bits.

It also holds the problem's fingerprint
(:attr:`scara.planning.problem.Problem.fingerprint`: the space, the metric,
the edge check and its step, the elbow branch, the map's bounds and
obstacles, the arm). Reading it on a problem with another fingerprint is a
``ValueError`` that names what differs. Nothing is unpickled: the arrays are
plain numbers and the rest is JSON.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from .roadmap import Candidates, Roadmap

#: The file format's version; a file of another version is refused.
FORMAT = 1
_ARRAYS = ("samples", "draw_index", "a", "b", "ok", "blocked_by", "checked")


def seed_state(seed) -> dict:
    """Where a sample stream starts, as JSON: the generator's seed sequence and its bit generator's state."""
    gen = np.random.default_rng(seed)
    seq = gen.bit_generator.seed_seq
    return {"bit_generator": type(gen.bit_generator).__name__, "state": gen.bit_generator.state,
            "entropy": seq.entropy, "spawn_key": list(seq.spawn_key), "pool_size": seq.pool_size,
            "n_children_spawned": seq.n_children_spawned}


def sampler_generator(state: dict) -> np.random.Generator:
    """A :class:`numpy.random.Generator` in the state :func:`seed_state` recorded (its spawned children too)."""
    seq = np.random.SeedSequence(state["entropy"], spawn_key=tuple(state["spawn_key"]), pool_size=state["pool_size"],
                                 n_children_spawned=state["n_children_spawned"])
    bit_generator = getattr(np.random, state["bit_generator"])(seq)
    bit_generator.state = state["state"]
    return np.random.Generator(bit_generator)


def write_roadmap(path, planner, samples: np.ndarray, grown: list[int], start_state: dict) -> None:
    """Write ``planner``'s roadmap to ``path`` (module docstring)."""
    rm = planner.roadmap
    c = rm.candidates
    meta = {"format": FORMAT, "fingerprint": planner.problem.fingerprint, "problem": planner.problem.identity(),
            "planner": planner.name, "k": planner.k, "sampler": planner.sampler, "try_direct": planner.try_direct,
            "seed": planner.seed, "seed_state": start_state, "grown": list(grown), "n_drawn": rm.n_drawn,
            "validity_checks": rm.validity_checks, "edges_checked": rm.edges_checked, "build_seconds": rm.seconds}
    with open(path, "wb") as f:
        np.savez(f, meta=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8), samples=samples,
                 draw_index=rm.draw_index, a=c.a, b=c.b, ok=c.ok, blocked_by=c.blocked_by, checked=c.checked)


def read_roadmap(path, problem, planners: dict):
    """The planner saved in ``path``, on ``problem`` (one of ``planners``, by name), its roadmap rebuilt from the file."""
    t0 = time.perf_counter()
    try:
        with np.load(Path(path), allow_pickle=False) as data:
            meta = json.loads(bytes(data["meta"]).decode())
            arrays = {key: data[key] for key in _ARRAYS}
    except (OSError, KeyError, ValueError) as exc:
        raise ValueError(f"{path}: not a roadmap file ({exc})") from None
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: roadmap file format {meta.get('format')!r}, this version reads {FORMAT}")
    if meta["fingerprint"] != problem.fingerprint:
        raise ValueError(f"{path}: the roadmap was built on another problem: {_differences(meta['problem'], problem.identity())}")
    planner = planners[meta["planner"]](problem, k=meta["k"], sampler=meta["sampler"], try_direct=meta["try_direct"],
                                        seed=0)
    planner.seed, planner._seed_state, planner._grown = meta["seed"], meta["seed_state"], list(meta["grown"])
    samples = arrays["samples"]
    draw_index = arrays["draw_index"]
    metric = problem.metric
    emb = metric.embed(samples)[draw_index]  # as the build computed it: embedded in draw order, then renumbered
    points = samples[draw_index]
    candidates = Candidates(arrays["a"], arrays["b"], arrays["ok"], arrays["blocked_by"], arrays["checked"])
    settings = planner.settings(len(samples))
    roadmap = Roadmap(problem, settings, points, draw_index, emb, metric.tree(emb), candidates,
                      planner.neighbour_rule(), seed=meta["seed"], n_drawn=meta["n_drawn"],
                      validity_checks=meta["validity_checks"], edges_checked=meta["edges_checked"], seconds={})
    roadmap.seconds = {"load": time.perf_counter() - t0}
    planner._samples, planner.roadmap = samples, roadmap
    return planner


def _differences(saved: dict, here: dict) -> str:
    """Which parts of two problem identities differ, in words."""
    keys = sorted(set(saved) | set(here))
    diff = [key for key in keys if saved.get(key) != here.get(key)]
    parts = [key for key in diff if isinstance(saved.get(key), (list, dict)) or isinstance(here.get(key), (list, dict))]
    words = [f"different {' and '.join(k.replace('_', ' ') for k in parts)}"] if parts else []
    for key in diff:
        if key not in parts:
            words.append(f"{key} {_readable(saved.get(key))!r} in the file, {_readable(here.get(key))!r} here")
    return "; ".join(words)


def _readable(value):
    """A float written as ``float.hex`` (:meth:`~scara.planning.problem.Problem.identity`) as a float again."""
    if isinstance(value, str) and value.startswith(("0x", "-0x")):
        return float.fromhex(value)
    return value
