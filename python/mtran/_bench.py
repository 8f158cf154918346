"""``mtran.bench``: run a benchmark sweep from Python, on local processes or a Ray cluster."""

from __future__ import annotations

import concurrent.futures
import json
import multiprocessing
import os
import time
from typing import Any, Optional, Union

from . import _mtran

_PathLike = Union[str, "os.PathLike[str]"]


def _run(spec: str, index: int) -> str:
    """One run of a sweep, in whatever process or Ray worker the executor picked."""
    return _mtran._bench_run(spec, index)


def bench(
    spec: _PathLike,
    out: Optional[_PathLike] = None,
    executor: Union[None, str, concurrent.futures.Executor] = None,
    jobs: Optional[int] = None,
    fresh: bool = False,
) -> list[dict[str, Any]]:
    """Runs the sweep file ``spec`` (the ``bench`` command's RON format) and writes the same
    outputs into ``out`` (default ``bench-out/<sweep name>``): OMPL benchmark logs per scenario,
    ``runs.csv``, ``summary.md``, and every finished run under ``runs/`` (a second call runs
    only the missing ones unless ``fresh``; runs of external planners are kept). Returns the
    records found, one dict per run, in run order (runs of external planners not yet
    supplied are left out).

    ``executor``: ``None`` or ``"local"`` runs ``jobs`` processes on this machine (default: the
    sweep's ``jobs``, or one per core divided by its ``threads_per_run``); ``"ray"`` sends each run to Ray (``ray.init()`` is called if Ray is not running,
    so an ``RAY_ADDRESS`` in the environment selects a cluster); any
    ``concurrent.futures.Executor`` is used as it is. A Ray task asks for as many CPUs as the
    sweep's ``threads_per_run``. Each run is seeded and does not depend on
    the number of threads, so for runs bounded by iterations or rollouts every column but the
    timings is the same whatever the executor.

    The sweep file's scenario paths are read by the workers: on a cluster they must be
    reachable there (a shared folder, or the same checkout).
    """
    spec = os.path.abspath(os.fspath(spec))
    runs = _mtran._bench_runs(spec)
    info = _mtran._bench_spec(spec)
    threads = int(info["threads_per_run"])
    if out is None:
        out = os.path.join("bench-out", info["name"])
    out = os.fspath(out)
    if fresh:
        _mtran._bench_forget(spec, out)
    records: list[Optional[str]] = _mtran._bench_finished(spec, out)
    # External planners' runs (OMPL's) come from their own program.
    pending = [i for i, r in enumerate(records) if r is None and not runs[i][3]]
    t0 = time.monotonic()
    if pending:
        if executor == "ray":
            _run_ray(spec, pending, records, out, threads)
        else:
            own = executor is None or executor == "local"
            if not own and not isinstance(executor, concurrent.futures.Executor):
                raise ValueError(f"executor must be None, 'local', 'ray' or a concurrent.futures.Executor, not {executor!r}")
            pool = (
                concurrent.futures.ProcessPoolExecutor(
                    max_workers=jobs or int(info["jobs"]) or max(1, (os.cpu_count() or 1) // threads),
                    mp_context=multiprocessing.get_context("spawn"),
                )
                if own
                else executor
            )
            try:
                futures = {pool.submit(_run, spec, i): i for i in pending}  # type: ignore[union-attr]
                for fut in concurrent.futures.as_completed(futures):
                    i = futures[fut]
                    records[i] = fut.result()
                    _mtran._bench_save(spec, i, records[i], out)
            finally:
                if own:
                    pool.shutdown(cancel_futures=True)  # type: ignore[union-attr]
    _mtran._bench_write(spec, records, out, time.monotonic() - t0)
    return [json.loads(r) for r in records if r is not None]


def _run_ray(spec: str, pending: list[int], records: list[Optional[str]], out: str, threads: int) -> None:
    import ray

    if not ray.is_initialized():
        ray.init()
    # A run asks Ray for as many CPUs as it has threads.
    remote = ray.remote(num_cpus=threads)(_run)
    refs = {remote.remote(spec, i): i for i in pending}
    waiting = list(refs)
    while waiting:
        done, waiting = ray.wait(waiting, num_returns=1)
        for ref in done:
            i = refs[ref]
            records[i] = ray.get(ref)
            _mtran._bench_save(spec, i, records[i], out)
