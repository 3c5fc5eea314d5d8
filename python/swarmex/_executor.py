"""``swarmex.sweep(..., executor=...)``: an experiment's runs on any ``concurrent.futures.Executor``
(a ``ProcessPoolExecutor``, a Dask client's ``get_executor()``, ...). The runs the results folder lacks
go out in chunks; each worker runs its chunk in Rust and sends the rows back as text; this process
checks every row and appends it as it arrives, so an interrupted sweep resumes exactly as after
``swarmex sweep``. A chunk that fails stops the sweep: the rows that arrived stay, the rest are
cancelled, and the error is raised."""

from __future__ import annotations

import concurrent.futures as cf
from typing import Any, List, Optional, Sequence

from . import _swarmex
from .errors import SwarmexError, SwarmexValueError


def run_chunk(text: str, is_json: bool, named: str, base: str, indices: Sequence[int]):
    """Runs the runs ``indices`` (places in the run set) of an experiment on one thread; returns its
    identity and the runs' rows. What each worker of the executor runs."""
    return _swarmex.run_chunk(text, is_json, named, base, list(indices))


def _chunks(pending: List[int], size: Optional[int]) -> List[List[int]]:
    if size is None:
        # About 32 chunks or more: enough to spread over the workers and to show progress, few
        # enough that each one outweighs its round trip.
        size = max(1, min(64, len(pending) // 32))
    if not isinstance(size, int) or isinstance(size, bool) or size < 1:
        raise SwarmexValueError(f"chunk_size {size!r}: expected a whole number >= 1")
    return [pending[i : i + size] for i in range(0, len(pending), size)]


def _progress_bar(total: int, enabled: Optional[bool]):
    if enabled is False or total == 0:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="run", desc="swarmex sweep")


def sweep_on(
    executor: Any,
    text: str,
    is_json: bool,
    named: str,
    base: str,
    out: Optional[str],
    chunk_size: Optional[int],
    progress: Optional[bool],
) -> str:
    """Runs what the folder lacks on ``executor``; returns the folder."""
    if not isinstance(executor, cf.Executor) and not callable(getattr(executor, "submit", None)):
        raise SwarmexValueError(
            f"executor {executor!r}: expected a concurrent.futures.Executor (or a Dask client's "
            "get_executor())"
        )
    job = _swarmex.ChunkedSweep(text, is_json, named, out)
    try:
        chunks = _chunks(job.pending(), chunk_size)
        bar = _progress_bar(sum(map(len, chunks)), progress)
        futures = {}
        try:
            for chunk in chunks:
                try:
                    future = executor.submit(run_chunk, text, is_json, named, base, chunk)
                except Exception as e:
                    raise SwarmexError(
                        f"the executor refused a chunk of {len(chunk)} runs: {type(e).__name__}: {e}"
                    ) from e
                futures[future] = chunk
            for future in cf.as_completed(futures):
                try:
                    identity, rows = future.result()
                except Exception as e:
                    raise SwarmexError(
                        f"a chunk of {len(futures[future])} runs failed on the executor: "
                        f"{type(e).__name__}: {e}; the rows that came back are kept, and the "
                        "sweep resumes from them"
                    ) from e
                job.accept(identity, rows)
                if bar is not None:
                    bar.update(len(futures[future]))
        except BaseException:
            for f in futures:
                f.cancel()
            raise
        finally:
            if bar is not None:
                bar.close()
        return job.finish()
    finally:
        job.close()
