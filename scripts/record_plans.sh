#!/usr/bin/env bash
# Records what a refactoring must not change: the path (inputs of each step) of fig11, fig12
# and slalom with seeds 1-3, and the explored tree of the paper's RRT on fig11 (seed 1, three
# iterations). Run it before and after a change and compare the two folders:
#
#   bash scripts/record_plans.sh out/record-before
#   ... change ...
#   bash scripts/record_plans.sh out/record-after
#   diff -r out/record-before out/record-after && echo identical
#
# The plan's inputs, poses, status and counts are taken from plan.json (its timings are not
# compared).
set -euo pipefail
cd "$(dirname "$0")/.."
dest="${1:?usage: record_plans.sh OUT_DIR}"
mkdir -p "$dest"
cargo build --release --quiet --bin plan
plan=target/release/plan
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for name in fig11_obstacle_front fig12_under_obstacle slalom; do
    for seed in 1 2 3; do
        "$plan" "scenarios/$name.ron" --seed "$seed" --threads 2 --out "$work/$name-$seed" >/dev/null 2>&1 || true
        python3 - "$work/$name-$seed/plan.json" >"$dest/$name-seed$seed.txt" <<'PY'
import json, sys
plan = json.load(open(sys.argv[1]))
def walk(v, path=""):
    """Every field whose name says it is a path step's input or pose, in file order."""
    if isinstance(v, dict):
        for k, x in v.items():
            yield from walk(x, f"{path}.{k}")
    elif isinstance(v, list):
        for i, x in enumerate(v):
            yield from walk(x, f"{path}[{i}]")
    else:
        yield path, v
for p, v in walk(plan.get("path", plan)):
    print(p, v)
print("status", plan.get("status"))
for k, v in sorted(plan.get("counts", {}).items()):
    print("counts", k, v)
PY
    done
done
"$plan" benches/baseline/fig11_obstacle_front_rrt.ron --seed 1 --max-iterations 3 \
    --out "$work/rrt" >/dev/null 2>&1 || true
cp "$work/rrt/tree.json" "$dest/fig11_rrt_tree.json"
echo "recorded into $dest"
