# Run inside Blender (background mode): builds the reverse test's source, a
# 3-bone armature "rig" with three actions that start at frames 1, 1 and 5
# and use Bezier keys, BACK / ELASTIC / SINE easing, constant and linear keys;
# records Blender's own evaluation of each action (every bone head's world
# position at every frame, in glTF's Y-up axes) and exports the file with
# Blender's glTF exporter at its default settings.
# usage: blender -b --factory-startup --python-exit-code 1 --python blender_make.py -- \
#          OUT.glb OUT_EVALUATION.json
import json
import sys

import bpy

out_glb, out_json = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene

data = bpy.data.armatures.new("rig")
rig = bpy.data.objects.new("rig", data)
scene.collection.objects.link(rig)
bpy.context.view_layer.objects.active = rig
bpy.ops.object.mode_set(mode="EDIT")
parent = None
for name, head, tail in (("base", (0, 0, 0), (0, 0, 0.5)), ("middle", (0, 0, 0.5), (0, 0.1, 1.0)),
                         ("tip", (0, 0.1, 1.0), (0, 0.1, 1.4))):
    b = data.edit_bones.new(name)
    b.head, b.tail = head, tail
    if parent is not None:
        b.parent = parent
        b.use_connect = True
    parent = b
bpy.ops.object.mode_set(mode="POSE")
for pb in rig.pose.bones:
    pb.rotation_mode = "XYZ"

# (action, [(bone, path, index, [(frame, value, interpolation, easing)])])
actions = [
    ("swing", [
        ("base", "rotation_euler", 2, [(1, 0.0, "BEZIER", "AUTO"), (20, 1.2, "BEZIER", "AUTO"),
                                       (40, -0.4, "BEZIER", "AUTO")]),
        ("middle", "rotation_euler", 0, [(1, 0.0, "BACK", "EASE_OUT"), (40, 0.9, "BACK", "EASE_OUT")]),
        ("tip", "rotation_euler", 1, [(1, 0.0, "ELASTIC", "EASE_OUT"), (40, 1.0, "ELASTIC", "EASE_OUT")]),
    ]),
    ("hop", [
        ("base", "location", 1, [(1, 0.0, "CONSTANT", "AUTO"), (8, 0.3, "CONSTANT", "AUTO"),
                                 (16, 0.1, "CONSTANT", "AUTO"), (24, 0.0, "CONSTANT", "AUTO")]),
        ("middle", "rotation_euler", 0, [(1, 0.0, "LINEAR", "AUTO"), (12, -0.8, "LINEAR", "AUTO"),
                                         (24, 0.2, "LINEAR", "AUTO")]),
        ("tip", "rotation_euler", 2, [(1, 0.0, "SINE", "EASE_IN_OUT"), (24, 1.4, "SINE", "EASE_IN_OUT")]),
    ]),
    ("reach", [
        ("base", "rotation_euler", 0, [(5, 0.0, "SINE", "EASE_IN"), (30, 0.7, "SINE", "EASE_IN")]),
        ("middle", "rotation_euler", 2, [(5, 0.0, "BEZIER", "AUTO"), (18, -1.1, "BEZIER", "AUTO"),
                                         (30, 0.3, "BEZIER", "AUTO")]),
        ("tip", "location", 0, [(5, 0.0, "LINEAR", "AUTO"), (30, 0.05, "LINEAR", "AUTO")]),
    ]),
]

rig.animation_data_create()
ad = rig.animation_data
made = []
for action_name, curves in actions:
    action = bpy.data.actions.new(action_name)
    ad.action = action
    for bone, prop, index, keys in curves:
        pb = rig.pose.bones[bone]
        for frame, value, _, _ in keys:
            getattr(pb, prop)[index] = value
            pb.keyframe_insert(prop, index=index, frame=frame, group=bone)
        getattr(pb, prop)[index] = 0.0
        fc = action.fcurves.find('pose.bones["%s"].%s' % (bone, prop), index=index)
        for kp, (_, _, interpolation, easing) in zip(fc.keyframe_points, keys):
            kp.interpolation = interpolation
            kp.easing = easing
    made.append(action)
    track = ad.nla_tracks.new()
    track.name = action_name
    track.strips.new(action_name, int(action.frame_range[0]), action)
    ad.action = None

# Blender's own evaluation of each action alone.
bpy.ops.object.mode_set(mode="OBJECT")
result = {"fps": scene.render.fps / scene.render.fps_base, "bones": [b.name for b in data.bones],
          "actions": []}
for action in made:
    for t in ad.nla_tracks:
        t.mute = True
    # Switching actions leaves the channels the new one does not key where the
    # last one put them: each action is evaluated from the rest pose.
    for pb in rig.pose.bones:
        pb.location = (0, 0, 0)
        pb.rotation_euler = (0, 0, 0)
    ad.action = action
    start, end = (int(round(f)) for f in action.frame_range)
    frames = []
    for f in range(start, end + 1):
        scene.frame_set(f)
        ev = rig.evaluated_get(bpy.context.evaluated_depsgraph_get())
        row = []
        for name in result["bones"]:
            p = ev.matrix_world @ ev.pose.bones[name].head
            row.append((p.x, p.z, -p.y))
        frames.append(row)
    result["actions"].append({"name": action.name, "start": start, "end": end, "positions": frames})
    ad.action = None
for t in ad.nla_tracks:
    t.mute = False
json.dump(result, open(out_json, "w"))
bpy.ops.export_scene.gltf(filepath=out_glb, export_format="GLB")
print("blender %s: made %s with actions %s" %
      (bpy.app.version_string, out_glb, ", ".join("%s %d-%d" % (a["name"], a["start"], a["end"])
                                                    for a in result["actions"])))
