#!/usr/bin/env python3
"""Writes the hierarchy-only BVH rigs in this folder, one per naming
convention (SOURCES.txt says where each convention's names were read): one
humanoid's proportions under each convention's joint names, hierarchy and
helper bones, in the convention's usual up axis and unit. Every leaf gets an
End Site; MOTION holds one frame of zeros (the rest pose).
Run from this folder: python3 make_rigs.py"""

# Offsets in metres, Y up, facing +Z, the character's left on +X.
def m(o, s):
    return (o[0] * s, o[1], o[2])


def arm(d, s, clav, ua, fa, hand, extra=None):
    """d: depth of the clavicle; s: +1 left, -1 right; extra: part -> [names]."""
    extra = extra or {}
    out = []
    if clav:
        out.append((d, clav, m((0.03, 0.18, 0.0), s)))
        d += 1
    out.append((d, ua, m((0.15, 0.0, 0.0), s) if clav else m((0.18, 0.18, 0.0), s)))
    for x in extra.get("upperarm", []):
        out.append((d + 1, x, m((0.14, 0.0, 0.0), s)))
    out.append((d + 1, fa, m((0.28, 0.0, 0.0), s)))
    for x in extra.get("forearm", []):
        out.append((d + 2, x, m((0.13, 0.0, 0.0), s)))
    out.append((d + 2, hand, m((0.26, 0.0, 0.0), s)))
    for x in extra.get("hand", []):
        out.append((d + 3, x, m((0.09, 0.0, 0.02), s)))
    return out


def arm_halves(d, s, clav, ua, ua2, fa, fa2, hand, finger):
    return [(d, clav, m((0.03, 0.18, 0.0), s)), (d + 1, ua, m((0.15, 0.0, 0.0), s)),
            (d + 2, ua2, m((0.14, 0.0, 0.0), s)), (d + 3, fa, m((0.14, 0.0, 0.0), s)),
            (d + 4, fa2, m((0.13, 0.0, 0.0), s)), (d + 5, hand, m((0.13, 0.0, 0.0), s)),
            (d + 6, finger, m((0.09, 0.0, 0.02), s))]


def leg(d, s, thigh, shin, foot, toe, hip=None, extra=None):
    extra = extra or {}
    out = []
    if hip:
        out.append((d, hip, (0.0, 0.0, 0.0)))
        d += 1
    out.append((d, thigh, m((0.09, -0.05, 0.0), s)))
    for x in extra.get("thigh", []):
        out.append((d + 1, x, (0.0, -0.20, 0.0)))
    out.append((d + 1, shin, (0.0, -0.44, 0.0)))
    for x in extra.get("shin", []):
        out.append((d + 2, x, (0.0, -0.20, 0.0)))
    out.append((d + 2, foot, (0.0, -0.43, 0.0)))
    if toe:
        out.append((d + 3, toe, (0.0, -0.06, 0.13)))
    for x in extra.get("foot", []):
        out.append((d + 3, x, m((0.02, -0.06, 0.14), s)))
    return out


def leg_halves(d, s, thigh, thigh2, shin, shin2, foot, toe):
    return [(d, thigh, m((0.09, -0.05, 0.0), s)), (d + 1, thigh2, (0.0, -0.22, 0.0)),
            (d + 2, shin, (0.0, -0.22, 0.0)), (d + 3, shin2, (0.0, -0.215, 0.0)),
            (d + 4, foot, (0.0, -0.215, 0.0)), (d + 5, toe, (0.0, -0.06, 0.13))]


def spine(d, names, total=0.51):
    return [(d + i, n, (0.0, total / len(names), 0.0)) for i, n in enumerate(names)]


def neck_head(d, names, head, extra=()):
    out = [(d + i, n, (0.0, 0.20 if i == 0 else 0.05, 0.0)) for i, n in enumerate(names)]
    out.append((d + len(names), head, (0.0, 0.10, 0.01)))
    for x in extra:
        out.append((d + len(names) + 1, x, (0.03, 0.08, 0.08)))
    return out


def write(path, rows, z_up=False, scale=1.0):
    lines = ["HIERARCHY"]
    channels = 0
    stack = []  # depths of open joints

    def off(o):
        x, y, z = o
        if z_up:  # Y up -> Z up: +Y becomes +Z, +Z (forward) becomes -Y
            x, y, z = x, -z, y
        return "OFFSET %.6f %.6f %.6f" % (x * scale, y * scale, z * scale)

    def close_to(depth):
        while stack and stack[-1] >= depth:
            dd = stack.pop()
            pad = "\t" * dd
            lines.append(pad + "}")

    for i, (d, name, o) in enumerate(rows):
        close_to(d)
        pad = "\t" * d
        lines.append(pad + ("ROOT " if i == 0 else "JOINT ") + name)
        lines.append(pad + "{")
        lines.append(pad + "\t" + off(o))
        if i == 0:
            lines.append(pad + "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation")
            channels += 6
        else:
            lines.append(pad + "\tCHANNELS 3 Zrotation Xrotation Yrotation")
            channels += 3
        leaf = i + 1 == len(rows) or rows[i + 1][0] <= d
        if leaf:
            lines.append(pad + "\tEnd Site")
            lines.append(pad + "\t{")
            lines.append(pad + "\t\t" + off((0.0, 0.03, 0.0)))
            lines.append(pad + "\t}")
        stack.append(d)
    close_to(0)
    lines += ["MOTION", "Frames: 1", "Frame Time: 0.033333", " ".join(["0"] * channels)]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def mixamo():
    p = "mixamorig:"
    r = [(0, p + "Hips", (0, 1.0, 0))]
    r += spine(1, [p + "Spine", p + "Spine1", p + "Spine2"])
    r += neck_head(4, [p + "Neck"], p + "Head", [p + "LeftEye", p + "RightEye"])
    for side, s in (("Left", 1), ("Right", -1)):
        r += arm(4, s, p + side + "Shoulder", p + side + "Arm", p + side + "ForeArm", p + side + "Hand",
                 {"hand": [p + side + "HandIndex1", p + side + "HandThumb1"]})
    for side, s in (("Left", 1), ("Right", -1)):
        r += leg(1, s, p + side + "UpLeg", p + side + "Leg", p + side + "Foot", p + side + "ToeBase")
    return r


def unreal(ue5):
    r = [(0, "root", (0, 0, 0)), (1, "pelvis", (0, 1.0, 0))]
    sp = ["spine_0%d" % i for i in range(1, 6 if ue5 else 4)]
    r += spine(2, sp)
    d = 2 + len(sp)
    r += neck_head(d, ["neck_01", "neck_02"] if ue5 else ["neck_01"], "head")
    for c, s in (("l", 1), ("r", -1)):
        r += arm(d, s, "clavicle_" + c, "upperarm_" + c, "lowerarm_" + c, "hand_" + c,
                 {"upperarm": ["upperarm_twist_01_" + c] + (["upperarm_twist_02_" + c] if ue5 else []),
                  "forearm": ["lowerarm_twist_01_" + c],
                  "hand": ["index_01_" + c, "thumb_01_" + c]})
    for c, s in (("l", 1), ("r", -1)):
        r += leg(2, s, "thigh_" + c, "calf_" + c, "foot_" + c, "ball_" + c,
                 extra={"thigh": ["thigh_twist_01_" + c], "shin": ["calf_twist_01_" + c]})
    r += [(1, "ik_foot_root", (0, 0, 0)), (2, "ik_foot_l", (0.1, 0.1, 0)), (2, "ik_foot_r", (-0.1, 0.1, 0)),
          (1, "ik_hand_root", (0, 0, 0)), (2, "ik_hand_gun", (0.5, 1.2, 0)), (3, "ik_hand_l", (0.1, 0, 0)),
          (3, "ik_hand_r", (-0.1, 0, 0))]
    return r


def unity():
    # Unity humanoid bone names in the suffix style the issue quotes, under a
    # "Reference" root (MotionBuilder / HumanIK exports).
    r = [(0, "Reference", (0, 0, 0)), (1, "Hips", (0, 1.0, 0))]
    r += spine(2, ["Spine", "Chest", "UpperChest"])
    r += neck_head(5, ["Neck"], "Head", ["Eye_L", "Eye_R", "Jaw"])
    for c, s in (("L", 1), ("R", -1)):
        r += arm(5, s, "Shoulder_" + c, "UpperArm_" + c, "LowerArm_" + c, "Hand_" + c,
                 {"hand": ["Index_Proximal_" + c]})
    for c, s in (("L", 1), ("R", -1)):
        r += leg(2, s, "UpperLeg_" + c, "LowerLeg_" + c, "Foot_" + c, "Toes_" + c)
    return r


def reallusion():
    r = [(0, "RL_BoneRoot", (0, 0, 0)), (1, "CC_Base_BoneRoot", (0, 0, 0)), (2, "CC_Base_Hip", (0, 1.0, 0)),
         (3, "CC_Base_Pelvis", (0, -0.02, 0))]
    for c, s in (("L", 1), ("R", -1)):
        b = "CC_Base_" + c + "_"
        r += leg(4, s, b + "Thigh", b + "Calf", b + "Foot", b + "ToeBase",
                 extra={"thigh": [b + "ThighTwist01"], "shin": [b + "CalfTwist01", b + "KneeShareBone"],
                        "foot": [b + "BigToe1"]})
    r += spine(3, ["CC_Base_Waist", "CC_Base_Spine01", "CC_Base_Spine02"])
    r += neck_head(6, ["CC_Base_NeckTwist01", "CC_Base_NeckTwist02"], "CC_Base_Head",
                   ["CC_Base_FacialBone", "CC_Base_L_Eye", "CC_Base_R_Eye"])
    for c, s in (("L", 1), ("R", -1)):
        b = "CC_Base_" + c + "_"
        r += arm(6, s, b + "Clavicle", b + "Upperarm", b + "Forearm", b + "Hand",
                 {"upperarm": [b + "UpperarmTwist01"], "forearm": [b + "ForearmTwist01", b + "ElbowShareBone"],
                  "hand": [b + "Index1", b + "Thumb1"]})
    return r


def rokoko():
    r = [(0, "Hips", (0, 1.0, 0))]
    r += spine(1, ["Spine1", "Spine2", "Spine3", "Spine4"])
    r += neck_head(5, ["Neck"], "Head")
    for c, s in (("Left", 1), ("Right", -1)):
        r += arm(5, s, c + "Shoulder", c + "Arm", c + "ForeArm", c + "Hand")
    for c, s in (("Left", 1), ("Right", -1)):
        r += leg(1, s, c + "Thigh", c + "Shin", c + "Foot", c + "Toe")
    return r


def biped():
    r = [(0, "Bip01", (0, 1.0, 0)), (1, "Bip01 Pelvis", (0, 0, 0))]
    for c, s in (("L", 1), ("R", -1)):
        r += leg(2, s, "Bip01 %s Thigh" % c, "Bip01 %s Calf" % c, "Bip01 %s Foot" % c, "Bip01 %s Toe0" % c)
    r += spine(2, ["Bip01 Spine", "Bip01 Spine1", "Bip01 Spine2"])
    r += [(5, "Bip01 Neck", (0, 0.18, 0)), (6, "Bip01 Head", (0, 0.12, 0.01)),
          (7, "Bip01 HeadNub", (0, 0.16, 0)), (7, "Bip01 Ponytail1", (0, 0.05, -0.1)),
          (8, "Bip01 Ponytail11", (0, -0.1, -0.03))]
    # Biped hangs the clavicles from the neck.
    for c, s in (("L", 1), ("R", -1)):
        r += [(6, "Bip01 %s Clavicle" % c, m((0.03, 0.0, 0.0), s)),
              (7, "Bip01 %s UpperArm" % c, m((0.15, 0.0, 0.0), s)),
              (8, "Bip01 %s Forearm" % c, m((0.28, 0.0, 0.0), s)),
              (9, "Bip01 %s Hand" % c, m((0.26, 0.0, 0.0), s)),
              (10, "Bip01 %s Finger0" % c, m((0.09, 0.0, 0.02), s))]
    return r


def rigify():
    r = [(0, "DEF-spine", (0, 1.0, 0))]
    for c, s in (("L", 1), ("R", -1)):
        r += [(1, "DEF-pelvis." + c, m((0.05, 0.02, 0.02), s))]
        r += leg_halves(1, s, "DEF-thigh." + c, "DEF-thigh.%s.001" % c, "DEF-shin." + c,
                        "DEF-shin.%s.001" % c, "DEF-foot." + c, "DEF-toe." + c)
    r += spine(1, ["DEF-spine.001", "DEF-spine.002", "DEF-spine.003"])
    r += neck_head(4, ["DEF-spine.004", "DEF-spine.005"], "DEF-spine.006")
    for c, s in (("L", 1), ("R", -1)):
        r += [(4, "DEF-breast." + c, m((0.1, 0.05, 0.1), s))]
        r += arm_halves(4, s, "DEF-shoulder." + c, "DEF-upper_arm." + c, "DEF-upper_arm.%s.001" % c,
                        "DEF-forearm." + c, "DEF-forearm.%s.001" % c, "DEF-hand." + c, "DEF-f_index.01." + c)
    return r


def makehuman():
    r = [(0, "root", (0, 1.0, 0))]
    for c, s in (("L", 1), ("R", -1)):
        r += [(1, "pelvis." + c, (0, 0, 0)), (2, "upperleg01." + c, m((0.09, -0.05, 0), s)),
              (3, "upperleg02." + c, (0, -0.22, 0)), (4, "lowerleg01." + c, (0, -0.22, 0)),
              (5, "lowerleg02." + c, (0, -0.215, 0)), (6, "foot." + c, (0, -0.215, 0)),
              (7, "toe1-1." + c, m((0.02, -0.06, 0.13), s)), (8, "toe1-2." + c, (0, 0, 0.03))]
    r += spine(1, ["spine05", "spine04", "spine03", "spine02", "spine01"])
    r += neck_head(6, ["neck01", "neck02", "neck03"], "head")
    for c, s in (("L", 1), ("R", -1)):
        r += [(6, "clavicle." + c, m((0.03, 0.18, 0), s)), (7, "shoulder01." + c, m((0.05, 0, 0), s)),
              (8, "upperarm01." + c, m((0.10, 0, 0), s)), (9, "upperarm02." + c, m((0.14, 0, 0), s)),
              (10, "lowerarm01." + c, m((0.14, 0, 0), s)), (11, "lowerarm02." + c, m((0.13, 0, 0), s)),
              (12, "wrist." + c, m((0.13, 0, 0), s)), (13, "finger1-1." + c, m((0.09, 0, 0.02), s))]
    return r


def vrm():
    r = [(0, "Root", (0, 0, 0)), (1, "J_Bip_C_Hips", (0, 1.0, 0))]
    r += spine(2, ["J_Bip_C_Spine", "J_Bip_C_Chest", "J_Bip_C_UpperChest"])
    r += neck_head(5, ["J_Bip_C_Neck"], "J_Bip_C_Head", ["J_Adj_L_FaceEye", "J_Adj_R_FaceEye"])
    for c, s in (("L", 1), ("R", -1)):
        r += arm(5, s, "J_Bip_%s_Shoulder" % c, "J_Bip_%s_UpperArm" % c, "J_Bip_%s_LowerArm" % c,
                 "J_Bip_%s_Hand" % c, {"hand": ["J_Bip_%s_Index1" % c]})
    for c, s in (("L", 1), ("R", -1)):
        r += leg(2, s, "J_Bip_%s_UpperLeg" % c, "J_Bip_%s_LowerLeg" % c, "J_Bip_%s_Foot" % c,
                 "J_Bip_%s_ToeBase" % c)
    return r


def unusual():
    # Names that say nothing: only the hierarchy and the rest pose can map it.
    names = iter("Bone.%03d" % i for i in range(100))
    r = [(0, "joint_Root", (0, 0, 0)), (1, next(names), (0, 1.0, 0))]
    r += spine(2, [next(names), next(names)])
    r += neck_head(4, [next(names)], next(names))
    for s in (1, -1):
        r += arm(4, s, next(names), next(names), next(names), next(names))
    for s in (1, -1):
        r += leg(2, s, next(names), next(names), next(names), next(names))
    return r


if __name__ == "__main__":
    write("mixamo.bvh", mixamo(), scale=100.0)                      # Y up, cm
    write("unreal_ue4.bvh", unreal(False), z_up=True, scale=100.0)  # Z up, cm
    write("unreal_ue5.bvh", unreal(True), z_up=True, scale=100.0)
    write("unity_humanoid.bvh", unity())                            # Y up, m
    write("reallusion_cc.bvh", reallusion(), scale=100.0)           # Y up, cm
    write("rokoko.bvh", rokoko(), scale=100.0)                      # Y up, cm
    write("max_biped.bvh", biped(), z_up=True, scale=1 / 0.0254)    # Z up, inches
    write("blender_rigify.bvh", rigify(), z_up=True)                # Z up, m
    write("makehuman_mpfb.bvh", makehuman(), z_up=True)             # Z up, m
    write("vrm.bvh", vrm())                                         # Y up, m
    write("unusual_names.bvh", unusual())                           # Y up, m
