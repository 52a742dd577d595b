"""Running the bench's grid of runs: here, in worker processes or on Ray, results as they come.

:func:`run_grid` yields ``(job index, result)`` as each run finishes, so the caller can save it
at once (``bench_runs``), and draws one progress line over the whole grid: simulated seconds
done of those expected (the seed's Table 3.2 durations scaled to the laps) with an ETA. Worker
processes report their simulated time through a shared array; they ignore Ctrl-C, which is the
parent's to handle: on Ctrl-C, or any error, the parent terminates them and re-raises, and the
runs in flight are lost (workers never write files).
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

_progress = None  # in a worker process: the grid's shared array, sim seconds done per job


class GridProgress:
    """One tqdm line: simulated seconds done over the grid's expected total, runs done, ETA."""

    def __init__(self, expected: Sequence[float], runs_done: int, runs: int, enabled: bool = True):
        from tqdm import tqdm

        self.expected = [float(e) for e in expected]
        self.done = [0.0] * len(self.expected)
        self.runs_done, self.runs = runs_done, runs
        self.bar = tqdm(
            total=sum(self.expected),
            desc="bench",
            unit="sim s",
            smoothing=0,  # the grid's average rate: runs differ, the last one's says little
            mininterval=1,
            bar_format="{desc} {percentage:3.0f}%|{bar:20}| {n:.0f}/{total:.0f} sim s"
            "{postfix} [{elapsed}<{remaining}]",
            postfix=self._runs_text(),
            disable=not enabled,
        )

    def advance(self, job: int, sim_seconds: float) -> None:
        seconds = min(float(sim_seconds), self.expected[job])
        if seconds > self.done[job]:
            self.bar.update(seconds - self.done[job])
            self.done[job] = seconds

    def finish(self, job: int) -> None:
        self.advance(job, self.expected[job])
        self.runs_done += 1
        self._show_runs()

    def _runs_text(self) -> str:
        return f"{self.runs_done}/{self.runs} runs"

    def _show_runs(self) -> None:
        self.bar.set_postfix_str(self._runs_text())

    def close(self) -> None:
        self.bar.close()


def run_grid(
    jobs: Sequence[tuple],
    workers: int,
    progress: GridProgress,
    ray: str | None = None,
    viewer=None,
) -> Iterator[tuple[int, dict]]:
    """``bench.run_scenario(*job)`` for every job, yielding ``(index, result)`` as each ends.

    ``workers`` > 1: a process pool; ``ray``: Ray tasks ("local" starts a Ray here, else a
    cluster address). Close the iterator (or let it raise) to stop: workers are terminated.
    ``viewer`` (one job, here): the run's :class:`~slamgym.evaluation.viewer.RerunLog`.
    """
    if viewer is not None and (ray is not None or len(jobs) > 1):
        raise ValueError(f"a viewer logs one run in this process, not {len(jobs)} or on Ray")
    if ray is not None:
        from slamgym.evaluation.bench import run_scenario
        from slamgym.evaluation.ray_runner import iter_on_ray

        for index, result in iter_on_ray(run_scenario, jobs, None if ray == "local" else ray):
            progress.finish(index)
            yield index, result
    elif workers <= 1 or len(jobs) <= 1:
        yield from _here(jobs, progress, viewer)
    else:
        yield from _pool(jobs, workers, progress)


def _here(jobs, progress, viewer=None) -> Iterator[tuple[int, dict]]:
    from slamgym.evaluation.bench import run_scenario

    for index, job in enumerate(jobs):

        def on_step(obs, info, index=index):
            progress.advance(index, info["time"])

        result = run_scenario(*job, on_step=on_step, viewer=viewer)
        progress.finish(index)
        yield index, result


def _pool(jobs, workers, progress) -> Iterator[tuple[int, dict]]:
    context = multiprocessing.get_context()
    shared = context.Array("d", len(jobs), lock=False)  # one writer per slot
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=_init_worker, initargs=(shared,)
    )
    try:
        pending = {pool.submit(_run_job, index, job) for index, job in enumerate(jobs)}
        while pending:
            done, pending = wait(pending, timeout=1.0, return_when=FIRST_COMPLETED)
            for index in range(len(jobs)):
                progress.advance(index, shared[index])
            for future in done:
                index, result = future.result()  # a failed run raises here: stop the grid
                progress.finish(index)
                yield index, result
    except BaseException:  # Ctrl-C, a failed run, or the caller closing the iterator
        _terminate(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _init_worker(shared) -> None:
    global _progress
    _progress = shared
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides, and terminates us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's handler, if it had one


def _run_job(index: int, job: tuple) -> tuple[int, dict]:
    from slamgym.evaluation.bench import run_scenario

    def on_step(obs, info):
        _progress[index] = info["time"]

    return index, run_scenario(*job, on_step=on_step)


def _terminate(pool: ProcessPoolExecutor) -> None:
    # Before Python 3.14 (terminate_workers) an executor cannot stop a running task; its
    # processes are the only handle.
    stop = getattr(pool, "terminate_workers", None)
    if stop is not None:
        stop()
        return
    processes = list((pool._processes or {}).values())
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=10)
