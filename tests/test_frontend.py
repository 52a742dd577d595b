"""The core's front-end contract and resolver: entry points, package.module:factory, errors."""

from importlib.metadata import entry_points
from types import SimpleNamespace

import numpy as np
import pytest

from slamgym import frontend
from slamgym.evaluation import frontends
from slamgym.evaluation.frontends.wheel import WheelOdometry

FACTORY_MODULE = """
from slamgym.frontend import Frontend


class Still(Frontend):
    name = "still"

    def __init__(self, height=0.0):
        self.height = height

    def reset(self, spec):
        pass

    def update(self, obs, time):
        return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, self.height], [0, 0, 0, 1]]

    def config(self):
        return {"name": self.name, "height": self.height}


def make(**kw):
    return Still(**kw)


NOT_A_FACTORY = 3
"""


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """A module ``slamgym_test_plugin`` with a front-end factory ``make``, importable."""
    (tmp_path / "slamgym_test_plugin.py").write_text(FACTORY_MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    return "slamgym_test_plugin"


def test_every_builtin_name_is_an_entry_point_of_its_registry_factory():
    found = {ep.name: ep.load() for ep in entry_points(group=frontend.ENTRY_POINT_GROUP)}
    assert found == frontends.FRONTENDS  # pyproject and the registry name the same factories
    assert frontend.frontend_names() == sorted(frontends.FRONTENDS)


def test_core_resolver_builds_builtins_by_name():
    assert isinstance(frontend.make_frontend("wheel"), WheelOdometry)
    fe = frontend.make_frontend("kiss-icp", voxel_size=0.5)  # keywords reach the constructor
    assert fe.config()["kiss_icp"]["mapping"]["voxel_size"] == 0.5


def test_package_module_factory(plugin):
    fe = frontend.make_frontend(f"{plugin}:make", height=2.0)
    assert fe.name == "still" and fe.update({}, 0.0)[2][3] == 2.0
    # the evaluation's make_frontend falls back to the core resolver
    assert frontends.make_frontend(f"{plugin}:make").config() == {"name": "still", "height": 0.0}


@pytest.mark.parametrize(
    "name, message",
    [
        (
            "teleport",
            r"unknown front-end 'teleport'; valid names: kiss-icp, .*, wheel \(the registry and "
            r"the entry points of 'slamgym.frontends'\), or a 'package.module:factory' path",
        ),
        ("no_such_module:make", "no module named 'no_such_module'"),
        ("slamgym.frontend:no_such_factory", "has no attribute 'no_such_factory'"),
    ],
)
def test_unknown_names_say_what_is_valid(name, message):
    with pytest.raises(frontend.UnknownFrontendError, match=message):
        frontend.make_frontend(name)
    with pytest.raises(ValueError, match=message):  # the same error through the registry
        frontends.make_frontend(name)


def test_a_path_to_something_not_callable_is_refused(plugin):
    with pytest.raises(ValueError, match="is a int, not a factory"):
        frontend.make_frontend(f"{plugin}:NOT_A_FACTORY")


def test_registry_first_so_in_process_additions_win(monkeypatch, plugin):
    from slamgym_test_plugin import Still

    monkeypatch.setitem(frontends.FRONTENDS, "wheel", lambda: Still(height=5.0))
    monkeypatch.setitem(frontends.FRONTENDS, "still", Still)
    assert frontends.make_frontend("wheel").height == 5.0
    assert isinstance(frontends.make_frontend("still"), Still)
    with pytest.raises(ValueError, match="valid names: .*still"):
        frontends.make_frontend("teleport")
    assert isinstance(frontend.make_frontend("wheel"), WheelOdometry)  # the core: entry points


def test_contract_is_reexported_where_the_frontends_live():
    from slamgym.evaluation.frontends import base

    for name in ("Frontend", "FrontendSpec", "imu_samples"):
        assert getattr(base, name) is getattr(frontend, name)
        assert getattr(frontends, name) is getattr(frontend, name)


def test_spec_from_env_reads_only_the_calibration():
    """Any object with these attributes will do: the env's class is not looked at."""
    lidar = SimpleNamespace(rings=16, columns=1800, min_range=0.5, max_range=100.0, period=0.1)
    robot = SimpleNamespace(
        extrinsics={"lidar": np.eye(4)},
        lidar=SimpleNamespace(config=lidar),
        encoders=SimpleNamespace(resolution=0.0015),
        lidar_points=lambda ranges: (np.zeros((0, 3)), np.zeros(0), np.zeros(0, int)),
        imu=SimpleNamespace(config=SimpleNamespace(rate_hz=200.0)),
    )
    spec = frontend.FrontendSpec.from_env(SimpleNamespace(unwrapped=robot))
    assert spec.lidar_columns == 1800 and spec.imu_rate_hz == 200.0
    assert spec.encoder_resolution == 0.0015 and spec.lidar_points is robot.lidar_points
