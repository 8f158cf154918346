#!/usr/bin/env bash
# Plans that change shape: every shipped scenario that allows reconfiguration
# (`reconfigure: true`), seeds 1-10 (the settings were chosen on seeds 11-14), with the default
# settings, one `plan` run each; then the figures: solved (exact, every leg replayed in
# physics, the last in the goal), the plan kept (the structure alone, or the change and where),
# locomotion steps, reconfiguration motions and bond changes, the plan's duration, and the
# wall time of the whole command (median and range). Also the scenarios that do not allow a
# change (open field, fig11, fig12) get none: their plan.json has no `legs`. About 2 minutes
# on 2 cores; not part of the test command.
#
#   bash benches/reshape.sh
#   SEEDS="1 2 3" bash benches/reshape.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS="${SEEDS:-1 2 3 4 5 6 7 8 9 10}"
out=bench-out/reshape
cargo build --release --quiet --bin plan
rm -rf "$out"
mkdir -p "$out"
for f in $(grep -l "reconfigure: true" scenarios/*.ron scenarios/structures/*.ron); do
    name="$(basename "$f" .ron)"
    for s in $SEEDS; do
        t0=$(date +%s.%N)
        code=0
        target/release/plan "$f" --seed "$s" --out "$out/$name/$s" > "$out/$name-$s.log" 2>&1 || code=$?
        t1=$(date +%s.%N)
        echo "$name $s $code $(echo "$t1 - $t0" | bc)" >> "$out/runs.txt"
    done
done
# The same plan on 1, 2 and 8 threads: every locomotion leg's trajectory.csv (the replayed
# poses) and the change's reconfig.json (each motion's latch time and distance) must agree to
# the byte.
for t in 1 2 8; do
    target/release/plan scenarios/structures/reshape_slot.ron --seed 7 --threads "$t" --out "$out/threads/$t" > /dev/null 2>&1
done
for t in 2 8; do
    for f in $(cd "$out/threads/1" && find legs -name trajectory.csv -o -name reconfig.json | sort); do
        cmp -s "$out/threads/1/$f" "$out/threads/$t/$f" || { echo "threads $t: $f differs" >&2; exit 1; }
    done
done
echo "reshape_slot seed 7 on 1, 2 and 8 threads: every leg's replay and the change identical"
for f in scenarios/open_field.ron scenarios/fig11_obstacle_front.ron scenarios/fig12_under_obstacle.ron; do
    name="$(basename "$f" .ron)"
    target/release/plan "$f" --seed 1 --out "$out/plain/$name" > /dev/null 2>&1 || true
done
python3 - "$out" <<'PY'
import json, statistics, sys
from pathlib import Path
out = Path(sys.argv[1])
runs = [l.split() for l in (out / "runs.txt").read_text().splitlines()]
for name in sorted({r[0] for r in runs}):
    rows = [r for r in runs if r[0] == name]
    print(f"\n{name}, seeds {' '.join(r[1] for r in rows)}:\n")
    print("| seed | solved | plan kept | steps | motions | bond changes | plan duration (s) | wall time (s) |")
    print("|---|---|---|---|---|---|---|---|")
    solved, walls = 0, []
    for _, seed, code, wall in rows:
        p = json.loads((out / name / seed / "plan.json").read_text())
        walls.append(float(wall))
        if "legs" in p:
            change = next(l for l in p["legs"] if l["kind"] == "reconfiguration")
            where = "at the start" if p["switch"]["at_start"] else "at ({:.1f}, {:.1f})".format(*p["switch"]["pose"][:2])
            kept = f"{change['from']} to {change['to']} {where}"
            c = p["counts"]
            cells = [kept, c["path_steps"], c["motions"], c["bond_changes"], f"{p['path_seconds']:.0f}"]
        else:
            kept = p["scenario"] + ": " + ", ".join(t["structures"][0] for t in p.get("tried", [])[:1]) + " alone"
            cells = [kept, len(p["path"]), 0, 0, f"{p['timings']['path_sim_seconds']:.0f}"]
        ok = p.get("solved", code == "0") and code == "0"
        solved += ok
        print(f"| {seed} | {'yes' if ok else 'no (exit ' + code + ')'} | " + " | ".join(map(str, cells)) + f" | {float(wall):.1f} |")
    print(f"\n{name}: {solved}/{len(rows)} solved; wall time median {statistics.median(walls):.1f} s "
          f"(range {min(walls):.1f}-{max(walls):.1f})")
plain = sorted((out / "plain").iterdir())
none = [d.name for d in plain if "legs" not in json.loads((d / "plan.json").read_text())]
print(f"\nscenarios that allow no change, planned with seed 1: {len(none)}/{len(plain)} without one ({', '.join(none)})")
PY
