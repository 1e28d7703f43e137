"""The trials of a learning step in parallel: the calling process and worker processes, each
running trials on its own `TrialRunner`.

A batch is shared out from both ends: the caller runs its trials from the front, in the
order the learn loop takes them, while each idle worker takes the last trial nobody has
started. Workers start with the first batch of more than one trial, and one still starting
up (importing MuJoCo, compiling the model: a second or two) takes nothing, so on an idle
machine a pool never makes a batch slower than the caller alone. A trial is a pure
function of its coefficients and seed, so who runs it does not change its result: a run
with any number of workers equals the serial run.

Workers are started with "spawn": a fresh interpreter, never a fork of a process that may
be running threads (a progress bar's, say); starting one returns at once, and the worker
imports and builds its model while the caller already runs trials.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
import traceback
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait

from brachi.config.models import BehaviourTree, Scenario
from brachi.trial import TrialResult, TrialRunner

Job = tuple[int, dict[str, float], int]  # (key, coefficient values, tracker seed)


def _serve(conn: Connection, scenario: Scenario, tree: BehaviourTree) -> None:
    """A worker: build one TrialRunner, say "ready", then run (batch, key, values, seed)
    jobs until told None or the caller goes away."""
    runner = TrialRunner(scenario, tree)
    try:
        conn.send(("ready",))
        while (job := conn.recv()) is not None:
            batch, key, values, seed = job
            try:
                message = ("done", batch, key, runner.run(values, seed=seed))
            except Exception:  # the caller runs the trial again itself and sees it raise
                message = ("error", batch, key, traceback.format_exc())
            conn.send(message)
    except (EOFError, OSError):  # the caller has gone
        return


@contextmanager
def _no_sigint() -> Iterator[None]:
    """Ctrl-C ignored while workers are started: they inherit that, so a Ctrl-C at the
    terminal stops the caller (who stops them) and no worker prints a traceback."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@dataclass
class _Worker:
    process: multiprocessing.process.BaseProcess
    conn: Connection
    ready: bool = False
    busy: int | None = None  # the key of the trial it runs


class TrialPool:
    """`workers` trial runners in all: the caller's `runner` and workers - 1 processes.

    `start(jobs)` hands over a batch (forgetting any trials of the previous one still
    unfinished); `result(key)` returns a trial of it, running it here if no worker has it. A
    thread of the caller's listens to the workers and gives each the next trial the moment it
    is free, also while the caller runs a trial itself.
    """

    def __init__(self, scenario: Scenario, tree: BehaviourTree, workers: int,
                 runner: TrialRunner | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.runner = runner or TrialRunner(scenario, tree)
        self._workers: list[_Worker] = []
        self._lock = threading.Condition()
        self._batch = 0
        self._jobs: dict[int, Job] = {}
        self._order: list[int] = []
        self._taken: set[int] = set()
        self._done: dict[int, TrialResult] = {}
        self.by_workers = 0  # trials whose results came from a worker
        self._setup: tuple | None = (scenario, tree, workers - 1) if workers > 1 else None
        self._listener = threading.Thread(target=self._listen, daemon=True,
                                          name="brachi-trial-pool")

    @property
    def workers(self) -> int:
        """Trial runners in all, the caller's included (once the workers are started)."""
        return 1 + len(self._workers)

    def spawn(self) -> None:
        """Start the worker processes (the first batch of more than one trial does)."""
        if self._setup is None:
            return
        scenario, tree, count = self._setup
        self._setup = None
        context = multiprocessing.get_context("spawn")
        with _no_sigint():
            for _ in range(count):
                ours, theirs = context.Pipe()
                process = context.Process(target=_serve, args=(theirs, scenario, tree),
                                          daemon=True, name="brachi-trials")
                process.start()
                theirs.close()
                self._workers.append(_Worker(process, ours))
        self._listener.start()

    def wait_ready(self, timeout: float = 60.0) -> bool:
        """Start the workers and wait until every one has built its runner (at most
        `timeout` s); whether all did. Learning needs no such wait; a benchmark of warm
        workers does."""
        self.spawn()
        with self._lock:
            return self._lock.wait_for(lambda: all(w.ready for w in self._workers), timeout)

    def start(self, jobs: Sequence[Job]) -> None:
        """Hand over a batch of (key, values, seed) jobs; keys unique within the batch."""
        if len(jobs) > 1:
            self.spawn()
        with self._lock:
            self._batch += 1
            self._jobs = {job[0]: job for job in jobs}
            self._order = [job[0] for job in jobs]
            self._taken = set()
            self._done = {}
            self._dispatch()

    def result(self, key: int) -> TrialResult:
        """The trial `key` of the current batch (it must be one of them)."""
        with self._lock:
            if key not in self._jobs:
                raise KeyError(f"trial {key} is not in the current batch")
            while key not in self._done and any(w.busy == key for w in self._workers):
                self._lock.wait()  # a worker runs it
            if key in self._done:
                return self._done.pop(key)
            self._taken.add(key)  # nobody runs it: run it here
            _, values, seed = self._jobs[key]
        return self.runner.run(values, seed=seed)

    def close(self) -> None:
        """Stop the workers: idle ones are told to, the others (starting up, or running a
        trial nobody needs any more) are terminated."""
        with self._lock:
            workers = list(self._workers)
            idle = [w for w in workers if w.ready and w.busy is None]
        for worker in workers:
            try:
                if worker in idle:
                    worker.conn.send(None)
                else:
                    worker.process.terminate()
            except OSError:
                pass
        for worker in workers:
            worker.process.join(timeout=2.0)
            if worker.process.is_alive():
                worker.process.kill()
                worker.process.join()
        if self._listener.is_alive():
            self._listener.join()
        for worker in workers:
            worker.conn.close()

    def __enter__(self) -> TrialPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the exchange with the workers, in the listener thread --------------------------
    def _listen(self) -> None:
        """Take in what the workers send until every one has gone."""
        while True:
            with self._lock:
                conns = {w.conn: w for w in self._workers}
            if not conns:
                return
            for conn in wait(list(conns)):
                worker = conns[conn]
                try:
                    message = conn.recv()
                except (EOFError, OSError):
                    message = ("lost",)
                with self._lock:
                    self._take(worker, message)
                    self._dispatch()
                    self._lock.notify_all()

    def _take(self, worker: _Worker, message: tuple) -> None:
        if message[0] == "ready":
            worker.ready = True
            return
        if message[0] == "lost":  # its trial goes back to the batch; it takes no more
            self._workers.remove(worker)
            if worker.busy is not None:
                self._taken.discard(worker.busy)
            return
        kind, batch, key, payload = message
        worker.busy = None
        if batch != self._batch:
            return  # a trial of a batch the loop has left: nobody needs it
        if kind == "done":
            self._done[key] = payload
            self.by_workers += 1
        else:
            self._taken.discard(key)  # run it in the caller, where its error shows

    def _dispatch(self) -> None:
        """Give each idle worker the last trial of the batch that nobody has started."""
        for worker in self._workers:
            if not worker.ready or worker.busy is not None:
                continue
            key = next((k for k in reversed(self._order) if k not in self._taken), None)
            if key is None:
                return
            _, values, seed = self._jobs[key]
            try:
                worker.conn.send((self._batch, key, values, seed))
            except OSError:
                continue  # it died: the listener hears of it
            self._taken.add(key)
            worker.busy = key
