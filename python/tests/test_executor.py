"""`swarmex.sweep(..., executor=...)`: chunks out to any concurrent.futures executor, rows back and
written here; the folder equals the command line's byte for byte, with a Dask cluster of two workers,
one of them killed mid-sweep, and with executors that fail or send another experiment's rows."""

import concurrent.futures as cf
import logging
import os
import signal
import threading
import time

import pytest

import swarmex
from swarmex import _executor

EXPERIMENT = """name = "chunks"
maps = ["maze", "random"]
robots = [1, 3]
trials = 8
seed = 5
strategies = ["tang-jarvis", "minpos"]

[config]
sensor_range = [4, 6]
"""
RUNS = 2 * 2 * 2 * 8 * 2
OUTPUTS = ["runs.csv", "coverage.csv", "summary.csv", "summary.md"]


@pytest.fixture
def experiment(tmp_path, cli):
    """The experiment file, and the command line's sweep of it."""
    path = tmp_path / "chunks.toml"
    path.write_text(EXPERIMENT)
    code, _, err = cli("sweep", str(path), "--out", str(tmp_path / "cli"))
    assert code == 0, err
    return path


def assert_same(ours, theirs):
    for name in OUTPUTS:
        assert (ours / name).read_bytes() == (theirs / name).read_bytes(), name


def rows(folder):
    return len((folder / "runs.csv").read_text().splitlines()) - 1


def test_a_process_pool_gives_the_command_lines_folder(tmp_path, experiment):
    with cf.ProcessPoolExecutor(2) as pool:
        df = swarmex.sweep(experiment, executor=pool, out=tmp_path / "pool", chunk_size=5, progress=False)
    assert len(df) == RUNS
    assert_same(tmp_path / "pool", tmp_path / "cli")


dask = pytest.importorskip("dask.distributed")


@pytest.fixture
def client():
    cluster = dask.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None, silence_logs=logging.ERROR,
    )
    c = dask.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def test_a_dask_cluster_of_two_workers_gives_the_command_lines_folder(tmp_path, experiment, client):
    started = time.monotonic()
    swarmex.sweep(experiment, executor=client.get_executor(), out=tmp_path / "dask", progress=False)
    print(f"dask, 2 workers, {RUNS} runs: {time.monotonic() - started:.1f} s")
    assert_same(tmp_path / "dask", tmp_path / "cli")


def test_a_killed_dask_worker_loses_no_row(tmp_path, cli, client):
    # Five times the runs, so that the sweep is still under way when the worker dies.
    experiment = tmp_path / "longer.toml"
    experiment.write_text(EXPERIMENT.replace("trials = 8", "trials = 40"))
    code, _, err = cli("sweep", str(experiment), "--out", str(tmp_path / "cli"))
    assert code == 0, err
    out = tmp_path / "killed"
    done = {}

    def go():
        try:
            swarmex.sweep(experiment, executor=client.get_executor(), out=out, chunk_size=2, progress=False)
            done["ok"] = True
        except BaseException as e:  # pragma: no cover - shown by the assertion below
            done["error"] = e

    sweeper = threading.Thread(target=go)
    sweeper.start()
    deadline = time.monotonic() + 60
    while not ((out / "runs.csv").exists() and rows(out) >= 10) and time.monotonic() < deadline:
        time.sleep(0.02)
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    os.kill(victim, signal.SIGKILL)
    at_kill = rows(out)
    assert at_kill < 5 * RUNS, "the worker died mid-sweep"
    sweeper.join(120)
    assert not sweeper.is_alive()
    assert done.get("ok"), done.get("error")
    assert rows(out) == 5 * RUNS
    assert_same(out, tmp_path / "cli")


class Failing(cf.ThreadPoolExecutor):
    """Runs chunks, but the third one raises."""

    def __init__(self):
        super().__init__(1)
        self.calls = 0

    def submit(self, fn, *args, **kwargs):
        self.calls += 1
        if self.calls == 3:
            def boom(*_):
                raise RuntimeError("the node went away")
            return super().submit(boom)
        return super().submit(fn, *args, **kwargs)


def test_an_executor_that_raises_stops_the_sweep_and_keeps_what_came_back(tmp_path, experiment):
    out = tmp_path / "failing"
    with pytest.raises(swarmex.SwarmexError, match="failed on the executor: RuntimeError: the node went away"):
        swarmex.sweep(experiment, executor=Failing(), out=out, chunk_size=4, progress=False)
    kept = rows(out)
    assert 0 < kept < RUNS and kept % 4 == 0
    # It resumes, on any executor, to the same bytes.
    with cf.ThreadPoolExecutor(2) as pool:
        swarmex.sweep(experiment, executor=pool, out=out, progress=False)
    assert_same(out, tmp_path / "cli")


class Confused(cf.ThreadPoolExecutor):
    """Runs every chunk of another experiment (its seed changed)."""

    def submit(self, fn, text, *args):
        return super().submit(fn, text.replace("seed = 5", "seed = 6"), *args)


class Lying(cf.ThreadPoolExecutor):
    """Returns rows of another experiment under this one's identity."""

    def submit(self, fn, text, is_json, named, base, chunk):
        identity, _ = _executor.run_chunk(text, is_json, named, base, chunk)
        other = EXPERIMENT.replace('"random"', '"empty"')
        _, foreign = _executor.run_chunk(other, is_json, named, base, chunk)
        f = cf.Future()
        f.set_result((identity, foreign))
        return f


@pytest.mark.parametrize("executor", [Confused, Lying])
def test_rows_of_another_experiment_are_refused_and_not_written(tmp_path, experiment, executor):
    out = tmp_path / "confused"
    with pytest.raises(swarmex.SwarmexValueError, match="rows of another experiment"):
        swarmex.sweep(experiment, executor=executor(1), out=out, chunk_size=3, progress=False)
    text = (out / "runs.csv").read_text()
    assert all(",empty," not in line for line in text.splitlines())
    if executor is Confused:
        assert rows(out) == 0, "another identity: every chunk refused"
    else:
        # A chunk of maze runs is the same in both experiments, and may come back first: only rows
        # that are this experiment's own, as the command line wrote them, are kept.
        theirs = set((tmp_path / "cli" / "runs.csv").read_text().splitlines())
        assert all(line in theirs for line in text.splitlines())


def test_an_executor_that_refuses_work_raises_and_writes_nothing(tmp_path, experiment):
    pool = cf.ThreadPoolExecutor(1)
    pool.shutdown()
    with pytest.raises(swarmex.SwarmexError, match="the executor refused a chunk of .* RuntimeError"):
        swarmex.sweep(experiment, executor=pool, out=tmp_path / "shut", progress=False)
    assert rows(tmp_path / "shut") == 0


def test_bad_executors_and_chunk_sizes_raise(tmp_path, experiment):
    with pytest.raises(swarmex.SwarmexValueError, match="expected a concurrent.futures.Executor"):
        swarmex.sweep(experiment, executor=object(), out=tmp_path / "a")
    for size in [0, -2, 1.5, True]:
        with cf.ThreadPoolExecutor(1) as pool, pytest.raises(ValueError, match="chunk_size"):
            swarmex.sweep(experiment, executor=pool, out=tmp_path / "b", chunk_size=size)
