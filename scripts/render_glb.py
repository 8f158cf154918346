"""Render frames of a replay.glb headless with Blender (checks the file in an independent reader).

    blender -b -P scripts/render_glb.py -- replay.glb out.png [SECONDS ...]

Imports the glTF file, follows the robot with a camera from above and behind, and writes one
image per time given (seconds from the start, default the middle of the animation) as
out_<seconds>s.png (or .jpg if OUT ends so). Prints what it imported: objects, animation
length.
"""

import sys

import numpy as np

# Blender 3.x's glTF importer uses np.bool, which NumPy 2 removed.
if not hasattr(np, "bool"):
    np.bool = bool  # type: ignore[attr-defined]

import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else []
if len(args) < 2:
    sys.exit("usage: blender -b -P scripts/render_glb.py -- replay.glb out.png [SECONDS ...]")
path, out = args[0], args[1]

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
scene = bpy.context.scene
fps = scene.render.fps / scene.render.fps_base
objects = list(bpy.data.objects)
end = max((a.frame_range[1] for a in bpy.data.actions), default=0.0)
print(f"imported {len(objects)} objects, {len(bpy.data.actions)} animated, {end / fps:.2f} s of animation")
times = [float(t) for t in args[2:]] or [end / fps / 2]

camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
sun.data.energy = 3.0
sun.rotation_euler = (0.6, 0.2, 0.5)
scene.collection.objects.link(sun)
scene.world = bpy.data.worlds.new("world")
scene.world.color = (0.8, 0.85, 0.9)
scene.render.engine = "CYCLES"
scene.cycles.samples = 32
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = 960, 540
ext = ".jpg" if out.endswith((".jpg", ".jpeg")) else ".png"
if ext == ".jpg":
    scene.render.image_settings.file_format = "JPEG"
    scene.render.image_settings.quality = 88

# The robot's bodies are the animated objects.
bodies = [o for o in objects if o.animation_data is not None and o.animation_data.action is not None]
for t in times:
    scene.frame_set(int(round(t * fps)))
    centre = sum((o.matrix_world.translation for o in bodies), Vector()) / max(len(bodies), 1)
    camera.location = centre + Vector((0.5, 0.45, 0.75))
    camera.rotation_euler = (centre - camera.location).to_track_quat("-Z", "Y").to_euler()
    scene.render.filepath = out.rsplit(".", 1)[0] + f"_{t:g}s{ext}"
    bpy.ops.render.render(write_still=True)
    print("wrote", scene.render.filepath)
