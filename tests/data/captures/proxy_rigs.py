#!/usr/bin/env python3
"""Rewrites a CMU BVH capture under another convention's joint names and
unit, for docs/CAPTURES.md's cross-rig proxy: the same motion on a rig the
classifier never saw (the names and the unit change; the motion does not).
  python3 proxy_rigs.py IN.bvh OUT_DIR   ->  OUT_DIR/<stem>_ue5.bvh, _mixamo.bvh
Names from tests/data/rigs/SOURCES.txt's conventions (UE5 mannequin,
Mixamo); the unit becomes centimetres (CMU units x 2.54 / 0.45)."""
import os
import re
import sys

UE5 = {"Hips": "pelvis", "LHipJoint": "hip_helper_l", "LeftUpLeg": "thigh_l", "LeftLeg": "calf_l",
       "LeftFoot": "foot_l", "LeftToeBase": "ball_l", "RHipJoint": "hip_helper_r",
       "RightUpLeg": "thigh_r", "RightLeg": "calf_r", "RightFoot": "foot_r",
       "RightToeBase": "ball_r", "LowerBack": "spine_01", "Spine": "spine_02",
       "Spine1": "spine_03", "Neck": "neck_01", "Neck1": "neck_02", "Head": "head",
       "LeftShoulder": "clavicle_l", "LeftArm": "upperarm_l", "LeftForeArm": "lowerarm_l",
       "LeftHand": "hand_l", "LeftFingerBase": "index_metacarpal_l", "LFingers": "index_01_l",
       "LeftHandIndex1": "index_01_l", "LThumb": "thumb_01_l", "RightShoulder": "clavicle_r",
       "RightArm": "upperarm_r", "RightForeArm": "lowerarm_r", "RightHand": "hand_r",
       "RightFingerBase": "index_metacarpal_r", "RFingers": "index_01_r",
       "RightHandIndex1": "index_01_r", "RThumb": "thumb_01_r"}
MIXAMO = {k: "mixamorig:" + v for k, v in {
    "Hips": "Hips", "LHipJoint": "LeftHipHelper", "LeftUpLeg": "LeftUpLeg", "LeftLeg": "LeftLeg",
    "LeftFoot": "LeftFoot", "LeftToeBase": "LeftToeBase", "RHipJoint": "RightHipHelper",
    "RightUpLeg": "RightUpLeg", "RightLeg": "RightLeg", "RightFoot": "RightFoot",
    "RightToeBase": "RightToeBase", "LowerBack": "Spine", "Spine": "Spine1", "Spine1": "Spine2",
    "Neck": "Neck", "Neck1": "Neck1", "Head": "Head", "LeftShoulder": "LeftShoulder",
    "LeftArm": "LeftArm", "LeftForeArm": "LeftForeArm", "LeftHand": "LeftHand",
    "LeftFingerBase": "LeftHandIndex1", "LFingers": "LeftHandIndex2",
    "LeftHandIndex1": "LeftHandIndex2", "LThumb": "LeftHandThumb1",
    "RightShoulder": "RightShoulder", "RightArm": "RightArm", "RightForeArm": "RightForeArm",
    "RightHand": "RightHand", "RightFingerBase": "RightHandIndex1", "RFingers": "RightHandIndex2",
    "RightHandIndex1": "RightHandIndex2", "RThumb": "RightHandThumb1"}.items()}
SCALE = 2.54 / 0.45  # CMU units -> cm


def convert(text, names):
    head, motion = text.split("MOTION", 1)
    pos_channels = []  # indices of position channels in a frame
    out = []
    index = 0
    for line in head.splitlines():
        m = re.match(r"(\s*)(ROOT|JOINT)\s+(\S+)\s*$", line)
        if m:
            line = f"{m.group(1)}{m.group(2)} {names.get(m.group(3), m.group(3))}"
        m = re.match(r"(\s*)OFFSET\s+(\S+)\s+(\S+)\s+(\S+)", line)
        if m:
            v = [float(x) * SCALE for x in m.groups()[1:]]
            line = f"{m.group(1)}OFFSET {v[0]:.6f} {v[1]:.6f} {v[2]:.6f}"
        m = re.match(r"\s*CHANNELS\s+(\d+)\s+(.*)", line)
        if m:
            for c in m.group(2).split():
                if c.lower().endswith("position"):
                    pos_channels.append(index)
                index += 1
        out.append(line)
    lines = motion.strip().splitlines()
    frames = [lines[0], lines[1]]
    for line in lines[2:]:
        v = line.split()
        if not v:
            continue
        for i in pos_channels:
            v[i] = f"{float(v[i]) * SCALE:.5f}"
        frames.append(" ".join(v))
    return "\n".join(out) + "\nMOTION\n" + "\n".join(frames) + "\n"


def main():
    src, out_dir = sys.argv[1], sys.argv[2]
    text = open(src, newline=None).read()
    stem = os.path.splitext(os.path.basename(src))[0]
    for tag, names in (("ue5", UE5), ("mixamo", MIXAMO)):
        with open(os.path.join(out_dir, f"{stem}_{tag}.bvh"), "w") as f:
            f.write(convert(text, names))


main()
