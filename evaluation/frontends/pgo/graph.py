"""The pose graph: one Pose3 variable per keyframe (odom<-base_link), solved by GTSAM's iSAM2.

Factors: a prior that pins keyframe 0 (the odom frame is the start pose), relative-pose
(between) factors from odometry between consecutive keyframes, optional wheel factors, optional
attitude (gravity-direction) factors on roll and pitch, height factors from the floor level a
keyframe stands on (with its tilt from the floor's normal), and loop closure factors wrapped in
a robust (Huber) kernel, so one closure that slipped through the checks is down-weighted instead
of bending the whole graph.

GTSAM's Pose3 tangent order is (rotation xyz, translation xyz); all sigmas here follow it.
iSAM2 relinearises only what a new factor touches, so an odometry factor costs ~1 ms; after a
closure :meth:`PoseGraph.add_loop` runs extra iSAM2 iterations to let the loop settle.

``factorization``: iSAM2's Cholesky (GTSAM's default, faster) or QR. A long chain of very tight
between factors (LeGO-LOAM's 1e-4 m translation sigmas) makes GTSAM's Cholesky elimination
report an "indeterminate linear system" although the system is well posed: QR on the same
factors solves it (docs/lego_loam.md, "The graph crash on the corridor").
"""

from __future__ import annotations

import numpy as np


class GraphError(ValueError):
    """A factor that names a missing keyframe, or a bad noise model."""


def _sigmas(sigmas) -> np.ndarray:
    s = np.asarray(sigmas, dtype=float).reshape(-1)
    if s.shape != (6,) or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise GraphError(f"sigmas = {sigmas!r}; expected 6 positive numbers (rot xyz, trans xyz)")
    return s


def _plane(measured) -> np.ndarray:
    m = np.asarray(measured, dtype=float).reshape(-1)
    if m.shape != (4,) or not np.all(np.isfinite(m)) or abs(np.linalg.norm(m[:3]) - 1) > 1e-6:
        raise GraphError(f"plane {measured!r}; expected (a, b, c, d) with a unit normal")
    return m


def _pose(T, what: str) -> np.ndarray:
    """A 4x4 rigid transform with a finite, orthonormal rotation, else GraphError naming it."""
    M = np.asarray(T, dtype=float)
    if M.shape != (4, 4):
        raise GraphError(f"{what} must be a 4x4 pose, got shape {M.shape}")
    if not np.all(np.isfinite(M)):
        raise GraphError(f"{what} is not finite: {M.tolist()!r}")
    R = M[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-4 or np.linalg.det(R) <= 0:  # float32 inputs pass
        raise GraphError(f"{what} has no rotation (R^T R != I or det <= 0): {M.tolist()!r}")
    return M


def _unit(v) -> np.ndarray:
    n = np.asarray(v, dtype=float).reshape(3)
    return n / np.linalg.norm(n)


class PoseGraph:
    """Keyframe pose graph. ``huber_k``: the loop kernel's threshold in whitened units (sigmas);
    ``relinearize_threshold``: iSAM2's (rad / m); ``loop_iterations``: extra iSAM2 updates
    after a closure; ``factorization``: "CHOLESKY" or "QR" (see the module docstring)."""

    FACTORIZATIONS = ("CHOLESKY", "QR")

    def __init__(
        self,
        huber_k: float = 1.345,
        relinearize_threshold: float = 0.01,
        loop_iterations: int = 3,
        factorization: str = "CHOLESKY",
    ) -> None:
        import gtsam

        if factorization not in self.FACTORIZATIONS:
            raise GraphError(
                f"factorization = {factorization!r}; expected one of {self.FACTORIZATIONS}"
            )
        self._gtsam = gtsam
        params = gtsam.ISAM2Params()
        params.setFactorization(factorization)
        params.setRelinearizeThreshold(float(relinearize_threshold))
        params.relinearizeSkip = 1
        self.isam = gtsam.ISAM2(params)
        self.huber_k = float(huber_k)
        self.loop_iterations = int(loop_iterations)
        self.n = 0
        self._estimate: dict[int, np.ndarray] = {}
        self._levels: list[float] = []  # floor levels' heights along "up" (odom frame)

    def _pending(self):
        return self._gtsam.NonlinearFactorGraph(), self._gtsam.Values()

    def add_first(self, pose: np.ndarray, sigmas=(1e-6,) * 6) -> int:
        """Keyframe 0 at ``pose``, held there by a tight prior."""
        if self.n:
            raise GraphError("add_first() on a graph that already has keyframes")
        gt = self._gtsam
        pose = _pose(pose, "the first keyframe's pose")
        graph, values = self._pending()
        noise = gt.noiseModel.Diagonal.Sigmas(_sigmas(sigmas))
        graph.add(gt.PriorFactorPose3(0, gt.Pose3(pose), noise))
        values.insert(0, gt.Pose3(pose))
        self.isam.update(graph, values)
        self.n = 1
        self._refresh()
        return 0

    def add_next(self, relative: np.ndarray, sigmas, extra: list | None = None) -> int:
        """A new keyframe after the last one, by the odometry's base_link_prev<-base_link_new
        ``relative`` with ``sigmas``. ``extra``: more between factors onto the new keyframe,
        ``(i, T_i_new, sigmas_or_6x6_information, robust)`` (e.g. wheel odometry)."""
        if not self.n:
            raise GraphError("add_next() before add_first()")
        gt = self._gtsam
        k = self.n
        relative = _pose(relative, f"the relative pose of keyframe {k} to {k - 1}")
        graph, values = self._pending()
        rel = gt.Pose3(relative)
        graph.add(gt.BetweenFactorPose3(k - 1, k, rel, self._noise(sigmas, robust=False)))
        for i, T, noise, robust in extra or []:
            self._check(i)
            T = _pose(T, f"the extra factor's pose {i} <- {k}")
            graph.add(gt.BetweenFactorPose3(i, k, gt.Pose3(T), self._noise(noise, robust)))
        values.insert(k, gt.Pose3(self._estimate[k - 1] @ relative))
        self.isam.update(graph, values)
        self.n += 1
        self._refresh()
        return k

    def add_loop(self, i: int, j: int, T_i_j: np.ndarray, sigmas) -> None:
        """A loop closure: base_link_i<-base_link_j measured as ``T_i_j``, Huber-robust."""
        self._check(i)
        self._check(j)
        gt = self._gtsam
        T_i_j = _pose(T_i_j, f"the loop closure's pose {i} <- {j}")
        graph, values = self._pending()
        graph.add(gt.BetweenFactorPose3(i, j, gt.Pose3(T_i_j), self._noise(sigmas, robust=True)))
        self.isam.update(graph, values)
        for _ in range(self.loop_iterations):
            self.isam.update()
        self._refresh()

    def add_attitude(self, k: int, n_ref, b_measured, sigma: float) -> None:
        """Tilt of keyframe ``k``: its rotation should take the body-frame direction
        ``b_measured`` onto the odom-frame ``n_ref`` (3-vectors, e.g. "up" from an IMU's gravity
        estimate). Fixes roll and pitch, not yaw; ``sigma`` in rad, Huber-robust."""
        self._check(k)
        if not (np.isfinite(sigma) and sigma > 0):
            raise GraphError(f"sigma = {sigma!r}; expected a positive angle in rad")
        gt = self._gtsam
        n, b = (np.asarray(v, dtype=float).reshape(3) for v in (n_ref, b_measured))
        if (
            not (np.all(np.isfinite(n)) and np.all(np.isfinite(b)))
            or min(np.linalg.norm(n), np.linalg.norm(b)) < 1e-9
        ):
            raise GraphError(f"attitude directions {n!r}, {b!r}; expected finite non-zero vectors")
        model = gt.noiseModel.Robust.Create(
            gt.noiseModel.mEstimator.Huber.Create(self.huber_k),
            gt.noiseModel.Isotropic.Sigma(2, float(sigma)),
        )
        graph, values = self._pending()
        graph.add(gt.AttitudeFactorPose3(int(k), gt.Unit3(n), model, gt.Unit3(b)))
        self.isam.update(graph, values)
        self._refresh()

    def observe_level(
        self,
        k: int,
        measured,
        up,
        sigmas,
        max_angle: float = np.radians(2.0),
        max_distance: float = 0.15,
        create: bool = True,
    ) -> int | None:
        """Keyframe ``k`` measured a ground-like plane, ``measured`` = (a, b, c, d) in its own
        frame (unit normal up, a x + b y + c z + d = 0). A plane that is level in the odom frame
        (its normal, rotated by k's estimate, within ``max_angle`` rad of ``up``) is a floor
        level: the one whose height along ``up`` is within ``max_distance`` m of what k's
        estimate predicts (the nearest), else, if ``create``, a new level at that height. On a
        known level the plane gives k's height (``sigmas[1]`` m, Huber) and, through its normal,
        k's tilt (an attitude factor, ``sigmas[0]`` rad). Returns the level's index, or None for
        a plane that is not level (a ramp's slope) or not a level yet.

        Unary factors, not plane landmarks: a landmark seen from every keyframe joins them all
        in one clique (iSAM2's fill-in); docs/slamgym_pgo.md has what that did to the yaw."""
        self._check(k)
        s = np.asarray(sigmas, dtype=float).reshape(-1)
        if s.shape != (2,) or not np.all(np.isfinite(s)) or np.any(s <= 0):
            raise GraphError(f"level sigmas = {sigmas!r}; expected 2 positive numbers (rad, m)")
        m, n = _plane(measured), _unit(up)
        level, height = self.match_level(self._estimate[k], m, n, max_angle, max_distance)
        if level is None and height is not None and create:
            self._levels.append(height)
            return len(self._levels) - 1
        if level is not None:
            self._add_height(k, n, self._levels[level] + float(m[3]), float(s[1]))
            self.add_attitude(k, n, m[:3], float(s[0]))
        return level

    def match_level(
        self,
        pose: np.ndarray,
        measured,
        up,
        max_angle: float = np.radians(2.0),
        max_distance: float = 0.15,
    ) -> tuple[int | None, float | None]:
        """Which floor level a plane ``measured`` from odom<-base_link ``pose`` is (see
        :meth:`observe_level`; no factor is added): (index or None, the plane's height along
        ``up`` as ``pose`` predicts it, or None when the plane is not level)."""
        m, n = _plane(measured), _unit(up)
        X = np.asarray(pose, dtype=float)
        if float(np.arccos(np.clip((X[:3, :3] @ m[:3]) @ n, -1.0, 1.0))) > max_angle:
            return None, None
        height = float(n @ X[:3, 3]) - float(m[3])  # the floor's height along up
        gaps = [abs(height - h) for h in self._levels]
        if not gaps or min(gaps) > max_distance:
            return None, height
        return int(np.argmin(gaps)), height

    def levels(self) -> list[float]:
        """The floor levels' heights along ``up`` (m, odom frame), in the order first seen."""
        return list(self._levels)

    def _add_height(self, k: int, up: np.ndarray, height: float, sigma: float) -> None:
        """Keyframe k's position along ``up`` is ``height``, Huber-robust."""
        gt = self._gtsam

        def error(this, values, jacobians):
            pose = values.atPose3(this.keys()[0])
            if jacobians is not None:  # Pose3 retracts t + R dt: d(up.t)/d(rot, dt) = (0, up^T R)
                jacobians[0] = np.hstack([np.zeros(3), up @ pose.rotation().matrix()])[None]
            return np.array([float(up @ pose.translation()) - height])

        model = gt.noiseModel.Robust.Create(
            gt.noiseModel.mEstimator.Huber.Create(self.huber_k),
            gt.noiseModel.Isotropic.Sigma(1, sigma),
        )
        graph, values = self._pending()
        graph.add(gt.CustomFactor(model, [int(k)], error))
        self.isam.update(graph, values)
        self._refresh()

    def pose(self, k: int) -> np.ndarray:
        """The current optimised odom<-base_link of keyframe ``k``."""
        self._check(k)
        return self._estimate[k].copy()

    def poses(self) -> np.ndarray:
        return np.array([self._estimate[k] for k in range(self.n)])

    def _check(self, k: int) -> None:
        if not (0 <= int(k) < self.n):
            raise GraphError(f"keyframe {k!r} is not in the graph (0..{self.n - 1})")

    def _noise(self, noise, robust: bool):
        gt = self._gtsam
        arr = np.asarray(noise, dtype=float)
        if arr.shape == (6, 6):
            if not np.all(np.isfinite(arr)) or np.any(np.linalg.eigvalsh(arr) <= 0):
                raise GraphError("information matrix is not positive definite")
            model = gt.noiseModel.Gaussian.Information(arr)
        else:
            model = gt.noiseModel.Diagonal.Sigmas(_sigmas(arr))
        if robust:
            model = gt.noiseModel.Robust.Create(
                gt.noiseModel.mEstimator.Huber.Create(self.huber_k), model
            )
        return model

    def _refresh(self) -> None:
        values = self.isam.calculateEstimate()
        self._estimate = {k: values.atPose3(k).matrix() for k in range(self.n)}
