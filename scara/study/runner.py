"""The runner: many independent tasks, in chunks, in this process, in worker processes or on a dask cluster.

Both studies run on it: the sweep's grid of plans (:mod:`scara.study.sweep`) and the online episode table
(:mod:`scara.study.episodes`). What they share lives here, once:

* the backend (:class:`Runner`): ``jobs = 1`` runs the tasks in this process, one after the other;
  ``jobs > 1`` in joblib's process pool (loky) with ``inner_max_num_threads=1``, so that each worker's BLAS
  and OpenMP pools get one thread (set in the workers only); ``scheduler="tcp://host:8786"`` on a
  dask.distributed cluster (``joblib.parallel_config(backend="dask")`` with a client of its own, not set as
  the process's default), which is first asked who it is (:func:`probe_scheduler`), within a time bound, so
  that a wrong address fails in seconds with :class:`SchedulerError`;
* the jobs cap (:func:`cap_jobs`): never more workers than tasks or cores;
* the chunking (:func:`chunk_size`, :func:`chunks`): several items per task, so that each task's overhead
  is spread, yet enough tasks per worker that the last ones finish close together;
* the progress bar (:func:`progress_bar`): tqdm on stderr (a widget in a notebook), shown on a terminal
  only unless asked;
* Ctrl-C: a ``KeyboardInterrupt`` while tasks run ends the pool (joblib terminates its workers) and goes
  on to the caller, which saves what it has; :class:`Interrupted` carries what was saved;
* the table files (:func:`write_table`): Parquet and a CSV twin, each written through a temporary file, so
  that an interrupted write never leaves half a table.

A task's result depends only on its arguments, never on the worker that ran it or the order in which tasks
finish: the callers put the results in their own order, so their tables are the same bits for any number
of workers.
"""

from __future__ import annotations

import asyncio
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd

#: Each task is a chunk of consecutive items (the results do not depend on it): about this many chunks per
#: worker, so that the last ones finish close together, and at most :data:`MAX_CHUNK` items per chunk.
CHUNKS_PER_WORKER = 32
MAX_CHUNK = 32
#: Seconds allowed to reach a dask scheduler, to hear from it, and to find a worker there.
CONNECT_TIMEOUT_S = 3.0


class SchedulerError(ConnectionError):
    """The dask scheduler cannot be reached, does not answer as one, or has no workers; the message names its
    address."""


class TableWriteError(OSError):
    """The table could not be written (a full disk, ...); the message names the file."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C while a study ran: ``saved`` rows are in the file ``path`` (``saved = 0``: nothing was written
    there, ``path`` None: no file was asked for); ``total`` is the study's row count."""

    def __init__(self, saved: int, total: int, path: str | None):
        super().__init__(f"interrupted with {saved} of {total} rows saved in {path}")
        self.saved, self.total, self.path = saved, total, path


def cores() -> int:
    """The machine's core count (:func:`os.cpu_count`; 1 when it is unknown)."""
    return os.cpu_count() or 1


def cap_jobs(jobs: int, n_tasks: int) -> int:
    """``jobs`` capped at the task count and the core count (at least 1): more workers than either only wait,
    each with its own process and semaphores."""
    return max(1, min(int(jobs), int(n_tasks), cores()))


def check_jobs(jobs) -> int:
    """``jobs`` if it is an integer >= 1, else a ``ValueError`` naming it."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs must be an integer >= 1, got {jobs!r}")
    return jobs


def chunk_size(n_items: int, workers: int) -> int:
    """Items per task: about :data:`CHUNKS_PER_WORKER` tasks per worker, 1 to :data:`MAX_CHUNK` items each."""
    return max(1, min(MAX_CHUNK, n_items // (CHUNKS_PER_WORKER * max(1, workers))))


def chunks(items: list, size: int) -> list[list]:
    """``items`` in consecutive pieces of ``size`` (the last may be shorter), in order."""
    return [items[a:a + size] for a in range(0, len(items), size)]


def progress_bar(total: int, *, initial: int = 0, desc: str, unit: str, progress: bool | None):
    """A tqdm bar on stderr (a widget in a notebook: :mod:`tqdm.auto`); ``progress`` None shows it only on a
    terminal, False never."""
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, unit=unit, file=sys.stderr, desc=desc,
                disable=None if progress is None else not progress)


class Runner:
    """A pool for one study's tasks, open between ``with`` and the block's end.

    ``jobs``: worker processes, capped by :func:`cap_jobs` at ``n_tasks`` (the
    study's item count) and the cores; ``scheduler``: a dask.distributed
    scheduler address instead (``jobs`` is then ignored). ``workers`` is the
    number of tasks that run at once (a dask cluster's threads).
    :meth:`map` runs tasks and yields their results as they finish.
    """

    def __init__(self, jobs: int = 1, scheduler: str | None = None, n_tasks: int | None = None,
                 connect_timeout_s: float = CONNECT_TIMEOUT_S):
        check_jobs(jobs)
        self.jobs = cap_jobs(jobs, jobs if n_tasks is None else max(1, n_tasks))
        self.scheduler, self.connect_timeout_s = scheduler, connect_timeout_s
        self.workers = self.jobs
        self._client = self._config = self._parallel = None

    def __enter__(self) -> "Runner":
        import joblib

        if self.scheduler is not None:
            self._client = connect(self.scheduler, self.connect_timeout_s)
            self.workers = max(1, sum(self._client.nthreads().values()))
            self._config = joblib.parallel_config(backend="dask", client=self._client)
            n_jobs = -1
        elif self.jobs > 1:
            self._config = joblib.parallel_config(backend="loky", n_jobs=self.jobs, inner_max_num_threads=1)
            n_jobs = self.jobs
        else:
            return self
        try:
            self._config.__enter__()
            self._parallel = joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered", batch_size=1,
                                             pre_dispatch="2*n_jobs").__enter__()
        except BaseException:
            self.__exit__(*sys.exc_info())
            raise
        return self

    def __exit__(self, *exc) -> None:
        try:
            if self._parallel is not None:
                self._parallel.__exit__(*exc)
            if self._config is not None:
                self._config.__exit__(*exc)
        finally:
            if self._client is not None:
                self._client.close(timeout=self.connect_timeout_s)
            self._client = self._config = self._parallel = None

    def map(self, fn, calls):
        """Run ``fn(*args)`` for each ``args`` of ``calls``; yield ``(index of args, result)`` as each finishes."""
        calls = list(calls)
        if self._parallel is None:
            for i, args in enumerate(calls):
                yield i, fn(*args)
            return
        import joblib

        yield from self._parallel(joblib.delayed(_indexed)(i, fn, args) for i, args in enumerate(calls))


def _indexed(i: int, fn, args) -> tuple:
    return i, fn(*args)


# ---- the dask scheduler --------------------------------------------------------------------


async def _identity(address: str, timeout_s: float):
    from distributed.comm import connect as dask_connect

    comm = await dask_connect(address, timeout=timeout_s)
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def probe_scheduler(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """Ask ``address`` who it is, all within ``timeout_s``; :class:`SchedulerError` unless a dask scheduler answers.

    Before any :class:`distributed.Client` exists: a client of a wrong address
    (a malformed one, a listener that sends other bytes, or one that accepts
    and never answers) would hang, or fail and complain again when it is
    collected. Whatever the reply's bytes, a failure to decode them is a
    failure to reach a scheduler (a frame length read from noise can ask for
    exabytes: ``MemoryError``).
    """
    if not isinstance(address, str) or not address.strip():
        raise SchedulerError(f"--scheduler: give a dask scheduler address (tcp://host:8786), got {address!r}")
    try:
        reply = asyncio.run(asyncio.wait_for(_identity(address, timeout_s), timeout_s))
    except (TimeoutError, asyncio.TimeoutError):
        raise SchedulerError(f"--scheduler: no dask scheduler answered at {address!r} within {timeout_s:g} s") \
            from None
    except Exception as exc:  # noqa: BLE001  (the comm layer raises many types, MemoryError from noise among them)
        text = str(exc).splitlines()[0] if str(exc) else ""
        raise SchedulerError(f"--scheduler: cannot reach a dask scheduler at {address!r} "
                             f"({type(exc).__name__}{': ' + text if text else ''})") from None
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        raise SchedulerError(f"--scheduler: {address!r} answered, but not as a dask scheduler")


def connect(address: str, timeout_s: float = CONNECT_TIMEOUT_S):
    """A dask.distributed client of ``address``, not the process's default, with a worker there;
    :class:`SchedulerError` naming the address otherwise, within about ``3 timeout_s``."""
    probe_scheduler(address, timeout_s)
    from distributed import Client

    try:
        client = Client(address, timeout=f"{timeout_s}s", set_as_default=False)
    except Exception as exc:  # noqa: BLE001  (it answered the probe, then went away)
        raise SchedulerError(f"--scheduler: cannot reach the dask scheduler at {address!r} within {timeout_s:g} s "
                             f"({type(exc).__name__})") from None
    try:
        client.wait_for_workers(1, timeout=timeout_s)
    except (OSError, TimeoutError):
        client.close(timeout=timeout_s)
        raise SchedulerError(f"--scheduler: the dask scheduler at {address!r} has no workers after {timeout_s:g} s "
                             f"(start some: dask worker {address})") from None
    return client


# ---- the table files ------------------------------------------------------------------------


def csv_path(out: str | os.PathLike) -> Path:
    """The CSV written beside the Parquet file ``out``: the same stem, ``.csv``."""
    return Path(out).with_suffix(".csv")


def write_table(table: pd.DataFrame, out: str | os.PathLike) -> None:
    """Write ``table`` to ``out`` (Parquet) and its CSV twin, each through a temporary file (never half-written)."""
    out = Path(out)
    for path, write in ((out, lambda p: table.to_parquet(p, engine="pyarrow", index=False)),
                        (csv_path(out), lambda p: table.to_csv(p, index=False))):
        tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
        try:
            write(tmp)
            os.replace(tmp, path)
        except OSError as exc:
            raise TableWriteError(f"cannot write {str(path)!r}: {exc.strerror or exc}") from None
        finally:
            if tmp.exists():
                tmp.unlink()
