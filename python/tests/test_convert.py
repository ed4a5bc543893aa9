"""kneesim.convert: round trips, the command line's `kneesim convert` on the same
input, and its gimbal-lock rule."""

import numpy as np
import pytest

import kneesim
from conftest import SOURCE_DIR, read_csv_numbers, run_cli

POSES = SOURCE_DIR / "tests" / "data" / "conventions_squat_poses.csv"
# Round trips through angles lose a few ulps per trigonometric function.
ROUND_TRIP_TOLERANCE = 1e-12
# `kneesim convert` prints 15 significant digits (its --precision default).
CLI_PRINT_TOLERANCE_DEG = 1e-12


def rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def poses_R():
    header, rows = read_csv_numbers(POSES)
    prefix = "R_FP_" if "R_FP_11" in header else "R"
    cols = [header.index(f"{prefix}{r}{c}") for r in (1, 2, 3) for c in (1, 2, 3)]
    return rows[:, cols].reshape(-1, 3, 3)


def test_round_trips():
    R = poses_R()
    for to in ("cardan:ZXY", "cardan:XYZ", "euler:ZXZ", "quaternion", "helical", "cardan-extrinsic:YXZ"):
        # Euler angles lock at the first pose (full extension, R = I): leave it out.
        R = poses_R()[1:] if to.startswith("euler") else poses_R()
        values = kneesim.convert(R, "matrix", to)
        back = kneesim.convert(values, to, "matrix")
        np.testing.assert_allclose(back, R, atol=ROUND_TRIP_TOLERANCE, err_msg=to)
    one = kneesim.convert(R[2], "matrix", "cardan:XYZ")
    assert one.shape == (3,)
    np.testing.assert_allclose(kneesim.convert(one, "cardan:XYZ", "matrix"), R[2], atol=ROUND_TRIP_TOLERANCE)


def test_cardan_zxy_of_a_known_rotation():
    # R = Rz(30) Rx(20) Ry(0): intrinsic ZXY angles (30, 20, 0) deg.
    R = rz(np.radians(30)) @ rx(np.radians(20))
    np.testing.assert_allclose(kneesim.convert(R, "matrix", "cardan:ZXY"), [30, 20, 0], atol=1e-12)
    np.testing.assert_allclose(kneesim.convert(R, "matrix", "cardan:ZXY", degrees=False),
                               np.radians([30, 20, 0]), atol=1e-14)


def test_matches_the_command_line(scratch):
    out = scratch / "zxy.csv"
    run_cli("convert", "--from", "matrix", "--to", "cardan:ZXY", POSES, "-o", out)
    header, rows = read_csv_numbers(out)
    cli = rows[:, [header.index(c) for c in ("a1_deg", "a2_deg", "a3_deg")]]
    ours = kneesim.convert(poses_R(), "matrix", "cardan:ZXY")
    np.testing.assert_allclose(ours, cli, rtol=0, atol=CLI_PRINT_TOLERANCE_DEG * np.abs(cli).max())


def test_gimbal_lock_as_the_command_line(scratch):
    # The middle ZXY angle at 90 deg: Rx(90) is gimbal lock for Z-X-Y.
    R = np.stack([np.eye(3), rx(np.radians(90)), rz(np.radians(10))])
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.convert(R, "matrix", "cardan:ZXY")
    assert caught.value.location == "row 1"
    marked = kneesim.convert(R, "matrix", "cardan:ZXY", gimbal_lock="mark")
    assert np.isnan(marked[1]).all() and not np.isnan(marked[[0, 2]]).any()
    # The command line refuses the same row (its line 3: the header is line 1).
    table = scratch / "locked.csv"
    header = ",".join(f"R{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3))
    table.write_text(header + "\n" + "\n".join(",".join(repr(float(x)) for x in m.ravel()) for m in R) + "\n")
    result = run_cli("convert", "--from", "matrix", "--to", "cardan:ZXY", table, "-o", scratch / "l.csv", check=False)
    assert result.returncode != 0 and "line 3" in result.stderr


def test_bad_matrices_and_names():
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.convert(2 * np.eye(3), "matrix", "cardan:XYZ")
    assert caught.value.location == "row 0"
    with pytest.raises(kneesim.InputError):
        kneesim.convert(np.eye(3), "matrix", "cardan:XYX")
    with pytest.raises(kneesim.InputError):
        kneesim.convert(np.zeros((2, 5)), "cardan:XYZ", "matrix")
