"""`replay.glb` read back with an independent reader (pygltflib), and `mtran.viz`'s rerun
recording read back with rerun's own reader."""

import json
import pathlib

import numpy as np
import pygltflib
import pytest

import mtran
import mtran.viz
from conftest import SCENARIOS


@pytest.fixture(scope="module")
def fig12() -> mtran.PlanResult:
    # Three physics steps of the model planner: a path of a few steps.
    s = mtran.Scenario.load(SCENARIOS / "fig12_under_obstacle.ron")
    r = mtran.plan(s, max_iterations=3)
    assert r.path, "three steps of the model planner make a path"
    return r


def _accessor(gltf: pygltflib.GLTF2, index: int) -> np.ndarray:
    a = gltf.accessors[index]
    v = gltf.bufferViews[a.bufferView]
    n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a.type]
    start = (v.byteOffset or 0) + (a.byteOffset or 0)
    return np.frombuffer(gltf.binary_blob(), np.float32, a.count * n, start).reshape(a.count, n)


def _z_up(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """A node's translation and rotation (glTF, Y up) as a packed physics pose (Z up)."""
    return np.array([t[0], -t[2], t[1], q[0], -q[2], q[1], q[3]], dtype=np.float32)


def test_replay_glb_holds_the_bodies_and_the_replayed_motion(fig12: mtran.PlanResult, tmp_path: pathlib.Path) -> None:
    out = tmp_path / "out"
    fig12.write(out)
    plan = json.loads((out / "plan.json").read_text())
    gltf = pygltflib.GLTF2().load(str(out / "replay.glb"))
    assert (out / "replay.glb").read_bytes() == fig12.replay_glb()

    robot = mtran.Robot.nine_module()
    bodies = robot.body_names
    assert len(bodies) == 19
    # The bodies, the ground, fig12's bar, start and goal.
    assert [n.name for n in gltf.nodes] == bodies + ["ground", "obstacle 1", "start", "goal"]
    assert len(gltf.animations) == 1
    anim = gltf.animations[0]
    assert len(anim.channels) == 2 * len(bodies)
    steps, dt = len(fig12.path), plan["timings"]["path_sim_seconds"] / len(fig12.path)
    tracks: dict[int, dict[str, np.ndarray]] = {}
    times = np.zeros(0)
    for ch in anim.channels:
        s = anim.samplers[ch.sampler]
        times = _accessor(gltf, s.input).reshape(-1)
        tracks.setdefault(ch.target.node, {})[ch.target.path] = _accessor(gltf, s.output)
    assert times[-1] == pytest.approx(steps * dt, abs=1e-4)
    per_step = round(dt * 30)
    assert len(times) == steps * per_step + 1

    # At the end of every step the nodes are where the simulator puts the bodies of the
    # state the path reached.
    sim = mtran.Simulator(robot)
    for k, step in enumerate(fig12.path, start=1):
        i = k * per_step
        assert times[i] == pytest.approx(k * dt, abs=1e-4)
        want = sim.body_poses(step["state"])
        for b in range(len(bodies)):
            got = _z_up(tracks[b]["translation"][i], tracks[b]["rotation"][i])
            assert np.abs(got[:3] - want[b, :3]).max() < 1e-5, (k, b)
            assert 1.0 - abs(float(np.dot(got[3:], want[b, 3:]))) < 1e-5, (k, b)


def test_viz_saves_a_rerun_recording_that_reads_back(fig12: mtran.PlanResult, tmp_path: pathlib.Path) -> None:
    from rerun.chunk import RrdReader

    path = tmp_path / "fig12.rrd"
    mtran.viz.log_replay(fig12, path=path)
    data = mtran.viz.read_glb(fig12)
    rows: dict[str, int] = {}
    translations: dict[str, np.ndarray] = {}
    for chunk in RrdReader(str(path)).store().stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
        batch = chunk.to_record_batch()
        names = batch.schema.names
        col = next((c for c in names if c.endswith("Transform3D:translation")), None)
        if col is not None and not chunk.is_static:
            translations[chunk.entity_path] = np.array(batch.column(col).to_pylist(), dtype=np.float32).reshape(-1, 3)
    bodies = mtran.Robot.nine_module().body_names
    n = len(data["times"])
    assert n == len(fig12.path) * 60 + 1
    for name in bodies:
        entity = "/world/" + name.replace("+", "_")
        # One transform per sample of the animation, equal to the file's.
        assert rows[entity] == n, entity
        track = next(nd["track"] for nd in data["nodes"] if nd["name"] == name)
        assert np.array_equal(translations[entity], track[0]), entity
    # Every mesh of the file: one per block (18), per link (9), the ground's two shades, the
    # bar, start and goal.
    meshes = [e for e in rows if "/mesh_" in e]
    assert len(meshes) == 18 + 9 + 2 + 1 + 2
