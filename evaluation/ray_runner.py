"""Run the bench grid as Ray tasks: one task per (scenario, seed) simulation.

Each task is the same :func:`slamgym.evaluation.bench.run_scenario` call the local runner makes
in its worker processes, so a Ray sweep returns exactly the local runner's trajectories and
metrics (timings aside). :func:`iter_on_ray` hands each result over as its task finishes, so
the driver saves it at once, as the local runner does; :func:`run_on_ray` returns them in order.

``address``: ``None`` starts a private local Ray (or joins the cluster named by the
``RAY_ADDRESS`` environment variable, as ``ray.init`` does); ``"auto"`` joins the cluster this
machine belongs to (``ray start --head`` / ``ray start --address=...``); ``"ray://host:10001"``
connects through Ray Client. Every node needs slamgym installed in the same version (e.g.
``pip install "slamgym[ray]"``), and so does a plug-in front-end: names cross to the tasks as
strings and are resolved there (a local Ray puts the driver's working directory on its workers'
path, so ``examples.my_frontend:make`` works from the repository). Ray is the optional extra
``ray``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any


class RayRunnerError(RuntimeError):
    """Ray is missing or a task failed."""


def run_on_ray(
    fn: Callable,
    jobs: Sequence[tuple],
    address: str | None = None,
    num_cpus: int | None = None,
    cpus_per_task: float = 1.0,
) -> list:
    """``[fn(*job) for job in jobs]`` as Ray tasks (``cpus_per_task`` CPUs each), in order.

    ``num_cpus`` caps a local Ray's CPUs (default: all); it is ignored when joining a cluster.
    A Ray started here is shut down afterwards; one already initialised is left running.
    """
    results = dict(iter_on_ray(fn, jobs, address, num_cpus, cpus_per_task))
    return [results[i] for i in range(len(jobs))]


def iter_on_ray(
    fn: Callable,
    jobs: Sequence[tuple],
    address: str | None = None,
    num_cpus: int | None = None,
    cpus_per_task: float = 1.0,
) -> Iterator[tuple[int, Any]]:
    """As :func:`run_on_ray`, but yields ``(index, fn(*jobs[index]))`` as each task finishes;
    closing the iterator (or Ctrl-C) cancels the tasks still running."""
    try:
        import ray
    except ImportError:
        raise RayRunnerError(
            "Ray is not installed; install the extra: pip install 'slamgym[ray]'"
        ) from None
    started = not ray.is_initialized()
    if started:
        kwargs = {"include_dashboard": False, "log_to_driver": True}
        if address is None and num_cpus is not None:
            kwargs["num_cpus"] = num_cpus
        ray.init(address=address, **kwargs)
    pending = []
    try:
        task = ray.remote(num_cpus=cpus_per_task, max_retries=0)(fn)
        index = {}
        for i, job in enumerate(jobs):
            ref = task.remote(*job)
            index[ref] = i
            pending.append(ref)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            try:
                result = ray.get(done[0])
            except ray.exceptions.RayTaskError as exc:
                raise RayRunnerError(f"a bench task failed on Ray: {exc}") from exc
            yield index[done[0]], result
    finally:
        for ref in pending:  # interrupted or failed: the rest would only be thrown away
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
