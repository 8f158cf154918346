"""Plan the paper's Fig. 11 problem from Python and draw the explored tree (Fig. 13).

    pip install . matplotlib
    python examples/plan_fig11.py [--time-limit 120] [--out fig11_tree.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

import mtran  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--time-limit", type=float, default=120.0)
    ap.add_argument("--max-iterations", type=int, default=None)
    ap.add_argument("--seed", type=int, default=None)  # None: the scenario's own (solved in about 10 s)
    ap.add_argument("--out", default="fig11_tree.png")
    args = ap.parse_args()

    scenario = mtran.Scenario.load(ROOT / "scenarios" / "fig11_obstacle_front.ron")
    result = mtran.plan(scenario, seed=args.seed, time_limit=args.time_limit, max_iterations=args.max_iterations)
    replay = result.replay()
    print(f"{result.status}: {len(result.path)} steps, {len(result.tree)} nodes, {result.wall_seconds:.0f} s;"
          f" replay reached the goal: {replay.reached_goal}")

    v, e = result.tree.vertices, result.tree.edges
    fig, ax = plt.subplots(figsize=(9, 7))
    for parent, child, _ in e:
        ax.plot(v[[parent, child], 0], v[[parent, child], 1], color="tab:blue", lw=0.6)
    ax.plot(replay.pose[:, 0], replay.pose[:, 1], color="tab:red", lw=3, label="path (replayed)")
    for ob in scenario.obstacles:
        (cx, cy, _), (sx, sy, _) = ob.center, ob.size
        ax.add_patch(Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, angle=ob.yaw_deg, rotation_point="center",
                               color="0.6"))
    ax.plot(*scenario.start[:2], "go", ms=10, label="start")
    ax.plot(*scenario.goal[:2], "o", color="orange", ms=10, label="goal")
    (x0, y0), (x1, y1) = scenario.bounds
    ax.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal", xlabel="X (u)", ylabel="Y (u)",
           title=f"fig11: {result.status}, {len(result.tree)} nodes")
    ax.legend(loc="upper left")
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
