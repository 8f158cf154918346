"""Watch a replay in the rerun viewer: ``pip install mtran[viz]``.

The replay is read from ``replay.glb`` (what ``plan`` and ``PlanResult.write`` write, or
``simulate --glb``): every node becomes an entity under ``world/`` with its mesh (coloured as
in the file), the robot's bodies move along the file's animation on the ``time`` timeline
(seconds), and the scene (ground, obstacles, start and goal) stays put.

>>> import mtran, mtran.viz                                   # doctest: +SKIP
>>> result = mtran.plan(mtran.Scenario.load("scenarios/fig12_under_obstacle.ron"))
>>> mtran.viz.log_replay(result, path="fig12.rrd")            # then: rerun fig12.rrd

The extra needs ``rerun-sdk`` (the viewer and its recording format) and ``pygltflib`` (to read
the glTF file); neither is needed by the core package.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from ._mtran import PlanResult

__all__ = ["log_replay", "read_glb"]

_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
_DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}


def _accessor(gltf: Any, blob: bytes, index: int) -> np.ndarray:
    a = gltf.accessors[index]
    view = gltf.bufferViews[a.bufferView]
    n, dtype = _COMPONENTS[a.type], np.dtype(_DTYPES[a.componentType])
    start = (view.byteOffset or 0) + (a.byteOffset or 0)
    stride = view.byteStride or n * dtype.itemsize
    if stride != n * dtype.itemsize:
        raise ValueError(f"accessor {index}: interleaved buffer views are not supported")
    return np.frombuffer(blob, dtype, a.count * n, start).reshape(a.count, n)


def read_glb(source: Union["PlanResult", bytes, str, os.PathLike[str]]) -> dict[str, Any]:
    """The nodes and the animation of a glTF binary, as numpy arrays.

    Returns ``{"nodes": [...], "times": (T,) array, "frame": "Y up, metres"}``; each node is a
    dict with ``name``, ``translation`` (3), ``rotation`` (xyzw), ``meshes`` (a list of
    ``(positions (V, 3), triangles (F, 3), rgba)``) and, if it is animated, ``track``:
    ``(translations (T, 3), rotations (T, 4))``.
    """
    import pygltflib  # type: ignore[import-untyped]

    if isinstance(source, (bytes, bytearray)):
        gltf = pygltflib.GLTF2.load_from_bytes(bytes(source))
    elif hasattr(source, "replay_glb"):
        gltf = pygltflib.GLTF2.load_from_bytes(source.replay_glb())
    else:
        gltf = pygltflib.GLTF2().load(os.fspath(source))
    blob = gltf.binary_blob()
    if blob is None:
        raise ValueError("not a glTF binary with a buffer")
    nodes = []
    for node in gltf.nodes:
        meshes = []
        if node.mesh is not None:
            for prim in gltf.meshes[node.mesh].primitives:
                pos = _accessor(gltf, blob, prim.attributes.POSITION)
                tri = _accessor(gltf, blob, prim.indices).reshape(-1, 3)
                rgba = [1.0, 1.0, 1.0, 1.0]
                if prim.material is not None:
                    pbr = gltf.materials[prim.material].pbrMetallicRoughness
                    if pbr is not None and pbr.baseColorFactor is not None:
                        rgba = list(pbr.baseColorFactor)
                meshes.append((pos, tri, rgba))
        nodes.append(
            {
                "name": node.name,
                "translation": np.array(node.translation or [0.0, 0.0, 0.0], dtype=np.float32),
                "rotation": np.array(node.rotation or [0.0, 0.0, 0.0, 1.0], dtype=np.float32),
                "meshes": meshes,
            }
        )
    times = np.zeros(0, dtype=np.float32)
    for anim in gltf.animations[:1]:
        for ch in anim.channels:
            sampler = anim.samplers[ch.sampler]
            times = _accessor(gltf, blob, sampler.input).reshape(-1)
            out = _accessor(gltf, blob, sampler.output)
            node = nodes[ch.target.node]
            track = node.setdefault("track", [None, None])
            track[0 if ch.target.path == "translation" else 1] = out
    for node in nodes:
        if "track" in node:
            node["track"] = tuple(node["track"])
    return {"nodes": nodes, "times": times, "frame": "Y up, metres"}


def _srgb(linear: list[float]) -> list[int]:
    """A glTF base colour (linear) as 8-bit sRGB with alpha."""
    out = []
    for c in linear[:3]:
        s = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
        out.append(int(round(max(0.0, min(1.0, s)) * 255)))
    return out + [int(round(linear[3] * 255)) if len(linear) > 3 else 255]


def log_replay(
    source: Union["PlanResult", bytes, str, os.PathLike[str]],
    path: Optional[Union[str, os.PathLike[str]]] = None,
    recording: Any = None,
    application_id: str = "mtran",
) -> Any:
    """Logs a replay (a ``PlanResult``, ``replay.glb`` bytes or a path to a ``.glb``) to a
    rerun recording and returns the ``rerun.RecordingStream``.

    With ``path`` the recording is saved there as an ``.rrd`` file (open it with ``rerun
    FILE``) and closed; with ``recording`` it is logged to that stream (for example one that
    spawned a viewer); with neither, to a new stream that buffers it in memory.

    Entities: ``world`` (Y up), ``world/<node name>`` per node with a static ``Mesh3D`` per
    primitive under it (``.../mesh_<k>``) and, for the robot's bodies, a ``Transform3D`` at
    every sample of the animation on the ``time`` timeline (seconds from the start).
    """
    import rerun as rr

    data = read_glb(source)
    rec = recording if recording is not None else rr.RecordingStream(application_id)
    if path is not None:
        rec.save(os.fspath(path))
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Y_UP, static=True)
    for node in data["nodes"]:
        entity = f"world/{_entity(node['name'])}"
        for k, (pos, tri, rgba) in enumerate(node["meshes"]):
            colour = np.tile(np.array(_srgb(rgba), dtype=np.uint8), (len(pos), 1))
            rec.log(
                f"{entity}/mesh_{k}",
                rr.Mesh3D(vertex_positions=pos, triangle_indices=tri, vertex_colors=colour),
                static=True,
            )
        if "track" not in node:
            rec.log(
                entity,
                rr.Transform3D(translation=node["translation"], quaternion=rr.Quaternion(xyzw=node["rotation"])),
                static=True,
            )
    times = np.asarray(data["times"], dtype=np.float64)
    for node in data["nodes"]:
        if "track" in node:
            trans, rot = node["track"]
            rec.send_columns(
                f"world/{_entity(node['name'])}",
                indexes=[rr.TimeColumn("time", duration=times)],
                columns=rr.Transform3D.columns(translation=trans, quaternion=rot),
            )
    if path is not None:
        rec.flush()
        rec.disconnect()
    return rec


def _entity(name: Optional[str]) -> str:
    """A node name as one entity path part: letters, digits, ``.``, ``_`` and ``-`` kept,
    anything else (``+`` of bonded blocks, ``/``, spaces) as ``_``."""
    text = name or "node"
    return "".join(c if c.isascii() and (c.isalnum() or c in "._-") else "_" for c in text)
