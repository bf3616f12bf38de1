"""Time-optimal duration of toppra on the path `urdf-tool plan --path-out` wrote.

    python3 benches/toppra/compare.py PATH.csv SUMMARY.json

Velocity and acceleration limits are read from the plan's summary JSON, so
both tools solve the same problem. Prints toppra's duration, its compute
time (median of 11) and the largest limit ratio when its result is sampled
at 1 ms.
"""
import json
import sys
import time

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

path_csv, summary_json = sys.argv[1], sys.argv[2]
data = np.loadtxt(path_csv, delimiter=",", skiprows=1)
summary = json.load(open(summary_json))
vlim = np.array([m["velocity_limit"] for m in summary["joint_margins"]])
alim = np.array([m["acceleration_limit"] for m in summary["joint_margins"]])
ss, qs = data[:, 0], data[:, 1:]
keep = np.concatenate([[True], np.diff(ss) > 1e-12])
ss, qs = ss[keep], qs[keep]
path = ta.SplineInterpolator(ss, qs)
pc_vel = constraint.JointVelocityConstraint(np.stack([-vlim, vlim], axis=1))
pc_acc = constraint.JointAccelerationConstraint(np.stack([-alim, alim], axis=1))
times, result = [], None
for _ in range(11):
    t0 = time.perf_counter()
    instance = algo.TOPPRA([pc_vel, pc_acc], path, parametrizer="ParametrizeConstAccel")
    traj = instance.compute_trajectory(0, 0)
    times.append(time.perf_counter() - t0)
    result = traj
ts = np.arange(0, result.duration, 0.001)
qd = result(ts, 1)
qdd = result(ts, 2)
ratio = max(np.max(np.abs(qd) / vlim), np.max(np.abs(qdd) / alim))
print(json.dumps({
    "toppra_version": __import__("importlib.metadata").metadata.version("toppra"),
    "gridpoints": int(len(instance.problem_data.gridpoints)),
    "duration_s": float(result.duration),
    "compute_ms_median": 1e3 * float(np.median(times)),
    "max_limit_ratio_at_1ms": float(ratio),
    "urdf_tool_duration_s": summary["duration_s"],
    "relative_difference": (summary["duration_s"] - float(result.duration)) / float(result.duration),
}, indent=1))
