#!/usr/bin/env python3
"""Experiment 2's summary beside the paper's Fig. 10: for each log, the eq. 11 median translation
error and the mean correction the estimator applied, with AICP and with VO and AICP.

Usage: python3 hil_tests/eval/fig10_table.py OUT_DIR
Inputs:  OUT_DIR/log1 .. OUT_DIR/log5, each a `legato-sim run --out` folder with results.json
         (runs with "config" imu-lo, imu-lo-aicp, imu-lo-vo-aicp; "eq11": {"translation_median_m"},
         "correction_magnitude_m"). Logs that are missing are listed as not run.
Outputs: OUT_DIR/fig10.md (the table, also printed) and OUT_DIR/fig10.png (the paper's two bar
         charts: median translation error and correction magnitude per log, with and without VO).
Exit codes: 0 success, 2 no log folder or malformed input, 1 missing matplotlib or write error.
"""
import json
import os
import sys

PROG = "fig10_table.py"
LOGS = ["log1", "log2", "log3", "log4", "log5"]
GAIT = {"log1": "crawl", "log2": "crawl", "log3": "trot", "log4": "trot", "log5": "trot"}
# Paper §VII-B and Fig. 10: crawling about 3 cm with and without VO (EKF corrections about 3 mm);
# trotting (logs 3-5) 4.9 cm on average with AICP, 3.2 cm with VO too.
PAPER_CM = {"crawl": (3.0, 3.0), "trot": (4.9, 3.2)}


def fail(msg, code=2):
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    sys.exit(code)


def load(out_dir, log):
    path = os.path.join(out_dir, log, "results.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        runs = {r["config"]: r for r in doc["runs"]}
        return doc, runs
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"{path}: {e}")


def figures(run):
    """(eq. 11 median translation cm, mean correction mm) of a run, or None."""
    if run is None:
        return None
    try:
        t = 100.0 * float(run["eq11"]["translation_median_m"])
        c = run.get("correction_magnitude_m")
        return t, (1000.0 * float(c) if c is not None else float("nan"))
    except (KeyError, TypeError, ValueError) as e:
        fail(f"malformed run: {e}")


def main():
    if len(sys.argv) != 2:
        fail("usage: fig10_table.py OUT_DIR")
    out_dir = sys.argv[1]
    rows, found = [], 0
    for log in LOGS:
        loaded = load(out_dir, log)
        if loaded is None:
            rows.append((log, None))
            continue
        found += 1
        doc, runs = loaded
        rows.append((log, (doc, {c: figures(runs.get(c)) for c in
                                 ("imu-lo", "imu-lo-aicp", "imu-lo-vo-aicp")})))
    if found == 0:
        fail(f"no log folder with results.json in {out_dir} (legato-sim run --scenario logN)")

    def cell(f, i, fmt):
        return "—" if f is None else fmt.format(f[i])

    lines = ["| log | gait | s | IMU-LO eq. 11 cm | IMU-LO-AICP eq. 11 cm (paper) | "
             "IMU-LO-VO-AICP eq. 11 cm (paper) | correction mm: AICP / VO-AICP |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for log, data in rows:
        gait = GAIT[log]
        p_aicp, p_vo = PAPER_CM[gait]
        if data is None:
            lines.append(f"| {log} | {gait} | not run | — | — ({p_aicp:.1f}) | — ({p_vo:.1f}) | — |")
            continue
        doc, f = data
        lines.append(
            f"| {log} | {gait} | {doc.get('duration_s', 0):.0f} | {cell(f['imu-lo'], 0, '{:.1f}')} | "
            f"{cell(f['imu-lo-aicp'], 0, '{:.1f}')} ({p_aicp:.1f}) | "
            f"{cell(f['imu-lo-vo-aicp'], 0, '{:.1f}')} ({p_vo:.1f}) | "
            f"{cell(f['imu-lo-aicp'], 1, '{:.1f}')} / {cell(f['imu-lo-vo-aicp'], 1, '{:.1f}')} |")
    text = ("Experiment 2 (Table III's logs in the simulated industrial area) beside Fig. 10: median "
            "eq. 11 translation error over the laser sweeps, T_c from the ground truth, in the "
            "frame the first sweep fixes (the paper aligns each sweep to a prior map; its first "
            "registration relates the estimator's world to the map's); paper: crawling about 3 cm "
            "with and without VO, trotting (logs 3-5) 4.9 cm on average with AICP and 3.2 cm with "
            "VO too. Correction: the mean "
            "distance a correction moved the published position (paper: about 3 mm median while "
            "crawling).\n\n" + "\n".join(lines) + "\n")
    print(text, end="")
    try:
        with open(os.path.join(out_dir, "fig10.md"), "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        fail(f"cannot write fig10.md: {e}", 1)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail(f"{e} (apt install python3-matplotlib)", 1)
    done = [(log, d[1]) for log, d in rows if d is not None]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    x = range(len(done))
    for k, (ax, title, unit) in enumerate(zip(axes, ("median translation error (eq. 11)",
                                                     "mean correction"), ("cm", "mm"))):
        for j, (config, colour, label) in enumerate((("imu-lo-aicp", "gold", "IMU-LO-AICP"),
                                                     ("imu-lo-vo-aicp", "tab:green",
                                                      "IMU-LO-VO-AICP"))):
            vals = [f[config][k] if f[config] is not None else 0.0 for _, f in done]
            ax.bar([i + 0.4 * j - 0.2 for i in x], vals, width=0.4, color=colour, label=label)
        ax.set_xticks(list(x))
        ax.set_xticklabels([log for log, _ in done])
        ax.set_ylabel(unit)
        ax.set_title(title)
        ax.legend()
    fig.tight_layout()
    try:
        fig.savefig(os.path.join(out_dir, "fig10.png"), dpi=110)
    except OSError as e:
        fail(f"cannot write fig10.png: {e}", 1)


if __name__ == "__main__":
    main()
