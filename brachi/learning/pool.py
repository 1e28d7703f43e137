"""The trials of a learning step in parallel: the calling thread and worker threads, each
running trials on its own `TrialRunner` (its own MjModel and MjData, `TrialRunner.clone`).

The C engine steps the physics in `mujoco.rollout` with the GIL released, so threads run
trials at once; a thread starts in milliseconds (the caller's compiled model is copied),
where a worker process needed a second to import MuJoCo. A batch is shared out from both
ends: the caller runs its trials from the front, in the order the learn loop takes them,
while each idle worker takes the last trial nobody has started. A trial is a pure function
of its coefficients and seed, so who runs it does not change its result: a run with any
number of workers equals the serial run.

With the C engine's kept release state (`brachi.sim.prefix`), a trial's first 2440 steps
are simulated once per run: a worker takes its first trial only once the caller's first
trial has kept its state at the release (the clones share it), and runs it from there while
the caller's goes on; threads add no work a serial run would not do, but for the trial a
worker may have started that nobody needs when the run ends: closing the pool stops it at
its next chunk.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence

from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.trial import TrialResult, TrialRunner

Job = tuple[int, dict[str, float], int]  # (key, coefficient values, tracker seed)


class TrialPool:
    """`workers` trial runners in all: the caller's `runner` and workers - 1 threads.

    `start(jobs)` hands over a batch (forgetting any trials of the previous one still
    unfinished); `result(key)` returns a trial of it, running it here if no worker has it.
    """

    def __init__(self, scenario: Scenario, tree: BehaviourTree, workers: int,
                 runner: TrialRunner | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.runner = runner or TrialRunner(scenario, tree)
        self.runner.on_prefix = self._prefix_kept
        self._count = workers - 1
        self._threads: list[threading.Thread] = []
        self._lock = threading.Condition()
        self._batch = 0
        self._jobs: dict[int, Job] = {}
        self._order: list[int] = []
        self._taken: set[int] = set()
        self._running: set[tuple[int, int]] = set()  # (batch, key) a worker runs
        self._done: dict[int, TrialResult] = {}
        self._failed: set[int] = set()  # keys a worker's trial raised on, this batch
        self._closing = False
        self._caller_ran = 0  # trials the caller ran
        self._prefix = False  # the caller's runner kept a release state
        self._abandon = threading.Event()  # set on close: a worker's trial stops early
        self.by_workers = 0  # trials whose results came from a worker

    @property
    def workers(self) -> int:
        """Trial runners in all, the caller's included (once the workers are started)."""
        return 1 + len(self._threads)

    def spawn(self) -> None:
        """Start the worker threads (the first batch of more than one trial does)."""
        if self._threads or self._count == 0:
            return
        for n in range(self._count):
            twin = self.runner.clone()
            twin.on_prefix, twin.abandon = None, self._abandon
            thread = threading.Thread(target=self._serve, args=(twin,),
                                      daemon=True, name=f"brachi-trials-{n + 1}")
            self._threads.append(thread)
            thread.start()

    def wait_ready(self) -> bool:
        """Start the workers; whether all are ready (a thread is at once: its runner is the
        caller's model copied)."""
        self.spawn()
        return all(t.is_alive() for t in self._threads)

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
            self._failed = set()
            self._lock.notify_all()

    def result(self, key: int) -> TrialResult:
        """The trial `key` of the current batch (it must be one of them)."""
        with self._lock:
            if key not in self._jobs:
                raise KeyError(f"trial {key} is not in the current batch")
            while key not in self._done and (self._batch, key) in self._running:
                self._lock.wait()  # a worker runs it
            if key in self._done:
                return self._done.pop(key)
            self._taken.add(key)  # nobody runs it: run it here
            _, values, seed = self._jobs[key]
        try:
            return self.runner.run(values, seed=seed)
        finally:
            with self._lock:
                self._caller_ran += 1
                self._lock.notify_all()

    def close(self) -> None:
        """Stop the workers; a trial one still runs, which nobody needs any more, stops at
        its next chunk."""
        with self._lock:
            self._closing = True
            self._abandon.set()
            self._lock.notify_all()
        for thread in self._threads:
            thread.join()
        self._threads = []

    def __enter__(self) -> TrialPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _serve(self, runner: TrialRunner) -> None:
        """A worker: run the last trial of the batch nobody has started, until closed."""
        warm = not runner.starts_warm  # else wait for the caller's first kept state
        while True:
            with self._lock:
                key = None
                while not self._closing and (
                        not (warm or self._prefix or self._caller_ran)
                        or (key := self._next()) is None):
                    self._lock.wait()
                warm = True
                if self._closing:
                    return
                batch = self._batch
                self._taken.add(key)
                self._running.add((batch, key))
                _, values, seed = self._jobs[key]
            try:
                result = runner.run(values, seed=seed)
            except Exception:  # the caller runs the trial again itself and sees it raise
                result = None
            with self._lock:
                self._running.discard((batch, key))
                if batch == self._batch:
                    if result is None:  # the caller's to run; no worker tries it again
                        self._taken.discard(key)
                        self._failed.add(key)
                    else:
                        self._done[key] = result
                        self.by_workers += 1
                self._lock.notify_all()

    def _prefix_kept(self) -> None:
        """The caller's trial reached the free hand's release and kept the state there: the
        workers may start theirs from it while the caller's goes on."""
        with self._lock:
            self._prefix = True
            self._lock.notify_all()

    def _next(self) -> int | None:
        return next((k for k in reversed(self._order)
                     if k not in self._taken and k not in self._failed), None)
