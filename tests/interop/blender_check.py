# Run inside Blender (background mode): imports a Kinevo export with Blender's
# own glTF importer at its default settings and compares, for every clip and
# frame, every bone head's world position with Kinevo's FK (interop_fk JSON).
# usage: blender -b --factory-startup --python-exit-code 1 --python blender_check.py -- \
#          EXPORT.glb FK.json MAX_MM
import json
import math
import sys

import numpy

# Debian 12's Blender 3.4 importer still says np.bool, which numpy 1.24 removed
# (it fails on any mesh with normals); the alias is what numpy used to give.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

import bpy

glb, fk_path, max_mm = sys.argv[sys.argv.index("--") + 1:][:3]
max_mm = float(max_mm)
fk = json.load(open(fk_path))
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
scene = bpy.context.scene
fps = scene.render.fps / scene.render.fps_base
failures = []

armatures = {o.name: o for o in bpy.data.objects if o.type == "ARMATURE"}
if sorted(armatures) != sorted(fk["characters"]):
    failures.append("armatures %s, expected one per character %s" %
                    (sorted(armatures), sorted(fk["characters"])))
for name, arm in armatures.items():
    want = fk["characters"].get(name)
    if want is None:
        continue
    bones = sorted(b.name for b in arm.data.bones)
    if bones != sorted(want["joints"]):
        renamed = sorted(set(bones) - set(want["joints"]))
        failures.append("armature %s: bones differ from the joints (unexpected: %s)" %
                        (name, renamed[:5]))

report = []
for clip in fk["clips"]:
    arm = armatures.get(clip["character"])
    if arm is None:
        failures.append("clip %s: no armature %s" % (clip["name"], clip["character"]))
        continue
    ad = arm.animation_data
    tracks = {t.name: t for t in ad.nla_tracks} if ad else {}
    if clip["name"] not in tracks:
        failures.append("clip %s: armature %s has no NLA track of that name (tracks %s)" %
                        (clip["name"], arm.name, sorted(tracks)))
        continue
    action = tracks[clip["name"]].strips[0].action
    # Blender names every imported action "<animation>_<object>".
    if action.name != clip["name"] + "_" + arm.name:
        failures.append("clip %s: action named %s" % (clip["name"], action.name))
    for other_name, other in armatures.items():
        if other is not arm and other.animation_data and \
                clip["name"] in [t.name for t in other.animation_data.nla_tracks]:
            failures.append("clip %s also animates %s" % (clip["name"], other_name))
    for t in ad.nla_tracks:
        t.mute = True
    ad.action = action
    end = action.frame_range[1] / fps
    if abs(end - clip["duration"]) > 1e-3:
        failures.append("clip %s: action ends at %.4f s, clip lasts %.4f s" %
                        (clip["name"], end, clip["duration"]))
    worst = 0.0
    worst_at = None
    for t, frame in zip(clip["times"], clip["positions"]):
        x = t * fps
        scene.frame_set(int(math.floor(x)), subframe=x - math.floor(x))
        depsgraph = bpy.context.evaluated_depsgraph_get()
        evaluated = arm.evaluated_get(depsgraph)
        world = evaluated.matrix_world
        for j, joint in enumerate(fk["characters"][clip["character"]]["joints"]):
            pb = evaluated.pose.bones.get(joint)
            if pb is None:
                continue
            p = world @ pb.head
            # Blender is Z-up: glTF (x, y, z) arrives as (x, -z, y).
            got = (p.x, p.z, -p.y)
            e = math.dist(got, frame[j]) * 1000.0
            if e > worst:
                worst, worst_at = e, (t, joint)
    report.append({"clip": clip["name"], "character": clip["character"],
                   "frames": len(clip["times"]), "max_mm": worst})
    print("blender: %-14s %-9s %3d frames  max %.4f mm%s" %
          (clip["name"], clip["character"], len(clip["times"]), worst,
           "" if worst_at is None else " (t=%.3f s, %s)" % worst_at))
    if worst > max_mm:
        failures.append("clip %s: joint %s at t=%.3f s is %.3f mm from Kinevo's FK" %
                        (clip["name"], worst_at[1], worst_at[0], worst))

print("blender %s: %d armatures, %d clips, largest error %.4f mm" %
      (bpy.app.version_string, len(armatures), len(report),
       max([r["max_mm"] for r in report] or [0.0])))
if failures:
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1)
