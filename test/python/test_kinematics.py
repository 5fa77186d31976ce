"""The RV-M1 transformations from Python: proloop.rvm1_*."""

import math
import random
import threading

import numpy as np
import pytest

import proloop

# Inside the shipped joint ranges, away from their ends.
JOINT_RANGES = [(-140, 140), (-20, 90), (-100, -10), (-80, 80), (-170, 170)]


def random_joints(generator):
    return [generator.uniform(lower, upper) for lower, upper in JOINT_RANGES]


def close(a, b, tolerance=1e-6):
    return all(abs(x - y) <= tolerance for x, y in zip(a, b, strict=True))


@pytest.fixture(autouse=True)
def shipped_geometry():
    proloop.rvm1_set_geometry("default")
    yield
    proloop.rvm1_set_geometry("default")


def test_the_stretched_arm_reaches_upper_arm_plus_forearm_plus_hand():
    assert proloop.rvm1_forward((0, 0, 0, 0, 0)) == pytest.approx((589.0, 0.0, 300.0, 0.0, 0.0))


def test_forward_then_backward_finds_the_joints_again():
    generator = random.Random(15)
    for _ in range(500):
        joints = random_joints(generator)
        pose = proloop.rvm1_forward(joints)
        solutions = proloop.rvm1_backward(pose)
        assert any(close(joints, found, 1e-6) for found in solutions), (joints, solutions)
        for found in solutions:
            assert close(proloop.rvm1_forward(found), pose, 1e-6)


def test_an_unreachable_pose_has_no_solution():
    assert proloop.rvm1_backward((2000, 0, 0, 0, 0)) == []


def test_numpy_rows_and_tuples_are_poses_alike():
    pose = np.array([300.0, 100.0, 150.0, -90.0, 0.0])
    assert proloop.rvm1_backward(pose) == proloop.rvm1_backward(tuple(pose))


def batch_of(count, seed):
    generator = random.Random(seed)
    return np.array([proloop.rvm1_forward(random_joints(generator)) for _ in range(count)])


def test_a_batch_has_the_preferred_solution_of_each_pose_and_nan_rows_where_unreachable():
    poses = batch_of(200, 1)
    poses[::7] = (2000, 0, 0, 0, 0)
    solved = proloop.rvm1_backward_batch(poses)
    assert solved.shape == (200, 5) and solved.dtype == np.float64
    for pose, row in zip(poses, solved, strict=True):
        solutions = proloop.rvm1_backward(pose)
        if solutions:
            assert tuple(row) == solutions[0]
        else:
            assert np.isnan(row).all()
    assert np.isnan(solved[::7]).all()


def test_a_large_batch_split_over_the_cores_answers_as_the_poses_one_by_one():
    poses = batch_of(9000, 2)
    poses[4500] = (0, 0, 2000, 0, 0)
    solved = proloop.rvm1_backward_batch(poses)
    for index in (0, 4095, 4096, 4499, 8999):
        assert tuple(solved[index]) == proloop.rvm1_backward(poses[index])[0]
    assert np.isnan(solved[4500]).all()


def test_batches_of_any_layout_and_numeric_type_give_the_same_answer():
    poses = batch_of(50, 3)
    expected = proloop.rvm1_backward_batch(poses)
    wide = np.zeros((50, 10))
    wide[:, ::2] = poses
    assert np.array_equal(proloop.rvm1_backward_batch(wide[:, ::2]), expected, equal_nan=True)
    assert np.array_equal(proloop.rvm1_backward_batch(np.asfortranarray(poses)), expected, equal_nan=True)
    assert np.array_equal(proloop.rvm1_backward_batch(poses.tolist()), expected, equal_nan=True)
    rounded = np.round(poses).astype(np.int64)
    assert np.array_equal(
        proloop.rvm1_backward_batch(rounded),
        proloop.rvm1_backward_batch(rounded.astype(np.float64)),
        equal_nan=True,
    )


def test_an_empty_batch_is_an_empty_array():
    assert proloop.rvm1_backward_batch(np.zeros((0, 5))).shape == (0, 5)


@pytest.mark.parametrize("shape", [(5,), (3, 4), (2, 6), (2, 5, 1), ()])
def test_a_batch_of_another_shape_is_refused(shape):
    with pytest.raises(ValueError, match="N×5 array of poses"):
        proloop.rvm1_backward_batch(np.zeros(shape))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_batch_with_a_value_that_is_not_finite_is_refused(bad):
    poses = batch_of(4, 4)
    poses[2, 3] = bad
    with pytest.raises(ValueError, match="pose 2 has"):
        proloop.rvm1_backward_batch(poses)


def test_a_batch_of_text_is_refused():
    with pytest.raises(ValueError):
        proloop.rvm1_backward_batch([["a", "b", "c", "d", "e"]])


@pytest.mark.parametrize(
    ("joints", "error"),
    [
        ((0, 0, 0, 0), ValueError),
        ((0, 0, 0, 0, 0, 0), ValueError),
        ((0, 0, "x", 0, 0), TypeError),
        ("01234", TypeError),
        (None, TypeError),
        (42, TypeError),
        ((0, 0, math.nan, 0, 0), ValueError),
        ((0, math.inf, 0, 0, 0), ValueError),
    ],
)
def test_bad_joints_are_refused_by_both_transformations(joints, error):
    with pytest.raises(error, match="rvm1_joints"):
        proloop.rvm1_forward(joints)
    with pytest.raises(error, match="rvm1_pose"):
        proloop.rvm1_backward(joints)


def test_huge_angles_are_reduced_exactly():
    assert proloop.rvm1_forward((1e20, 0, 0, 0, 0)) == pytest.approx(proloop.rvm1_forward((-80, 0, 0, 0, 0)))


def test_the_geometry_in_force_is_read_and_set_for_every_thread():
    assert proloop.rvm1_geometry()["upper_arm"] == 250.0
    assert proloop.rvm1_geometry()["elbow"] == (-110.0, 0.0)
    proloop.rvm1_set_geometry(upper_arm=200, tool_length=0)
    seen = []
    thread = threading.Thread(target=lambda: seen.append(proloop.rvm1_forward((0, 0, 0, 0, 0))))
    thread.start()
    thread.join()
    assert seen[0][0] == pytest.approx(200 + 160 + 72)
    proloop.rvm1_set_geometry({"waist": (-90, 90)})
    assert proloop.rvm1_geometry()["waist"] == (-90.0, 90.0)
    assert proloop.rvm1_geometry()["upper_arm"] == 200.0
    proloop.rvm1_set_geometry("default")
    assert proloop.rvm1_geometry()["upper_arm"] == 250.0


@pytest.mark.parametrize(
    ("change", "error", "message"),
    [
        ({"forearm": -1}, ValueError, "forearm must be a length"),
        ({"elbow": (10, -10)}, ValueError, "joint range of elbow"),
        ({"upper_arm": 2e6}, ValueError, "upper_arm must be a length"),
        ({"upper_arm": math.nan}, ValueError, "upper_arm must be a finite number"),
        ({"elbow": 10}, TypeError, "elbow must be a sequence of 2 numbers"),
        ({"colour": 1}, ValueError, "rvm1_geometry_option"),
    ],
)
def test_a_bad_geometry_changes_nothing(change, error, message):
    before = proloop.rvm1_geometry()
    with pytest.raises(error, match=message):
        proloop.rvm1_set_geometry(tool_length=50, **change)
    assert proloop.rvm1_geometry() == before


def test_the_geometry_is_a_dict_or_default():
    with pytest.raises(ValueError):
        proloop.rvm1_set_geometry("rv_m2")
    with pytest.raises(TypeError):
        proloop.rvm1_set_geometry([("upper_arm", 1)])
