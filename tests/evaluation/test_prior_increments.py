"""benchmarks/prior_increments.py: the error model's fit recovers a known noise."""

import numpy as np
from bench_scripts import load_script
from scipy.spatial.transform import Rotation

prior_increments = load_script("prior_increments")


def test_the_fit_recovers_a_known_increment_noise():
    """4,000 steps of 0-10 cm (a fifth turning 2 deg), each disturbed by body-frame noise of 2 mm
    + 0.02 m/rad in x / y, 1.5 mm in z, 0.7 mrad + 0.02 rad/rad in yaw and 0.6 mrad in roll /
    pitch: the fit gives those back within 10 %, and the MADs the level-floor sigmas."""
    rng = np.random.default_rng(3)
    n = 4000
    turn = np.where(rng.random(n) < 0.2, np.radians(2.0), 0.0)
    truth = np.tile(np.eye(4), (n, 1, 1))
    truth[:, 0, 3] = rng.uniform(0.0, 0.1, n)
    truth[:, :3, :3] = Rotation.from_rotvec(np.c_[0 * turn, 0 * turn, turn]).as_matrix()
    s_xy, s_yaw = 0.002 + 0.02 * turn, 0.0007 + 0.02 * turn
    rho = rng.normal(size=(n, 3)) * np.c_[s_xy, s_xy, np.full(n, 0.0015)]
    phi = rng.normal(size=(n, 3)) * np.c_[np.full(n, 6e-4), np.full(n, 6e-4), s_yaw]
    noise = np.tile(np.eye(4), (n, 1, 1))
    noise[:, :3, :3], noise[:, :3, 3] = Rotation.from_rotvec(phi).as_matrix(), rho
    row = prior_increments.summarise("test", truth @ noise, truth)
    fit = row["fit"]
    xy, yaw = fit["trans_xy_m"], fit["yaw_rad"]
    assert abs(xy["floor"] - 0.002) < 2e-4 and abs(xy["per_rad"] - 0.02) < 2e-3
    assert abs(yaw["floor"] - 7e-4) < 7e-5 and abs(yaw["per_rad"] - 0.02) < 2e-3
    z = fit["trans_z_m"]
    assert abs(z["floor"] - 0.0015) < 1.5e-4 and z["per_m"] < 2e-3
    rp = fit["roll_pitch_rad"]
    assert abs(rp["floor"] - 6e-4) < 6e-5 and rp["per_m"] < 1e-3
    # MADs are dominated by the 80 % of steps that do not turn
    assert abs(row["mad"]["trans_mm"][2] - 1.5) < 0.1
    assert abs(row["mad"]["rot_deg"][0] - np.degrees(6e-4)) < 0.003
