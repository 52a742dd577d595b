"""PgoConfig: every field has a default and a rule, bad values name themselves, the dump
round-trips through JSON, and SlamgymPgo takes it as keywords or as config=."""

import dataclasses
import json
import math

import numpy as np
import pytest

from slamgym.evaluation.frontends.pgo.config import ConfigError, PgoConfig, Rule
from slamgym.evaluation.frontends.pgo.verification import Checks
from slamgym.evaluation.frontends.slamgym_pgo import SlamgymPgo

FIELDS = dataclasses.fields(PgoConfig)
# one value each kind's rules refuse: below every numeric range, of the wrong type otherwise
BAD = {float: -1.0, int: 0, bool: "yes", str: "sometimes", Checks: 3}


def test_every_field_has_a_default_and_a_rule():
    assert len(FIELDS) == 42
    for f in FIELDS:
        has_default = f.default is not dataclasses.MISSING
        has_default |= f.default_factory is not dataclasses.MISSING
        assert has_default, f.name
        assert isinstance(f.metadata.get("rule"), Rule), f.name
    PgoConfig()  # and every default passes its own rule


@pytest.mark.parametrize("f", FIELDS, ids=[f.name for f in FIELDS])
def test_a_bad_value_names_itself(f):
    bad = BAD[f.metadata["rule"].kind]
    with pytest.raises(ConfigError) as error:
        PgoConfig(**{f.name: bad})
    assert str(error.value).startswith(f"{f.name} = {bad!r}; expected ")


def test_messages_say_what_was_expected():
    with pytest.raises(ValueError) as error:
        PgoConfig(keyframe_distance=-1)
    assert str(error.value) == "keyframe_distance = -1; expected a number > 0 (m)"
    with pytest.raises(ValueError, match=r"drift_rate = -0.5; expected a number >= 0"):
        PgoConfig(drift_rate=-0.5)
    with pytest.raises(ValueError, match=r"min_scan_fraction = 1.0; expected a fraction"):
        PgoConfig(min_scan_fraction=1.0)
    with pytest.raises(ValueError, match=r"wheel = 'sometimes'; expected one of off, degener"):
        PgoConfig(wheel="sometimes")
    with pytest.raises(ValueError, match=r"submap_scans = 2.5; expected an integer >= 1"):
        PgoConfig(submap_scans=2.5)
    for not_a_number in (math.nan, math.inf, "1.5", True):
        with pytest.raises(ValueError, match="search_radius"):
            PgoConfig(search_radius=not_a_number)
    with pytest.raises(ValueError, match="ground = 1; expected True or False"):
        PgoConfig(ground=1)


def test_values_are_converted_and_frozen():
    cfg = PgoConfig(keyframe_distance=2, submap_scans=np.int64(3), floor=np.bool_(False))
    assert type(cfg.keyframe_distance) is float and cfg.keyframe_distance == 2.0
    assert type(cfg.submap_scans) is int and cfg.submap_scans == 3
    assert cfg.floor is False
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.keyframe_distance = 1.0


def test_the_dump_round_trips_through_json():
    cfg = PgoConfig(wheel="always", submap_scans=3, checks=Checks(min_fitness=0.6))
    dump = cfg.dump()
    assert list(dump) == [f.name for f in FIELDS]
    assert dump["checks"] == {**dataclasses.asdict(Checks()), "min_fitness": 0.6}
    again = PgoConfig(**json.loads(json.dumps(dump)))
    assert again == cfg and isinstance(again.checks, Checks)
    assert again != PgoConfig()


def test_slamgym_pgo_takes_keywords_or_a_config():
    cfg = PgoConfig(keyframe_distance=0.5, wheel="off")
    by_keywords = SlamgymPgo("wheel", keyframe_distance=0.5, wheel="off")
    by_config = SlamgymPgo("wheel", config=cfg)
    assert by_keywords.cfg == by_config.cfg == cfg
    assert by_keywords.config() == by_config.config()
    assert by_config.policy.distance == 0.5 and by_config.wheel is None
    # keywords override the config's fields
    assert SlamgymPgo("wheel", config=cfg, wheel="always").cfg.wheel == "always"
    # config() carries the dump's keys and values, between the odometry's and scan_context
    out = by_config.config()
    keys = list(out)
    assert keys[:3] == ["name", "odometry", "odometry_config"]
    assert keys[3:-2] == list(cfg.dump()) and keys[-2:] == ["scan_context", "estimate"]
    assert {k: out[k] for k in cfg.dump()} == cfg.dump()
    with pytest.raises(TypeError, match="config = "):
        SlamgymPgo("wheel", config={"wheel": "off"})
    with pytest.raises(TypeError, match="keyframe_distanse"):
        SlamgymPgo("wheel", keyframe_distanse=1.0)
    with pytest.raises(ConfigError, match="confirm_window = 0"):
        SlamgymPgo("wheel", config=cfg, confirm_window=0)
