#!/usr/bin/env python3
"""Plot one legato-sim output directory as PNG files.

Usage: python3 hil_tests/eval/plot_run.py OUT_DIR
Inputs (written by legato-sim):
  OUT_DIR/results.json            {"scenario": ..., "paper_reference": true (default; false:
                                   no Table II lines: a recorded log's run, legato-estimate),
                                   "runs": [{"imu": "mems"|"fog"|another name (legato-estimate:
                                   the dataset's IMU),
                                   "config": "imu-lo"|"imu-lo-vo"|"imu-lo-aicp"|
                                             "imu-lo-vo-aicp" (default imu-lo),
                                   "dir": run folder (default: the imu),
                                   "ddt_cm_per_m": {"xyz": median, ...}, ...}, ...]}
  OUT_DIR/<dir>/estimate.tum      TUM rows "t x y z qx qy qz qw" (s, m, world<-base)
  OUT_DIR/<dir>/ground_truth.tum  same timestamps as estimate.tum
  OUT_DIR/<dir>/ddt_windows.csv   end_time_s,ddt_xyz_cm_per_m (one row per 10 s window)
  OUT_DIR/<dir>/eq11.csv          optional: time_s,translation_m,rotation_deg
Outputs (in OUT_DIR, overwritten):
  top_view.png         x-y trajectories: ground truth and each IMU's estimate
  height_over_time.png base height against time: ground truth and each estimate
  error_over_time.png  position error x, y, z, norm and yaw error (deg) against time
  ddt_histogram.png    per-window DDT XYZ per run, run medians and the paper's Table II figures
  eq11.png             only if some eq11.csv exists: eq. 11 translation/rotation error
Exit codes: 0 success, 2 missing or malformed input, 1 missing numpy/matplotlib or write error.
"""
import json
import math
import os
import sys
import warnings

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    sys.exit(f"plot_run.py: error: {e} (apt install python3-numpy python3-matplotlib)")

PROG, MAX_POINTS, FIGSIZE, DPI = "plot_run.py", 20000, (8, 6), 110
COLOURS = {"mems": "tab:red", "fog": "tab:blue"}
LABELS = {"mems": "MEMS", "fog": "FOG"}
CONFIGS = {"imu-lo": ("IMU-LO", "-"), "imu-lo-vo": ("IMU-LO-VO", "--"),  # label, line style
           "imu-lo-aicp": ("IMU-LO-AICP", ":"), "imu-lo-vo-aicp": ("IMU-LO-VO-AICP", "-.")}
PAPER_DDT = [("fog", "paper IMU-LO KVH 1775 FOG", 3.27),
             ("mems", "paper IMU-LO Microstrain MEMS", 3.63),
             ("fog", "paper IMU-LO-VO KVH 1775 FOG", 1.67),
             ("fog", "paper IMU-LO-VO-AICP KVH 1775 FOG", 0.72),
             ("mems", "paper IMU-LO-VO-AICP Microstrain MEMS", 0.78)]


class InputError(Exception):
    """Missing or malformed input: reported as one line, exit code 2."""


def load_table(path, ncols, header=None):
    """Numeric table with ncols columns; '#' lines are comments, a CSV header must match."""
    if not os.path.isfile(path):
        raise InputError(f"missing {path}")
    try:
        with open(path, encoding="utf-8") as f:
            if header is not None and f.readline().strip() != header:
                raise InputError(f"{path}: the first line must be '{header}'")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # loadtxt warns on files without rows
                data = np.loadtxt(f, delimiter="," if header else None, ndmin=2)
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not a numeric table ({str(e).splitlines()[0][:80]})")
    if data.size == 0:
        return np.zeros((0, ncols))
    if data.shape[1] != ncols:
        raise InputError(f"{path}: expected {ncols} columns, got {data.shape[1]}")
    if not np.all(np.isfinite(data)):
        raise InputError(f"{path}: contains non-finite values")
    return data


def load_run(out_dir, run):
    if not isinstance(run, dict) or not isinstance(run.get("imu"), str) or not run["imu"]:
        raise InputError('results.json: each run needs "imu": a name ("mems", "fog", ...)')
    imu, config = run["imu"], run.get("config", "imu-lo")
    if config not in CONFIGS:
        raise InputError(f"results.json: unknown config '{config}'")
    d = os.path.join(out_dir, run.get("dir", imu))
    try:
        median = float(run["ddt_cm_per_m"]["xyz"])
    except (KeyError, TypeError, ValueError):
        raise InputError(f"results.json: run '{imu}' lacks a numeric ddt_cm_per_m.xyz")
    est = load_table(os.path.join(d, "estimate.tum"), 8)
    gt = load_table(os.path.join(d, "ground_truth.tum"), 8)
    if len(est) == 0 or len(est) != len(gt) or not np.allclose(est[:, 0], gt[:, 0], atol=1e-6):
        raise InputError(f"{d}: estimate.tum and ground_truth.tum need the same timestamps")
    ddt = load_table(os.path.join(d, "ddt_windows.csv"), 2, "end_time_s,ddt_xyz_cm_per_m")
    eq11_path, eq11 = os.path.join(d, "eq11.csv"), None
    if os.path.exists(eq11_path):  # Experiment 2 scenarios only
        eq11 = load_table(eq11_path, 3, "time_s,translation_m,rotation_deg")
    return {"imu": imu, "config": config, "median": median, "est": est, "gt": gt,
            "ddt": ddt[:, 1], "eq11": eq11, "label": f"{LABELS.get(imu, imu)} {CONFIGS[config][0]}",
            "ls": CONFIGS[config][1]}


def load_results(out_dir):
    if not os.path.isdir(out_dir):
        raise InputError(f"{out_dir} is not a directory")
    path = os.path.join(out_dir, "results.json")
    if not os.path.isfile(path):
        raise InputError(f"missing {path}")
    try:
        with open(path, encoding="utf-8") as f:
            res = json.load(f)
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: invalid JSON ({e})")
    if not isinstance(res, dict) or not isinstance(res.get("runs"), list) or not res["runs"]:
        raise InputError(f'{path}: needs a non-empty "runs" list')
    runs = [load_run(out_dir, r) for r in res["runs"]]
    if len({(r["imu"], r["config"]) for r in runs}) != len(runs):
        raise InputError(f"{path}: more than one run per IMU and configuration")
    return str(res.get("scenario", "?")), runs, res.get("paper_reference", True) is not False


def decimate(a):
    """At most about MAX_POINTS rows, keeping the last one."""
    step = math.ceil(len(a) / MAX_POINTS)
    return a if step <= 1 else np.vstack([a[::step], a[-1:]])


def yaw(q):  # q columns: qx qy qz qw
    x, y, z, w = q.T
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def save(fig, out_dir, name, *axes, legend_size=None):
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=legend_size)
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(f"{PROG}: wrote {path}")


def colour(imu):
    return COLOURS.get(imu, "tab:green")


def plot_all(out_dir, scenario, runs, paper_reference=True):
    fig, ax = plt.subplots(figsize=FIGSIZE)
    gt = decimate(runs[0]["gt"])
    ax.plot(gt[:, 1], gt[:, 2], color="black", lw=1.5, label="ground truth")
    for r in runs:
        e = decimate(r["est"])
        ax.plot(e[:, 1], e[:, 2], color=colour(r["imu"]), ls=r["ls"], lw=1,
                label=f"estimate ({r['label']})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set(xlabel="x [m]", ylabel="y [m]", title=f"{scenario}: top view")
    save(fig, out_dir, "top_view.png", ax)

    t0 = gt[0, 0] if gt[0, 0] > 1e6 else 0.0  # a log on UNIX time: seconds from its start
    fig, ax = plt.subplots(figsize=FIGSIZE)
    ax.plot(gt[:, 0] - t0, gt[:, 3], color="black", lw=1.5, label="ground truth")
    for r in runs:
        e = decimate(r["est"])
        ax.plot(e[:, 0] - t0, e[:, 3], color=colour(r["imu"]), ls=r["ls"], lw=1,
                label=f"estimate ({r['label']})")
    ax.set(xlabel="time [s]" if t0 == 0.0 else "time from the start [s]", ylabel="z [m]",
           title=f"{scenario}: base height")
    save(fig, out_dir, "height_over_time.png", ax)

    width = max(FIGSIZE[0], 3.5 * len(runs))  # four runs (two IMUs x IMU-LO, IMU-LO-VO) side by side
    fig, axes = plt.subplots(2, len(runs), figsize=(width, FIGSIZE[1]), sharex="col", squeeze=False)
    for col, r in enumerate(runs):
        est, gt, top, bottom = r["est"], r["gt"], axes[0, col], axes[1, col]
        err = est[:, 1:4] - gt[:, 1:4]
        dyaw = (np.degrees(yaw(est[:, 4:8]) - yaw(gt[:, 4:8])) + 180.0) % 360.0 - 180.0
        d = decimate(np.column_stack([est[:, 0] - t0, err, np.linalg.norm(err, axis=1), dyaw]))
        for i, name in enumerate(["x", "y", "z"]):
            top.plot(d[:, 0], d[:, 1 + i], lw=1, label=name)
        top.plot(d[:, 0], d[:, 4], color="black", lw=1.5, label="norm")
        top.set(ylabel="position error [m]", title=f"{r['label']}:\nestimate - truth")
        bottom.plot(d[:, 0], d[:, 5], color=colour(r["imu"]), lw=1, label="yaw")
        bottom.set(xlabel="time [s]", ylabel="yaw error [deg]")
    fig.suptitle(f"{scenario}: error over time")
    save(fig, out_dir, "error_over_time.png", *axes.flat, legend_size="small")

    fig, ax = plt.subplots(figsize=FIGSIZE)
    values = np.concatenate([r["ddt"] for r in runs])
    bins = np.histogram_bin_edges(values, bins=30) if values.size else 10
    for r in runs:
        c, lab, n = colour(r["imu"]), r["label"], r["ddt"].size
        if n:
            ax.hist(r["ddt"], bins=bins, color=c, alpha=0.45 if r["ls"] == "-" else 0.25,
                    hatch=None if r["ls"] == "-" else "//", label=f"{lab} windows (n={n})")
        ax.axvline(r["median"], color=c, ls=r["ls"], lw=2,
                   label=f"{lab} median {r['median']:.3g} cm/m")
    for imu, lab, v in PAPER_DDT if paper_reference else []:
        ax.axvline(v, color=colour(imu), ls=":", lw=2, label=f"{lab}: {v} cm/m")
    ax.set(xlabel="DDT XYZ per 10 s window [cm/m]", ylabel="windows",
           title=f"{scenario}: DDT XYZ")
    save(fig, out_dir, "ddt_histogram.png", ax, legend_size="small")

    with_eq11 = [r for r in runs if r["eq11"] is not None]
    if with_eq11:
        fig, (tr, rot) = plt.subplots(2, 1, figsize=FIGSIZE, sharex=True)
        for r in with_eq11:
            e = decimate(r["eq11"])
            kw = dict(color=colour(r["imu"]), ls=r["ls"], lw=1, marker=".", ms=3, label=r["label"])
            tr.plot(e[:, 0], e[:, 1], **kw)
            rot.plot(e[:, 0], e[:, 2], **kw)
        tr.set(ylabel="translation error [m]", title=f"{scenario}: eq. 11 pose error per sweep")
        rot.set(xlabel="time [s]", ylabel="rotation error [deg]")
        save(fig, out_dir, "eq11.png", tr, rot)


def main(argv):
    if len(argv) != 2:
        print(f"usage: {PROG} OUT_DIR", file=sys.stderr)
        return 2
    try:
        scenario, runs, paper_reference = load_results(argv[1])
    except (InputError, OSError) as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    try:
        plot_all(argv[1], scenario, runs, paper_reference)
    except OSError as e:
        print(f"{PROG}: error: cannot write plots: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
