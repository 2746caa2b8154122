"""One fan-out of independent calls over dask.distributed: an embedded ``LocalCluster`` of
single-threaded worker processes sized to the machine, or any running scheduler.

Each call runs in a worker process, one at a time per process (CasADi's IPOPT with MUMPS
is not thread-safe), with the BLAS and OpenMP pools at one thread. Only the function (by
reference: it must be importable on the workers) and plain-data items travel; anything
CasADi builds, it builds on the worker. A call that raises is an outcome with its error,
not the end of the fan-out.

The workers of a running scheduler need hoistcable installed (the same version) and
should run one thread each (``dask worker ADDRESS --nthreads 1``; dask's nanny sets the
BLAS and OpenMP threads to 1) without dask's profiler
(``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False``, see :data:`WORKER_CONFIG`). The embedded cluster spawns fresh interpreters: a script
that calls :func:`fan_out` keeps its top level under ``if __name__ == "__main__":``.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from hoistcable.symbolic.errors import ParameterError

__all__ = [
    "ONE_THREAD",
    "WORKER_CONFIG",
    "Outcome",
    "default_workers",
    "fan_out",
    "fan_out_values",
    "format_duration",
]

# the thread pools a worker process keeps at one thread: one call per core, no
# oversubscription by BLAS or OpenMP inside it
ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

# dask's statistical profiler samples the worker's threads every 10 ms; a call that holds
# the GIL in CasADi for most of its time then hands it over at every sample, which on a
# loaded machine doubled the time of a design's simulation (benchmarks/RESULTS.md)
WORKER_CONFIG = {"distributed.worker.profile.enabled": False}

_ONE_CALL_AT_A_TIME = threading.Lock()


@dataclass(frozen=True)
class Outcome:
    """One call's result (``value``) or its failure (``error``, one line), with the time
    it took in the worker and the worker's address."""

    index: int
    item: Any
    value: Any = None
    error: str | None = None
    wall_time_s: float = 0.0
    worker: str = ""

    @property
    def ok(self) -> bool:
        return self.error is None


def _error_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0] if text else ''}".rstrip(": ")


def _call(function: Callable[[Any], Any], item: Any) -> tuple[Any, str | None, float, str]:
    """Run on the worker: one call at a time in this process, its error caught."""
    from distributed import get_worker

    try:
        address = get_worker().address
    except ValueError:
        address = "local"
    with _ONE_CALL_AT_A_TIME:
        started = time.perf_counter()
        try:
            value, error = function(item), None
        except Exception as exc:
            value, error = None, _error_line(exc)
        return value, error, time.perf_counter() - started, address


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def format_duration(seconds: float) -> str:
    """``42 s``, ``3 min 20 s``, ``2 h 05 min``."""
    s = round(seconds)
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


@contextmanager
def _workers_ignore_ctrl_c() -> Iterator[None]:
    """Worker processes started within inherit an ignored SIGINT: Ctrl-C on the terminal
    reaches the whole process group, and only this process should act on it (it cancels
    the calls and stops the cluster)."""
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: signals are not ours to set
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _check_versions(client: Any, scheduler: str) -> None:
    """Every worker of a running cluster has this hoistcable: the functions go by name."""
    from importlib.metadata import PackageNotFoundError, version

    mine = version("hoistcable")
    try:
        theirs = client.run(version, "hoistcable")
    except PackageNotFoundError:
        raise ParameterError(
            "--scheduler", scheduler, "has workers without hoistcable installed"
        ) from None
    for worker, found in sorted(theirs.items()):
        if found != mine:
            raise ParameterError(
                "--scheduler", scheduler, f"worker {worker} has hoistcable {found}, not {mine}"
            )


@contextmanager
def _client(workers: int | None, scheduler: str | None) -> Iterator[Any]:
    import dask
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except ValueError as error:  # dask's parser of addresses
            raise ParameterError(
                "--scheduler", scheduler, f"is not an address such as tcp://HOST:PORT ({error})"
            ) from None
        except (OSError, TimeoutError) as error:
            raise ParameterError(
                "--scheduler", scheduler, f"no dask scheduler answers there ({error})"
            ) from None
        try:
            try:
                client.wait_for_workers(1, timeout=60)
            except TimeoutError:
                raise ParameterError(
                    "--scheduler", scheduler, "the scheduler has had no worker for 60 s"
                ) from None
            _check_versions(client, scheduler)
            yield client
        finally:
            client.close()
        return
    if workers is None:
        workers = default_workers()
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError(
            "--workers", workers, "must be a whole number >= 0 (0: the calls in this process)"
        )
    with _workers_ignore_ctrl_c(), dask.config.set(WORKER_CONFIG):  # the nannies copy it
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            # any free port: None still binds the default 8787, and a second cluster on the
            # machine (another sweep, a notebook) would then stop this one from starting
            dashboard_address=":0",
            silence_logs=logging.CRITICAL,  # a worker that dies is an outcome, not a log
            env=ONE_THREAD,
        )
    try:
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


class _Progress:
    """One line per finished call: done and failed of all, the time since the start and an
    estimate of the time left from the throughput so far, and the call's label."""

    def __init__(self, total: int, report: Callable[[str], None] | None, label) -> None:
        self.total, self.report, self.label = total, report, label
        self.began = self.started = time.perf_counter()  # started: the first call's start
        self.done = self.failed = 0

    def __call__(self, outcome: Outcome) -> None:
        self.done += 1
        self.failed += not outcome.ok
        if self.report is None:
            return
        now = time.perf_counter()
        left = (now - self.started) / self.done * (self.total - self.done)
        state = "ok" if outcome.ok else f"failed: {outcome.error}"
        text = " ".join(filter(None, (self.label(outcome.item), state)))
        self.report(
            f"[{self.done}/{self.total} done, {self.failed} failed, "
            f"{format_duration(now - self.began)} elapsed, about {format_duration(left)} left] {text}"
        )


def _in_this_process(function: Callable[[Any], Any], item: Any, index: int) -> Outcome:
    started = time.perf_counter()
    try:
        value, error = function(item), None
    except Exception as exc:
        value, error = None, _error_line(exc)
    return Outcome(index, item, value, error, time.perf_counter() - started, "local")


def fan_out(
    function: Callable[[Any], Any],
    items: Iterable[Any],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[str], None] | None = None,
    label: Callable[[Any], str] = lambda item: "",
    on_outcome: Callable[[Outcome], None] | None = None,
) -> list[Outcome]:
    """``function(item)`` for every item, in parallel, as :class:`Outcome`\\ s in the order
    of ``items``.

    ``scheduler`` is the address of a running dask scheduler (``tcp://host:port``);
    without it an embedded ``LocalCluster`` of ``workers`` processes (default: one per
    core) starts and stops here; ``workers=0`` runs the calls one after another in this
    process, with no cluster (the serial baseline). ``on_outcome`` is called in the calling
    process as each call finishes (to write it down at once); ``progress`` gets one line
    per finished call: done, failed, the time elapsed and an estimate of the time left
    from the throughput so far, with ``label(item)``. On an interrupt (Ctrl-C) the calls
    still running are cancelled, the cluster stops and the interrupt goes on to the
    caller; every outcome already passed to ``on_outcome`` is kept by the caller's own
    means.
    """
    items = list(items)
    outcomes: dict[int, Outcome] = {}
    if not items:
        return []
    report = _Progress(len(items), progress, label)

    def finished(outcome: Outcome) -> None:
        outcomes[outcome.index] = outcome
        if on_outcome is not None:
            on_outcome(outcome)
        report(outcome)

    if workers == 0 and scheduler is None:
        for i, item in enumerate(items):
            finished(_in_this_process(function, item, i))
        return [outcomes[i] for i in sorted(outcomes)]

    from distributed import as_completed

    with _client(workers, scheduler) as client:
        futures = {
            client.submit(_call, function, item, pure=False): i for i, item in enumerate(items)
        }
        report.started = time.perf_counter()
        try:
            for future in as_completed(futures):
                i = futures[future]
                if future.status == "finished":
                    value, error, wall, worker = future.result()
                else:  # the worker died or the task was lost: the call has no result
                    value, error, wall, worker = None, _error_line(future.exception()), 0.0, ""
                future.release()
                finished(Outcome(i, items[i], value, error, wall, worker))
        finally:
            pending = [f for f in futures if not f.done()]
            if pending:
                client.cancel(pending, force=True)
    return [outcomes[i] for i in sorted(outcomes)]


def fan_out_values(
    function: Callable[[Any], Any],
    items: Iterable[Any],
    *,
    label: Callable[[Any], str] = lambda item: "",
    **options: Any,
) -> list[Any]:
    """The values of :func:`fan_out` in the order of ``items``, for fans in which any failed
    call is a fault: the first one raises a RuntimeError that names it by ``label``."""
    items = list(items)
    outcomes = fan_out(function, items, label=label, **options)
    for item, outcome in zip(items, outcomes, strict=True):
        if not outcome.ok:
            raise RuntimeError(f"{label(item)}: {outcome.error}")
    return [outcome.value for outcome in outcomes]
