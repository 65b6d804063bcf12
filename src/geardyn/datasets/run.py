"""Running a sweep: serially, on a local process pool (default), or on a Dask cluster.

Every executor does the same thing: send each pending task (one simulation and its samples) to a
worker and hand each result, as it arrives, to the store's single writer. Results therefore do not
depend on the executor, the number of workers or the completion order; only throughput does.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import threading
import time
import warnings
from collections.abc import Callable, Generator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import require_int
from geardyn.datasets.plan import Plan, Task, check_plan, plan_sweep
from geardyn.datasets.sample import run_task, simulate_task
from geardyn.datasets.spec import SweepSpec, load_spec
from geardyn.datasets.store import DONE, FAILED, PENDING, StoreLock, StoreWriter, create_or_resume

__all__ = ["DatasetSummary", "make_dataset"]


@dataclass(frozen=True)
class DatasetSummary:
    """What one call of :func:`make_dataset` did.

    Attributes
    ----------
    path : Path
        The store.
    samples : int
        Samples in the dataset.
    done, failed : int
        Samples done and failed in the store after this call.
    computed : int
        Samples computed by this call (the others were already in the store).
    simulations : int
        Simulations run by this call (one per combination with pending samples).
    wall_time : float
        Seconds spent by this call, including store creation and worker start-up.
    signal_seconds : float
        Seconds of signal simulated by this call (simulations x duration).
    first_result_time : float
        Seconds from the start of this call to the first finished simulation (start-up costs
        plus one simulation); NaN if nothing was computed.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({"dataset": {"name": "doc", "duration": 0.1},
    ...                             "cases": [{"label": "healthy"}]})
    >>> summary = datasets.make_dataset(spec, "one.zarr", workers=1, progress=False)
    >>> summary.done, summary.failed
    (1, 0)
    """

    path: Path
    samples: int
    done: int
    failed: int
    computed: int
    simulations: int
    wall_time: float
    signal_seconds: float
    first_result_time: float = float("nan")

    @property
    def throughput(self) -> float:
        """Simulated signal seconds per wall-clock second."""
        return self.signal_seconds / self.wall_time if self.wall_time > 0 else float("nan")

    @property
    def steady_throughput(self) -> float:
        """Signal seconds per wall second after the first result: the rate without start-up."""
        span = self.wall_time - self.first_result_time
        if self.simulations < 2 or not span > 0:
            return float("nan")
        return (self.simulations - 1) * self.signal_seconds / self.simulations / span


def _pending_tasks(plan: Plan, status, retry_failed: bool) -> list[Task]:
    redo = {PENDING, FAILED} if retry_failed else {PENDING}
    out = []
    for task in plan.tasks:
        samples = tuple(s for s in task.samples if status[s[0]] in redo)
        if samples:
            out.append(dataclasses.replace(task, samples=samples))
    return out


def _designs_first(spec, tasks: list[Task]) -> list[Task]:
    """With ``[stiffness] model = "fe"``: one task of every fault design first, then the rest.

    Each new design needs its FE tables built (seconds each, once: disk cache and build lock,
    ``geardyn.stiffness.fe.cache``); the spec's order (a case's operating points one after the
    other) would have the workers wait for each other's build of the same design, while this
    order lets them build different designs at once. Only throughput depends on the order.
    """
    if dict(spec.base.get("stiffness", {})).get("model") != "fe":
        return tasks
    seen: set[str] = set()
    first: list[Task] = []
    rest: list[Task] = []
    for task in tasks:
        design = repr(sorted(sorted(f.items()) for f in task.faults))
        (rest if design in seen else first).append(task)
        seen.add(design)
    return first + rest


def _alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a killed parent not yet reaped is a zombie: not alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True  # no /proc: trust os.kill


def _worker_init(main_pid: int) -> None:
    """Set up a pool worker: Ctrl-C is the parent's business, and the parent's death ends it."""
    # The parent stops the workers on Ctrl-C; otherwise each would print a traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # After a kill -9 of the main process nobody would stop a worker blocked on its queue (its
    # own parent is the fork server, which outlives it): watch the main process and exit.

    def watch():
        while _alive(main_pid):
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="geardyn-parent-watch").start()


def _serial(fn, spec, tasks) -> Generator[list, None, None]:
    for task in tasks:
        yield run_task(fn, spec, task)


def _pool_context(start: bool = False):
    """The worker pool's multiprocessing context (``geardyn._workers.pool_context``)."""
    from geardyn._workers import pool_context

    return pool_context(start)


#: Results a new store's pool may compute ahead while the store is being created (bytes).
AHEAD_BYTES = 64e6


class _ProcessPool:
    """Local worker processes running the tasks, started by the constructor.

    Submitting blocks until the fork server has imported the physics (the workers are forked
    from it), so a thread submits the first ``ahead`` tasks: for a new store the pool starts
    before the store is created and the workers compute while this process writes it. Then
    :meth:`results` keeps ``2 * workers`` tasks in flight (a short queue bounds the results held
    in memory) and yields each list of results as it finishes.
    """

    def __init__(self, fn, spec, tasks, workers: int, ahead: int = 0):
        from concurrent.futures import ProcessPoolExecutor

        self.fn, self.spec, self.workers = fn, spec, workers
        self.queue = iter(tasks)
        self.running: set[Any] = set()
        self.pool = ProcessPoolExecutor(workers, mp_context=_pool_context(),
                                        initializer=_worker_init, initargs=(os.getpid(),))
        self.failure: BaseException | None = None
        self.starter = threading.Thread(target=self._start, args=(max(ahead, 2 * workers),),
                                        daemon=True, name="geardyn-pool-start")
        self.starter.start()

    def _start(self, ahead: int) -> None:
        try:
            self._fill(ahead)
        except BaseException as exc:  # noqa: BLE001 - raised again by results()
            self.failure = exc

    def _fill(self, limit: int) -> None:
        while len(self.running) < limit:
            task = next(self.queue, None)
            if task is None:
                break
            self.running.add(self.pool.submit(run_task, self.fn, self.spec, task))

    def results(self) -> Generator[list, None, None]:
        """Each task's results as it finishes; the pool is stopped if the caller stops early."""
        from concurrent.futures import FIRST_COMPLETED, wait

        try:
            self.starter.join()
            if self.failure is not None:
                raise self.failure
            while True:
                self._fill(2 * self.workers)
                if not self.running:
                    break
                finished, self.running = wait(self.running, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield future.result()
        except BaseException:  # Ctrl-C, or GeneratorExit when the caller stops early
            self.stop()
            raise
        self.pool.shutdown(wait=True)

    def stop(self) -> None:
        """Stop the running simulations now instead of waiting for them (concurrent.futures
        has no public way to do this); their samples stay pending and are rerun on resume."""
        self.starter.join()
        pool = self.pool
        processes = list((getattr(pool, "_processes", None) or {}).values())
        result_queue = getattr(pool, "_result_queue", None)
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            process.terminate()
        for process in processes:
            process.join(timeout=10.0)
        # A worker stopped while it was sending a result leaves half a message in the result
        # pipe, and the executor's manager thread would wait for the rest forever (blocking the
        # interpreter's exit: the CLI hung after Ctrl-C). Now that no worker can write, closing
        # the parent's write end turns that wait into an EOF, which the executor handles as a
        # broken pool.
        if result_queue is not None:
            result_queue._writer.close()


def _local_workers(workers: int | None, tasks: int) -> int:
    """Worker processes of a local run: 1 (this process) or more (a pool)."""
    return 1 if tasks <= 1 else min(workers or os.cpu_count() or 1, tasks)


def _ahead(spec, tasks: list[Task], workers: int) -> int:
    """Tasks submitted at once to a new store's pool: the results of ``AHEAD_BYTES``, between
    2 and 8 per worker."""
    import numpy as np

    from geardyn.datasets.store import n_time

    samples = max((len(task.samples) for task in tasks), default=1)
    per_task = n_time(spec) * len(spec.signals) * np.dtype(spec.dtype).itemsize * samples
    return int(min(8 * workers, max(2 * workers, AHEAD_BYTES // max(per_task, 1))))


def _dask(fn, spec, tasks, client) -> Generator[list, None, None]:
    from distributed import as_completed

    slots = max(1, sum(client.nthreads().values()))
    spec_future = client.scatter(spec, broadcast=True)
    queue = iter(tasks)

    def submit(task):
        return client.submit(run_task, fn, spec_future, task, pure=False)

    initial = [submit(t) for _, t in zip(range(2 * slots), queue, strict=False)]
    futures = as_completed(initial)
    try:
        for future in futures:
            result = future.result()
            future.release()
            task = next(queue, None)
            if task is not None:
                futures.add(submit(task))
            yield result
    except BaseException:
        for future in list(futures.futures):
            future.cancel()
        raise


def _progress(console):
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        ProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )
    from rich.text import Text

    class RateColumn(ProgressColumn):
        def render(self, task):
            speed = task.finished_speed or task.speed
            return Text("" if speed is None else f"{speed:.2f} samples/s")

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                    RateColumn(), TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
                    console=console, transient=False)


def make_dataset(
    spec: SweepSpec | str | Path,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client=None,
    task_function: Callable | None = None,
    retry_failed: bool = False,
    progress: bool = True,
    console=None,
) -> DatasetSummary:
    """Write (or complete) the dataset of ``spec`` in the Zarr store ``out``.

    Parameters
    ----------
    spec : SweepSpec or path
        The sweep, or a TOML file of it.
    out : path
        The store. If it exists and was written by the same spec, only the samples not yet done
        are computed (resume); another spec's store is refused.
    workers : int, optional
        Local worker processes (default: all cores; 1 runs in this process). With
        ``scheduler="local"``: the workers of the local Dask cluster.
    scheduler : str, optional
        ``"tcp://HOST:PORT"`` of a Dask scheduler, or ``"local"`` for a local Dask cluster.
    client : distributed.Client, optional
        An existing Dask client to use (takes precedence over ``scheduler``).
    task_function : callable, optional
        ``fn(spec, task) -> list[SampleResult]`` (default
        :func:`~geardyn.datasets.simulate_task`); must be picklable for process or Dask workers.
    retry_failed : bool
        Also recompute samples recorded as failed (by default they are final: the simulation
        is deterministic, so they would fail again).
    progress : bool
        Show a rich progress bar (samples done, rate, ETA).
    console : rich.console.Console, optional
        Where the progress bar and the workers' warnings go (each distinct warning once; without
        a console they are re-issued as ``GearDesignWarning``).

    Returns
    -------
    DatasetSummary

    Raises
    ------
    GearDesignError
        For a bad spec, bad options or a store written by another spec, before any work starts.

    Examples
    --------
    >>> from geardyn import datasets
    >>> spec = datasets.parse_spec({
    ...     "dataset": {"name": "doc", "seed": 1, "duration": 0.1, "samples_per_combination": 2},
    ...     "axes": {"pinion_speed_rpm": [1200.0, 1800.0]},
    ...     "cases": [{"label": "healthy"}, {"label": "missing", "faults": [{"type": "missing"}]}]})
    >>> summary = datasets.make_dataset(spec, "doc.zarr", workers=1, progress=False)
    >>> summary.samples, summary.done, summary.simulations
    (8, 8, 4)
    >>> import xarray as xr
    >>> ds = xr.open_zarr("doc.zarr")
    >>> ds["acceleration"].shape, sorted(set(ds["case"].values.tolist()))
    ((8, 5120), ['healthy', 'missing'])
    """
    start = time.perf_counter()
    if not isinstance(spec, SweepSpec):
        spec = load_spec(spec)
    if workers is not None:
        workers = require_int("--workers", workers, 1, 1024)
    if scheduler is not None and client is None and scheduler != "local" and not str(
            scheduler).startswith(("tcp://", "tls://", "inproc://")):
        raise GearDesignError(f"--scheduler must be 'tcp://HOST:PORT' (or --dask local); "
                              f"got {scheduler!r}")
    fn = task_function or simulate_task
    if client is None and scheduler is None and (workers or os.cpu_count() or 1) > 1:
        _pool_context(start=True)  # the workers' start-up runs while this process plans
    plan = plan_sweep(spec)  # builds the base system: a bad base is refused here
    if task_function is None:  # geardyn's own simulation: its faults and limits, before any run
        check_plan(plan)
    _require_disk(plan, Path(out))
    pool = None
    if client is None and scheduler is None and not Path(out).exists():
        # A new store: every task is pending, so the workers can start now and compute while
        # this process creates the store (the writer skips a sample found done meanwhile).
        tasks = _designs_first(spec, list(plan.tasks))
        n = _local_workers(workers, len(tasks))
        if n > 1:
            pool = _ProcessPool(fn, spec, tasks, n, ahead=_ahead(spec, tasks, n))
    try:
        path = create_or_resume(plan, out)
        with StoreLock(path):
            return _run(plan, path, fn, workers, scheduler, client, retry_failed, progress,
                        console, start, pool)
    except BaseException:
        if pool is not None:
            pool.stop()  # a no-op when the results loop has stopped it already
        raise


def _require_disk(plan: Plan, out: Path) -> None:
    """Refuse a store that cannot fit on its disk: its signals, uncompressed (noisy floats do
    not compress), against the free space where it will be written."""
    import shutil

    import numpy as np

    from geardyn._validate import format_bytes
    from geardyn.datasets.store import n_time

    spec = plan.spec
    need = plan.n_samples * n_time(spec) * len(spec.signals) * np.dtype(spec.dtype).itemsize
    where = out
    while not where.exists() and where != where.parent:
        where = where.parent
    free = shutil.disk_usage(where).free
    if out.exists():
        return  # a resume: the store's arrays are already allocated
    if need > free:
        raise GearDesignError(
            f"--out needs about {format_bytes(need)} for the signals ({plan.n_samples} samples x "
            f"{n_time(spec)} points x {len(spec.signals)} signals x {spec.dtype}) and "
            f"{str(where)!r} has {format_bytes(free)} free: lower samples_per_combination, the "
            f"axes' counts or duration, or write elsewhere; got --out {str(out)!r}")


def _run(plan, path, fn, workers, scheduler, client, retry_failed, progress, console, start,
         pool=None):
    """The body of :func:`make_dataset`, run while holding the store's lock; ``pool``: a
    :class:`_ProcessPool` already running every task (a new store)."""
    spec = plan.spec
    writer = StoreWriter(path, spec)
    tasks = _designs_first(spec, _pending_tasks(plan, writer.status, retry_failed))
    if pool is not None:
        tasks = _designs_first(spec, list(plan.tasks))  # what the pool runs
    total, pending = plan.n_samples, sum(len(t.samples) for t in tasks)

    own_cluster = own_client = None
    if client is None and scheduler is not None:
        from distributed import Client, LocalCluster

        if scheduler == "local":
            own_cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1,
                                       threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None)
            own_client = client = Client(own_cluster)
        else:
            own_client = client = Client(scheduler)
    if pool is not None:
        results = pool.results()
    elif client is not None:
        results = _dask(fn, spec, tasks, client)
    elif _local_workers(workers, len(tasks)) == 1:
        results = _serial(fn, spec, tasks)
    else:
        results = _ProcessPool(fn, spec, tasks, _local_workers(workers, len(tasks))).results()

    computed = simulations = 0
    first = float("nan")
    seen_warnings: set[str] = set()
    bar = _progress(console) if progress else None
    try:
        if bar is not None:
            bar.start()
            job = bar.add_task("samples", total=total, completed=total - pending)
        for task_results in results:
            writer.write(task_results)
            for message in (m for r in task_results for m in r.warnings):
                if message not in seen_warnings:
                    seen_warnings.add(message)
                    if console is not None:  # the CLI: one plain line above the progress bar
                        console.print(f"warning (from a worker): {message}")
                    else:
                        warnings.warn(f"in a dataset worker: {message}", GearDesignWarning,
                                      stacklevel=2)
            computed += len(task_results)
            simulations += 1
            if simulations == 1:
                first = time.perf_counter() - start
            if bar is not None:
                bar.update(job, advance=len(task_results))
    finally:
        results.close()  # stops the workers now if the loop ended early (Ctrl-C, error)
        writer.flush()  # the completion records of everything written so far
        if bar is not None:
            bar.stop()
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    status = writer.status
    return DatasetSummary(
        path=path, samples=total, done=int((status == DONE).sum()),
        failed=int((status == FAILED).sum()), computed=computed, simulations=simulations,
        wall_time=time.perf_counter() - start, signal_seconds=simulations * spec.duration,
        first_result_time=first,
    )
