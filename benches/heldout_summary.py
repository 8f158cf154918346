"""Figures of the held-out benchmark (benches/heldout.sh) from the sweep's runs.csv: solved,
wall time and path steps per planner configuration, in all and by family; the runs that
ended stuck are planned again without the stuck rule and with four times the time limit,
to tell a stuck run of a solvable problem from one of a problem it cannot solve (two at a
time, LONGER_LIMIT seconds each, 120 by default; LONGER_PLANNER=default for one planner
configuration's only).

    python3 benches/heldout_summary.py RUNS_CSV PROBLEMS_DIR OUT_DIR
"""

import concurrent.futures
import csv
import json
import os
import pathlib
import statistics
import subprocess
import sys


def median(v: list) -> float:
    return statistics.median(v) if v else float("nan")


def main() -> None:
    runs_csv, problems, out = (pathlib.Path(a) for a in sys.argv[1:4])
    rows = list(csv.DictReader(open(runs_csv)))
    lines = []
    for planner in sorted({r["planner"] for r in rows}):
        rs = [r for r in rows if r["planner"] == planner]
        solved = [r for r in rs if r["solved"] in ("1", "true")]
        walls = [float(r["wall_time"]) for r in rs]
        lines.append(
            f"{planner}: {len(solved)}/{len(rs)} solved ({100 * len(solved) / len(rs):.1f}%), "
            f"median wall time {median(walls):.2f} s (all runs; {median([float(r['wall_time']) for r in solved]):.2f} s "
            f"of the solved), median path steps {median([int(r['path_steps']) for r in solved]):.0f}, "
            f"statuses {dict(sorted(((s, sum(1 for r in rs if r['status'] == s)) for s in {r['status'] for r in rs})))}"
        )
        for fam in sorted({r["scenario"].split("_")[0] for r in rs}):
            f = [r for r in rs if r["scenario"].startswith(fam + "_")]
            fs = [r for r in f if r["solved"] in ("1", "true")]
            lines.append(
                f"  {fam}: {len(fs)}/{len(f)}, median wall {median([float(r['wall_time']) for r in f]):.2f} s, "
                f"median steps {median([int(r['path_steps']) for r in fs]):.0f}"
            )
    only = os.environ.get("LONGER_PLANNER")
    stuck = [r for r in rows if r["status"] == "stuck" and (only is None or r["planner"] == only)]
    limit = os.environ.get("LONGER_LIMIT", "120")
    lines.append(f"stuck: {len(stuck)} runs; each planned again without the stuck rule, {limit} s:")

    def longer(r: dict) -> str:
        fam = r["scenario"].split("_")[0]
        path = problems / fam / f"{r['scenario']}.ron"
        dest = out / "longer" / f"{r['scenario']}__{r['planner']}"
        args = ["target/release/plan", str(path), "--seed", r["seed"], "--threads", "1", "--time-limit", limit,
                "--stuck-steps", "100000000", "--stuck-seconds", "604800", "--out", str(dest)]
        if r["planner"] == "table1":
            args += ["--inputs", "table1"]
        code = subprocess.run(args, capture_output=True).returncode
        plan = json.load(open(dest / "plan.json"))
        return f"  {r['scenario']} ({r['planner']}): {plan['status']} (exit {code})"

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        lines.extend(pool.map(longer, stuck))
    text = "\n".join(lines)
    print(text)
    (out / "summary.txt").write_text(text + "\n")


if __name__ == "__main__":
    main()
