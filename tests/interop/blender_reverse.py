# Run inside Blender (background mode): imports Kinevo's re-export of the file
# blender_make.py made and compares it with Blender's own evaluation of the
# original actions: the same action names and count, the same start and end
# frames, every bone head within MAX_MM at every frame.
# usage: blender -b --factory-startup --python-exit-code 1 --python blender_reverse.py -- \
#          REEXPORT.glb EVALUATION.json MAX_MM
import json
import math
import sys

import numpy

if "bool" not in numpy.__dict__:  # see blender_check.py
    numpy.bool = bool

import bpy

glb, json_path, max_mm = sys.argv[sys.argv.index("--") + 1:][:3]
max_mm = float(max_mm)
original = json.load(open(json_path))
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
scene = bpy.context.scene
failures = []
arms = [o for o in bpy.data.objects if o.type == "ARMATURE"]
if len(arms) != 1:
    failures.append("%d armatures, expected 1" % len(arms))
arm = arms[0]
bones = sorted(b.name for b in arm.data.bones)
if bones != sorted(original["bones"]):
    failures.append("bones %s, expected %s" % (bones, sorted(original["bones"])))
ad = arm.animation_data
tracks = {t.name: t for t in ad.nla_tracks} if ad else {}
names = sorted(a["name"] for a in original["actions"])
if sorted(tracks) != names:
    failures.append("actions %s, expected %s" % (sorted(tracks), names))
worst_all = 0.0
for want in original["actions"]:
    track = tracks.get(want["name"])
    if track is None:
        continue
    action = track.strips[0].action
    start, end = action.frame_range
    if abs(start - want["start"]) > 1e-3 or abs(end - want["end"]) > 1e-3:
        failures.append("%s: frames %.3f-%.3f, Blender made %d-%d" %
                        (want["name"], start, end, want["start"], want["end"]))
    for t in ad.nla_tracks:
        t.mute = True
    ad.action = action
    worst, at = 0.0, None
    for i, row in enumerate(want["positions"]):
        f = want["start"] + i
        scene.frame_set(f)
        ev = arm.evaluated_get(bpy.context.evaluated_depsgraph_get())
        for name, p0 in zip(original["bones"], row):
            p = ev.matrix_world @ ev.pose.bones[name].head
            e = math.dist((p.x, p.z, -p.y), p0) * 1000.0
            if e > worst:
                worst, at = e, (f, name)
    worst_all = max(worst_all, worst)
    print("reverse: %-6s frames %d-%d  max %.4f mm" % (want["name"], want["start"], want["end"], worst))
    if worst > max_mm:
        failures.append("%s: bone %s at frame %d is %.3f mm from Blender's own evaluation" %
                        (want["name"], at[1], at[0], worst))
print("reverse: %d actions through Kinevo, largest error %.4f mm" % (len(tracks), worst_all))
if failures:
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1)
