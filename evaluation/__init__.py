"""SLAM evaluation: trajectories, association, alignment, evo-equal metrics, front-ends, the
SlamEvaluation wrapper, the benchmark runner (``bench``), front-ends on a recorded bag
(``replay``), the simulator's own speed (``bench_sim``) and the 3D viewer (``viewer``, Rerun)."""


def __getattr__(name: str):
    # the wrapper pulls in gymnasium and the front-ends; load it only when asked for
    if name == "SlamEvaluation":
        from slamgym.evaluation.wrappers import SlamEvaluation

        return SlamEvaluation
    raise AttributeError(f"module 'slamgym.evaluation' has no attribute {name!r}")


__all__ = ["SlamEvaluation"]
