#!/usr/bin/env bash
# The held-out benchmark: problems of every family drawn by `generate` from a seed that no
# setting was chosen on, each planned once with the default input set (table1_evolved) and
# once with Table I alone, 60 s per run, then the figures: solved (exact and confirmed by
# the replay), wall time, path steps, by family and in all, and the runs that ended stuck
# planned again without the stuck rule and twice the time (LONGER_LIMIT, 120 s) to see
# whether a longer run solves them. Takes about 40 minutes on 2 cores, and as long again for
# the longer runs; not part of the test command. A run whose start, moved by its seed,
# touches an obstacle counts as not solved (`invalid_start`): the generator checks the
# unmoved start.
#
#   bash benches/heldout.sh            # the committed held-out set (checked by its checksum)
#   SEED=1 COUNT=10 bash benches/heldout.sh   # another set (the tuning set is seed 1)
set -euo pipefail
cd "$(dirname "$0")/.."
SEED="${SEED:-20261217}"
COUNT="${COUNT:-34}"
out=bench-out/heldout
sets="$out/problems"
cargo build --release --quiet --bin generate --bin bench --bin plan
rm -rf "$sets"
for f in walls boxes corridors gap overhead mixed; do
    target/release/generate --family "$f" --count "$COUNT" --seed "$SEED" --out "$sets/$f"
done
sum="$(cat "$sets"/*/*.ron | sha256sum | cut -d' ' -f1)"
echo "set: seed $SEED, $COUNT per family, $(ls "$sets"/*/*.ron | wc -l) problems, sha256 $sum"
if [ "$SEED" = 20261217 ] && [ "$COUNT" = 34 ]; then
    want="$(cat benches/heldout/SHA256)"
    if [ "$sum" != "$want" ]; then
        echo "error: the held-out set differs from the committed one (sha256 $want)" >&2
        exit 1
    fi
fi
target/release/bench benches/sweeps/heldout.ron --out "$out/runs" --fresh
python3 benches/heldout_summary.py "$out/runs/runs.csv" "$sets" "$out"
