"""Property tests of the TUM reader: every malformed file is a TrajectoryError naming the problem,
every well-formed one reads back what was written."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from property_strategies import join_rows, trajectories, tum_text

from slamgym.trajectory import Trajectory, TrajectoryError, read_tum, write_tum

DIR = Path(tempfile.mkdtemp(prefix="slamgym-props-"))  # @given cannot take tmp_path


def _read(text: str | bytes) -> Trajectory:
    path = DIR / "t.tum"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return read_tum(path)


def _error(text: str | bytes) -> str:
    with pytest.raises(TrajectoryError) as info:
        _read(text)
    assert "t.tum" in str(info.value)  # every message names the file
    return str(info.value)


@settings(max_examples=40)
@given(trajectories())
def test_write_then_read_gives_the_trajectory_back(traj):
    path = DIR / "rt.tum"
    write_tum(traj, path)
    back = read_tum(path)
    np.testing.assert_allclose(back.stamps, traj.stamps, rtol=0, atol=1e-9 + 1e-15 * 1e9)
    np.testing.assert_allclose(back.poses, traj.poses, rtol=0, atol=1e-12)


TOKENS = st.sampled_from(
    ["0", "1", "-2.5", "1e3", "nan", "inf", "-inf", "x", "1e400", "0x1", "", "#", ",", "\t"]
)


@settings(max_examples=80)
@given(st.lists(st.lists(TOKENS, max_size=10), max_size=6))
def test_any_text_is_a_trajectory_or_a_trajectory_error(rows):
    """Fuzzing with number-like tokens: a valid trajectory or TrajectoryError, nothing else."""
    try:
        traj = _read("".join(" ".join(r) + "\n" for r in rows))
    except TrajectoryError:
        return
    assert len(traj) >= 2 and (np.diff(traj.stamps) > 0).all()
    assert np.isfinite(traj.poses).all()


@settings(max_examples=40)
@given(st.binary(max_size=300))
def test_any_bytes_are_a_trajectory_or_a_trajectory_error(data):
    try:
        _read(data)
    except TrajectoryError:
        pass


@settings(max_examples=40)
@given(trajectories(max_poses=10), st.data())
def test_wrong_column_count_names_the_line(traj, data):
    rows = tum_text(traj)
    k = data.draw(st.integers(0, len(rows) - 1))
    n = data.draw(st.integers(1, 16).filter(lambda c: c != 8))
    rows[k] = (rows[k] * 2)[:n]
    message = _error("# t x y z qx qy qz qw\n" + join_rows(rows))
    assert f":{k + 2}:" in message and f"{n} values" in message


@settings(max_examples=40)
@given(
    trajectories(max_poses=10),
    st.data(),
    st.sampled_from(["abc", "1.0.0", "0x10", "1e", "--1", "nan?", "\x00", "1;2"]),
)
def test_non_numeric_field_names_the_line(traj, data, token):
    rows = tum_text(traj)
    k = data.draw(st.integers(0, len(rows) - 1))
    rows[k][data.draw(st.integers(0, 7))] = token
    message = _error(join_rows(rows))
    assert f":{k + 1}:" in message and "not a number" in message


@settings(max_examples=60)
@given(trajectories(max_poses=10), st.data(), st.sampled_from(["nan", "inf", "-inf", "1e999"]))
def test_nan_or_inf_anywhere_names_the_pose(traj, data, token):
    rows = tum_text(traj)
    k = data.draw(st.integers(0, len(rows) - 1))
    column = data.draw(st.integers(0, 7))
    rows[k][column] = token
    message = _error(join_rows(rows))
    what = "stamp" if column == 0 else "pose"
    assert f"{what} {k}" in message
    assert "finite" in message


@settings(max_examples=40)
@given(trajectories(max_poses=12), st.data())
def test_unsorted_or_duplicate_stamps_name_both_poses(traj, data):
    rows = tum_text(traj)
    k = data.draw(st.integers(0, len(rows) - 2))
    duplicate = data.draw(st.booleans())
    if duplicate:
        rows[k + 1][0] = rows[k][0]
    else:
        rows[k][0], rows[k + 1][0] = rows[k + 1][0], rows[k][0]
    message = _error(join_rows(rows))
    assert ("duplicate" if duplicate else "unsorted") in message
    assert f"poses {k} and {k + 1}" in message


@given(st.sampled_from(["", "\n\n", "# a header only\n", "   \n\t\n", "# a\n  # b\n"]))
def test_empty_files_say_so(text):
    assert "no poses" in _error(text)


@settings(max_examples=30)
@given(trajectories(max_poses=8), st.data())
def test_a_single_row_is_too_short(traj, data):
    row = tum_text(traj)[0]
    assert "1 pose(s)" in _error(join_rows([row]))


@settings(max_examples=40)
@given(trajectories(max_poses=10), st.data())
def test_zero_quaternion_names_the_pose(traj, data):
    rows = tum_text(traj)
    k = data.draw(st.integers(0, len(rows) - 1))
    tiny = data.draw(st.sampled_from(["0", "0.0", "-0", "1e-13", "1e-300"]))
    rows[k][4:8] = [tiny, "0", "-0.0", tiny]
    message = _error(join_rows(rows))
    assert f"pose {k}" in message and "norm" in message


@settings(max_examples=40)
@given(trajectories(max_poses=10), st.floats(1e-6, 1e6), st.sampled_from([1.0, 1e150, 1e300]))
def test_non_unit_quaternions_are_normalised_like_evo(traj, scale, huge):
    """evo normalises a file's quaternions (rounded digits are not unit): so does the reader,
    for any norm that is not ~0, including norms whose squares overflow."""
    rows = tum_text(traj)
    quat = traj.quat_xyzw * scale * huge
    assume(np.isfinite(quat).all())
    for row, q in zip(rows, quat):
        row[4:8] = [repr(float(v)) for v in q]
    back = _read(join_rows(rows))
    np.testing.assert_allclose(back.poses, traj.poses, rtol=0, atol=1e-12)


NOT_NUMBERS = st.sampled_from(["abc", "", "1.2.3", None, {}, object()])


@settings(max_examples=40)
@given(
    st.one_of(
        NOT_NUMBERS,
        st.lists(NOT_NUMBERS, min_size=2, max_size=4),
        st.lists(st.one_of(st.floats(), NOT_NUMBERS), min_size=2, max_size=4).filter(
            lambda v: not all(isinstance(x, float) for x in v)
        ),
        st.just([[0.0, 1.0], 2.0]),  # ragged
    )
)
def test_constructor_refuses_non_numeric_stamps_with_a_trajectory_error(stamps):
    with pytest.raises(TrajectoryError):
        Trajectory(stamps, np.tile(np.eye(4), (2, 1, 1)))
