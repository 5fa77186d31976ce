"""Benchmark of the RV-M1 backward transformation from Python.

    make bench        or        .venv/bin/python bench/python_kinematics.py

The same poses, solved for their preferred joint vectors three ways in
one run: proloop.rvm1_backward_batch (one call, numpy in and out, the core
spreading large batches over the cores), the same closed form written
with vectorised numpy, and a Python loop calling proloop.rvm1_backward
once a pose. Each figure is the best of several repetitions, in
nanoseconds per pose, with the ratio to the batch. The numpy version must
agree with the batch (the run fails otherwise). Prints a table and writes
out/bench/python_kinematics.txt.
"""

import math
import os
import pathlib
import sys
import time

import numpy as np

import proloop

REPETITIONS = 5
SIZES = [1_000, 100_000]
SLACK = 1e-9  # a joint exactly at its limit is still inside (JointRange::contains)
COSINE_SLACK = 1e-12


def normalize_degrees(angle):
    """normalize_degrees of the core: into (-180, 180], by the truncated remainder."""
    wrapped = np.fmod(angle, 360.0)
    wrapped = np.where(wrapped > 180.0, wrapped - 360.0, wrapped)
    wrapped = np.where(wrapped <= -180.0, wrapped + 360.0, wrapped)
    return np.where((angle > -180.0) & (angle <= 180.0), angle, wrapped)


def inside(angle, limits):
    lower, upper = limits
    return (angle >= lower - SLACK) & (angle <= upper + SLACK)


def numpy_backward(poses, geometry):
    """The preferred solution of each row, NaN where none: the core's closed
    form (native/core/src/kinematics/backward.rs) over whole columns."""
    x, y, z, pitch, roll = (poses[:, column] for column in range(5))
    upper, fore = geometry["upper_arm"], geometry["forearm"]
    hand = geometry["wrist_to_flange"] + geometry["tool_length"]
    azimuth = np.degrees(np.arctan2(y, x))
    radial = np.hypot(x, y)
    pitch, roll = normalize_degrees(pitch), normalize_degrees(roll)
    sin_pitch, cos_pitch = np.sin(np.radians(pitch)), np.cos(np.radians(pitch))
    solved = np.full(poses.shape, np.nan)
    found = np.zeros(len(poses), dtype=bool)
    facings = [(azimuth, radial, pitch, cos_pitch, roll),
               (azimuth + 180.0, -radial, 180.0 - pitch, -cos_pitch, roll - 180.0)]
    for waist, reach, plane_pitch, cos_plane_pitch, facing_roll in facings:
        waist, facing_roll = normalize_degrees(waist), normalize_degrees(facing_roll)
        facing = inside(waist, geometry["waist"]) & inside(facing_roll, geometry["roll"])
        wrist_reach = reach - hand * cos_plane_pitch
        wrist_height = z - geometry["shoulder_height"] - hand * sin_pitch
        with np.errstate(invalid="ignore"):
            cos_elbow = (wrist_reach**2 + wrist_height**2 - upper**2 - fore**2) / (2 * upper * fore)
            in_reach = np.isfinite(cos_elbow) & (np.abs(cos_elbow) <= 1 + COSINE_SLACK)
            cos_elbow = np.clip(cos_elbow, -1.0, 1.0)
            sin_elbow = np.sqrt(1 - cos_elbow**2)
        elbow_magnitude = np.arctan2(sin_elbow, cos_elbow)
        for sign in (-1.0, 1.0):
            elbow = np.degrees(sign * elbow_magnitude)
            along, across = upper + fore * cos_elbow, fore * sign * sin_elbow
            shoulder = np.degrees(np.arctan2(along * wrist_height - across * wrist_reach,
                                             along * wrist_reach + across * wrist_height))
            shoulder = normalize_degrees(shoulder)
            wrist_pitch = normalize_degrees(plane_pitch - shoulder - elbow)
            ok = (facing & in_reach & inside(elbow, geometry["elbow"]) & inside(shoulder, geometry["shoulder"])
                  & inside(wrist_pitch, geometry["pitch"]) & ~found)
            if sign > 0:
                ok &= sin_elbow != 0  # a stretched or folded arm has one elbow solution
            solved[ok] = np.column_stack([waist, shoulder, elbow, wrist_pitch, facing_roll])[ok]
            found |= ok
    return solved


def python_loop(poses):
    solved = np.full(poses.shape, np.nan)
    for index, pose in enumerate(poses.tolist()):
        solutions = proloop.rvm1_backward(pose)
        if solutions:
            solved[index] = solutions[0]
    return solved


def poses_of(count):
    """A spiral over the table, as bench/kinematics.pl transforms, and every
    fifth pose out of reach."""
    t = np.arange(1, count + 1) / count
    angle, radius = 6 * math.pi * t, 30 + 40 * t
    poses = np.column_stack([330 + radius * np.cos(angle), radius * np.sin(angle), 80 + 80 * t,
                             np.full(count, -90.0), 30 * np.sin(angle)])
    poses[::5, 0] += 1000
    return poses


def best_time(solve, poses):
    best = math.inf
    for _ in range(REPETITIONS):
        started = time.perf_counter()
        answer = solve(poses)
        best = min(best, time.perf_counter() - started)
    return best, answer


def main():
    geometry = proloop.rvm1_geometry()
    methods = [("native batch (rvm1_backward_batch)", proloop.rvm1_backward_batch),
               ("numpy, vectorised closed form", lambda poses: numpy_backward(poses, geometry)),
               ("Python loop of rvm1_backward", python_loop)]
    lines = [f"RV-M1 backward transformation from Python, best of {REPETITIONS} runs, "
             f"{os.cpu_count()} cores, numpy {np.__version__}", ""]
    lines.append(f"{'method':<38}{'poses':>9}{'ns per pose':>14}{'x batch':>10}")
    agreed = True
    for count in SIZES:
        poses = poses_of(count)
        results = [(name, *best_time(solve, poses)) for name, solve in methods]
        batch_seconds, batch_answer = results[0][1], results[0][2]
        for name, seconds, answer in results:
            lines.append(f"{name:<38}{count:>9,}{seconds / count * 1e9:>14.1f}{seconds / batch_seconds:>10.1f}")
            same = np.allclose(answer, batch_answer, rtol=0, atol=1e-9, equal_nan=True)
            agreed &= same
            if not same:
                lines.append(f"  {name} disagrees with the batch: largest difference "
                             f"{np.nanmax(np.abs(answer - batch_answer)):.3g}")
        reachable = int(np.isfinite(batch_answer[:, 0]).sum())
        lines.append(f"{'':<38}{'':>9}  ({reachable:,} reachable)")
    lines += ["", "The three agree on every pose to 1e-9 degrees." if agreed else "The methods disagree."]
    report = "\n".join(lines) + "\n"
    print(report, end="")
    out = pathlib.Path("out/bench")
    out.mkdir(parents=True, exist_ok=True)
    (out / "python_kinematics.txt").write_text(report)
    print("Wrote out/bench/python_kinematics.txt")
    return 0 if agreed else 1


if __name__ == "__main__":
    sys.exit(main())
