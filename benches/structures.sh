#!/usr/bin/env bash
# "More coherent structures" (BENCHMARKS.md): for each structure of the library other than
# the nine-module robot, what `learn` measured (from its shipped report,
# benches/structures/NAME.json: the straight and turning inputs' motion per 2 s step from
# start states the search never saw, and the time it took), then its open field and fig11's
# wall (caterpillar9 also under fig12's bar) over seeds 1-10 (benches/sweeps/structures.ron),
# then the selection scenarios (scenarios/structures/select_*.ron) over seeds 1-10: which
# structure each run chose, and its planning time.
#
#   bash benches/structures.sh [--learn]     # --learn: run `learn` on each structure first,
#                                            # timed, into learned/NAME (about 35 min)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin learn --bin plan --bin bench
robots="caterpillar9 caterpillar5 caterpillar3 mini_walker folded5 folded3"
if [[ "${1:-}" == "--learn" ]]; then
    for r in $robots; do
        start=$(date +%s.%N)
        flags=()
        # caterpillar5 also learns its low crawls (scenarios/robots/README.md).
        if [[ "$r" == caterpillar5 ]]; then
            flags=(--behaviours forward,backward,turn_left,turn_right,sideways_left,sideways_right,low,low_sideways_left,low_sideways_right,veer_left,veer_right --low-height 1.1)
        fi
        # caterpillar9 also learns its spins, the mini walker its veers.
        if [[ "$r" == caterpillar9 ]]; then
            flags=(--behaviours forward,backward,turn_left,turn_right,sideways_left,sideways_right,spin_left,spin_right)
        fi
        if [[ "$r" == mini_walker ]]; then
            flags=(--behaviours forward,backward,turn_left,turn_right,sideways_left,sideways_right,veer_left,veer_right)
        fi
        target/release/learn "$r" "${flags[@]}" --out "learned/$r" --fresh 2>/dev/null
        echo "learn $r: $(python3 -c "print(f'{$(date +%s.%N) - $start:.0f}')") s wall"
    done
fi
python3 - $robots <<'PY'
import json, sys
print("| structure | best straight (u/step) | best turn (deg/step) | learn (s, 2 cores) | rollouts |")
print("|---|---|---|---|---|")
for r in sys.argv[1:]:
    rep = json.load(open(f"benches/structures/{r}.json"))
    # Turns and spins are in degrees; veers go on an arc, neither straight nor a turn.
    turning = lambda i: i["behaviour"].startswith(("turn_", "spin_"))
    straight = max((i for i in rep["inputs"] if not turning(i) and "veer" not in i["behaviour"]),
                   key=lambda i: i["per_step"])
    turn = max((i for i in rep["inputs"] if turning(i)), key=lambda i: i["per_step"])
    print(f"| {r} | {straight['per_step']:.2f} ({straight['name']}) | {turn['per_step']:.1f} ({turn['name']}) "
          f"| {rep['seconds']['total']:.0f} | {rep['rollouts']} |")
PY
target/release/bench benches/sweeps/structures.ron --fresh >/dev/null
cat bench-out/structures/summary.md
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for s in select_slot select_open select_tunnel; do
    for seed in 1 2 3 4 5 6 7 8 9 10; do
        start=$(date +%s.%N)
        target/release/plan "scenarios/structures/$s.ron" --seed "$seed" --threads 1 --out "$work/$s-$seed" >/dev/null 2>&1 || true
        wall=$(python3 -c "print(f'{$(date +%s.%N) - $start:.1f}')")
        python3 - "$work/$s-$seed/plan.json" "$s" "$seed" "$wall" <<'PY'
import json, sys
path, name, seed, wall = sys.argv[1:]
try:
    plan = json.load(open(path))
except FileNotFoundError:
    print(f"{name} seed {seed}: no plan written ({wall} s)")
    sys.exit()
chosen = [s for s in plan["structures"] if s.get("chosen")][0]
others = ", ".join(f"{s.get('robot', '?')} {s.get('status', s.get('error', ''))[:40]}" for s in plan["structures"])
print(f"{name} seed {seed}: chose {chosen['robot']} solved={chosen['solved']} {chosen['path_steps']} steps "
      f"planning {chosen['planning_seconds']:.1f} s, wall {wall} s  [{others}]")
PY
    done
done
