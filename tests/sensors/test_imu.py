import math

import numpy as np
import pytest

from slamgym.sensors.imu import GRAVITY, Imu, ImuConfig


def run(cfg, n, gyro=(0.0, 0.0, 0.0), accel=(0.0, 0.0, GRAVITY), seed=0):
    gyro, accel = np.asarray(gyro), np.asarray(accel)
    imu = Imu(cfg)
    rng = np.random.default_rng(seed)
    imu.reset(np.array([1.0, 0, 0, 0]), rng)
    out = np.zeros((n, 10))
    for k in range(n):
        imu.sample(gyro, accel, np.array([1.0, 0, 0, 0]), rng, out[k])
    return out, imu


def test_white_noise_std_matches_datasheet_density():
    cfg = ImuConfig(gyro_bias_stability=0.0, accel_bias_stability=0.0)
    out, _ = run(cfg, 20000)
    assert out[:, 0:3].std(axis=0).mean() == pytest.approx(cfg.gyro_noise_std, rel=0.05)
    assert out[:, 3:6].std(axis=0).mean() == pytest.approx(cfg.accel_noise_std, rel=0.05)
    # ADIS16470: ARW 0.34 deg/sqrt(h) at 200 Hz -> 1.40e-3 rad/s per sample
    assert cfg.gyro_noise_std == pytest.approx(0.34 * math.pi / 180 / 60 * math.sqrt(200), rel=1e-9)


def test_bias_random_walk_drifts_at_configured_rate():
    # a short correlation time keeps the test fast; the scaling is the same
    cfg = ImuConfig(gyro_noise_density=0.0, accel_noise_density=0.0, bias_correlation_s=0.5)
    finals = []
    for seed in range(150):
        imu = Imu(cfg)
        rng = np.random.default_rng(seed)
        imu.reset(np.array([1.0, 0, 0, 0]), rng)
        b0 = imu.gyro_bias
        out = np.zeros(10)
        for _ in range(int(cfg.bias_correlation_s * cfg.rate_hz)):
            imu.sample(np.zeros(3), np.array([0, 0, GRAVITY]), np.array([1.0, 0, 0, 0]), rng, out)
        finals.append(imu.gyro_bias - b0)
    # after bias_correlation_s the drift's std equals the in-run bias stability
    assert np.std(finals) == pytest.approx(cfg.gyro_bias_stability, rel=0.15)


def test_ideal_imu_reports_truth():
    gyro = np.array([0.1, -0.2, 0.3])
    out, _ = run(ImuConfig.ideal(), 5, gyro=gyro)
    assert np.allclose(out[:, 0:3], gyro)
    assert np.allclose(out[:, 6:10], [1, 0, 0, 0])


def test_orientation_filter_yaw_drifts_with_gyro_bias_only():
    cfg = ImuConfig(gyro_noise_density=0.0, accel_noise_density=0.0, accel_bias_stability=0.0)
    out, imu = run(cfg, 2000)  # 10 s at rest
    q = out[-1, 6:10]
    yaw = 2 * math.atan2(q[3], q[0])
    # yaw integrates the (slowly wandering) bias over 10 s; roll/pitch stay pinned by gravity
    assert 0 < abs(yaw) <= 2 * 10 * np.abs(imu.gyro_bias).max()
    assert abs(q[1]) < 1e-3 and abs(q[2]) < 1e-3


@pytest.mark.parametrize("field", ["gyro_noise_density", "accel_bias_stability"])
def test_bad_config_names_the_value(field):
    with pytest.raises(ValueError, match=field):
        ImuConfig(**{field: -1.0})


@pytest.mark.parametrize("true_orientation", [False, True])
def test_batches_of_samples_equal_samples_one_by_one(true_orientation):
    """The rig samples the IMU in batches (between camera frames): any split of a drive into
    batches gives the same samples bit for bit, and leaves the RNG where it was."""
    cfg = ImuConfig(true_orientation=true_orientation)
    rng = np.random.default_rng(11)
    axes = np.eye(3) + rng.normal(0.0, 0.003, (3, 3)), np.eye(3) + rng.normal(0.0, 0.003, (3, 3))
    n = 300
    turn = np.array([math.cos(0.3), 0.0, 0.0, math.sin(0.3)])
    true = np.hstack(
        [
            rng.normal(0.0, 0.3, (n, 3)),
            rng.normal(0.0, 0.3, (n, 3)) + [0.0, 0.0, GRAVITY],
            np.tile(turn, (n, 1)),
        ]
    )
    true[:40, 0:3] = 0.0  # at rest: the filter's zero-rate branch
    outs, draws = [], []
    for splits in ([1] * n, [n], [7, 0, 13, 20] * 15):
        imu, r = Imu(cfg), np.random.default_rng(5)
        imu.reset(turn, r)
        imu.set_unit(*axes)
        out, start = np.zeros((n, 10)), 0
        for size in splits:
            imu.samples(true[start : start + size], r, out[start : start + size])
            start += size
        outs.append(out)
        draws.append(r.random())
    for out, draw in zip(outs[1:], draws[1:], strict=True):
        assert np.array_equal(out, outs[0])
        assert draw == draws[0]
    # the attitude filter moved the estimate away from the true one (it integrates the noise)
    assert true_orientation or np.abs(outs[0][-1, 6:10] - turn).max() > 1e-4
