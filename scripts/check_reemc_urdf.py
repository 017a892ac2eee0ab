#!/usr/bin/env python3
"""Check duet's REEM-C model robot/models/reemc.urdf against the published REEM-C
numbers (docs/model.md lists them and their source; "facts section N" is its §N).

Standard library only. Zero-pose forward kinematics with base_link at the origin, URDF
convention R = Rz(yaw) Ry(pitch) Rx(roll) for <origin rpy>. Prints the numbers and asserts:
  * well-formed tree rooted at base_link (no loops, all links reachable), no NaN/inf,
    primitives only, collision only on the two soles (name="sole_contact");
  * 30 revolute joints, axis z, limits / effort / velocity / dynamics as in facts section 2;
  * masses and COMs as in facts section 3, valid inertias everywhere (positive, triangle
    inequality, diagonal >= 1e-9);
  * total mass 76.0 kg (68.62625 kg without torso_payload_link);
  * joint world positions / axes (facts section 1) within 1e-4 m / 1e-3;
  * sole, wrist F/T, F/T tool, tool, grasp, sensor frame world positions (facts section 5);
  * whole-body COM without payload within 5 mm of (-0.0021, -0.0009, -0.0218).

Usage: python3 scripts/check_reemc_urdf.py [path/to/reemc.urdf]
Exit status 0 when every check passes.
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_URDF = os.path.join(HERE, "..", "robot", "models", "reemc.urdf")

PAYLOAD = "torso_payload_link"
TOTAL_PAPER = 76.0
TOTAL_URDF = 68.62625

# facts section 1: joint -> (world position, world axis) at the zero pose
JOINTS_WORLD = {
    "leg_right_1_joint": ((0, -0.075, -0.14353), (0, 0, 1)),
    "leg_right_2_joint": ((0, -0.075, -0.14353), (1, 0, 0)),
    "leg_right_3_joint": ((0, -0.075, -0.14353), (0, 1, 0)),
    "leg_right_4_joint": ((0, -0.075, -0.44353), (0, 1, 0)),
    "leg_right_5_joint": ((0, -0.075, -0.74353), (0, 1, 0)),
    "leg_right_6_joint": ((0, -0.075, -0.74353), (1, 0, 0)),
    "leg_left_1_joint": ((0, 0.075, -0.14353), (0, 0, 1)),
    "leg_left_2_joint": ((0, 0.075, -0.14353), (1, 0, 0)),
    "leg_left_3_joint": ((0, 0.075, -0.14353), (0, 1, 0)),
    "leg_left_4_joint": ((0, 0.075, -0.44353), (0, 1, 0)),
    "leg_left_5_joint": ((0, 0.075, -0.74353), (0, 1, 0)),
    "leg_left_6_joint": ((0, 0.075, -0.74353), (1, 0, 0)),
    "torso_1_joint": ((0, 0, 0.14353), (0, 0, 1)),
    "torso_2_joint": ((0, 0, 0.14353), (0, 1, 0)),
    "head_1_joint": ((0, 0, 0.56669), (0, 0, 1)),
    "head_2_joint": ((0.0445, 0, 0.56669), (0, 1, 0)),
    "arm_right_1_joint": ((0, 0, 0.4618), (0, -0.966, -0.259)),
    "arm_right_2_joint": ((0, -0.21008, 0.40551), (-1, 0, 0)),
    "arm_right_3_joint": ((0, -0.23008, 0.26351), (0, 0, -1)),
    "arm_right_4_joint": ((0.02, -0.23008, 0.17551), (0, -1, 0)),
    "arm_right_5_joint": ((0, -0.23008, 0.08751), (0, 0, -1)),
    "arm_right_6_joint": ((0, -0.23008, -0.06249), (-1, 0, 0)),
    "arm_right_7_joint": ((0, -0.23008, -0.06249), (0, 0, -1)),
    "arm_left_1_joint": ((0, 0, 0.4618), (0, -0.966, 0.259)),
    "arm_left_2_joint": ((0, 0.21008, 0.40551), (1, 0, 0)),
    "arm_left_3_joint": ((0, 0.23008, 0.26351), (0, 0, 1)),
    "arm_left_4_joint": ((0.02, 0.23008, 0.17551), (0, -1, 0)),
    "arm_left_5_joint": ((0, 0.23008, 0.08751), (0, 0, 1)),
    "arm_left_6_joint": ((0, 0.23008, -0.06249), (1, 0, 0)),
    "arm_left_7_joint": ((0, 0.23008, -0.06249), (0, 0, 1)),
}
# (the facts print the arm_1 axis rounded to 3 decimals: cos 15 deg = 0.96593, sin 15 deg = 0.25882)

# facts section 2: joint -> (lower rad, upper rad, velocity, effort, damping, friction)
LIMITS = {}
for _side, _lim in (("right", ((-0.523599, 0.785398), (-0.523599, 0.261799), (-0.261799, 0.523599))),
                    ("left", ((-0.785398, 0.523599), (-0.261799, 0.523599), (-0.523599, 0.261799)))):
    LIMITS["leg_%s_1_joint" % _side] = _lim[0] + (2.35, 42.7, 1, 1)
    LIMITS["leg_%s_2_joint" % _side] = _lim[1] + (2.27, 64, 1, 1)
    LIMITS["leg_%s_3_joint" % _side] = (-1.745329, 0.785398, 3.64, 55.7, 1, 1)
    LIMITS["leg_%s_4_joint" % _side] = (0, 2.617994, 3.225, 138.3, 0.1, 0)
    LIMITS["leg_%s_5_joint" % _side] = (-1.308997, 0.785398, 2.44, 80.9, 1, 1)
    LIMITS["leg_%s_6_joint" % _side] = _lim[2] + (2.27, 64, 1, 1)
    LIMITS["arm_%s_1_joint" % _side] = (-0.785398, 3.141593, 2.7, 44.64, 1, 1)
    LIMITS["arm_%s_2_joint" % _side] = (-0.261799, 2.094395, 3.66, 22.32, 1, 1)
    LIMITS["arm_%s_3_joint" % _side] = (-2.356194, 2.748894, 4.58, 17.86, 1, 1)
    LIMITS["arm_%s_4_joint" % _side] = (0, 2.268928, 4.58, 17.86, 1, 1)
    LIMITS["arm_%s_5_joint" % _side] = (-2.094395, 2.094395, 1.95, 3, 1, 1)
    LIMITS["arm_%s_6_joint" % _side] = (-1.413717, 1.413717, 1.76, 6.6, 1, 1)
    LIMITS["arm_%s_7_joint" % _side] = (-2.094395, 2.094395, 1.76, 6.6, 1, 1)
LIMITS["torso_1_joint"] = (-1.308997, 1.308997, 5.4, 78, 1, 1)
LIMITS["torso_2_joint"] = (-0.261799, 0.785398, 5.4, 78, 1, 1)
LIMITS["head_1_joint"] = (-1.308997, 1.308997, 3, 3.4, 0.5, 1)
LIMITS["head_2_joint"] = (-0.261799, 0.785398, 3, 3.26, 0.5, 1)

# facts section 3: link -> (mass, COM in link frame, COM world at zero pose (4 decimals))
LINKS = {
    "base_link": (12.3221, (-0.01209, -0.00442, 0.02145), (-0.0121, -0.0044, 0.0215)),
    "leg_right_1_link": (1.02901, (-0.02571, 0, 0.02557), (-0.0257, -0.075, -0.118)),
    "leg_right_2_link": (0.69621, (0.00057, -0.00881, -0.01125), (-0.0112, -0.0838, -0.1441)),
    "leg_right_3_link": (3.97852, (0.14784, -0.01646, -0.01793), (0.0165, -0.0929, -0.2914)),
    "leg_right_4_link": (2.86055, (0.14618, -0.0022, -0.02189), (0.0022, -0.0969, -0.5897)),
    "leg_right_5_link": (0.68213, (-0.00028, 0.01119, -0.00859), (-0.0112, -0.0836, -0.7433)),
    "leg_right_6_link": (2.00843, (0.06111, -0.00336, -0.00497), (-0.005, -0.0784, -0.8046)),
    "leg_left_1_link": (1.02901, (-0.02571, 0, 0.02557), (-0.0257, 0.075, -0.118)),
    "leg_left_2_link": (0.69621, (0.00057, 0.00881, -0.01125), (-0.0112, 0.0838, -0.1441)),
    "leg_left_3_link": (3.97852, (0.14784, -0.01646, 0.01793), (0.0165, 0.0929, -0.2914)),
    "leg_left_4_link": (2.86055, (0.14618, -0.0022, 0.02189), (0.0022, 0.0969, -0.5897)),
    "leg_left_5_link": (0.68213, (-0.00028, 0.01119, 0.00859), (-0.0112, 0.0836, -0.7433)),
    "leg_left_6_link": (2.00843, (0.06111, 0.00336, -0.00497), (-0.005, 0.0784, -0.8046)),
    "torso_1_link": (1.58341, (-0.00011, -0.00002, -0.00669), (-0.0001, 0, 0.1368)),
    "torso_2_link": (11.18103, (-0.01816, -0.17956, -0.00103), (-0.0182, -0.001, 0.3231)),
    "head_1_link": (1.11967, (0.01819, 0.00248, -0.00517), (0.0182, 0.0025, 0.5615)),
    "head_2_link": (1.63134, (0.01183, -0.08098, 0.00104), (0.0563, 0.001, 0.6477)),
    "arm_right_1_link": (1.53614, (0.00701, -0.00011, 0.18627), (0.007, -0.1799, 0.4135)),
    "arm_right_2_link": (1.60393, (0.01435, -0.06294, 0.01039), (-0.0104, -0.2244, 0.3426)),
    "arm_right_3_link": (1.64293, (0.00606, -0.0113, 0.05748), (0.0113, -0.2361, 0.206)),
    "arm_right_4_link": (1.20222, (-0.04129, 0.0118, -0.01387), (0.0082, -0.2162, 0.1342)),
    "arm_right_5_link": (1.21524, (-0.00044, 0.00012, 0.07445), (-0.0001, -0.2296, 0.0131)),
    "arm_right_6_link": (0.41597, (-0.00005, -0.00252, 0.00007), (-0.0001, -0.23, -0.065)),
    "arm_right_7_link": (0.06697, (-0.00004, 0, -0.02887), (0, -0.23, -0.0336)),
    "arm_left_1_link": (1.53614, (0.00701, -0.00011, -0.18627), (0.007, 0.1799, 0.4135)),
    "arm_left_2_link": (1.60393, (0.01435, -0.06294, -0.01039), (-0.0104, 0.2244, 0.3426)),
    "arm_left_3_link": (1.64293, (0.00606, -0.0113, -0.05748), (0.0113, 0.2361, 0.206)),
    "arm_left_4_link": (1.20222, (-0.04129, 0.0118, 0.01387), (0.0082, 0.2162, 0.1342)),
    "arm_left_5_link": (1.21524, (-0.00044, 0.00012, -0.07445), (-0.0001, 0.2296, 0.0131)),
    "arm_left_6_link": (0.41597, (-0.00005, -0.00252, -0.00007), (-0.0001, 0.23, -0.065)),
    "arm_left_7_link": (0.06697, (-0.00004, 0, 0.02887), (0, 0.23, -0.0336)),
}

# facts section 5 (and the small-links table): frame -> world position at the zero pose
FRAMES_WORLD = {
    "right_sole_link": (0, -0.075, -0.86053),
    "left_sole_link": (0, 0.075, -0.86053),
    "arm_right_tool_link": (0, -0.23008, -0.10849),
    "arm_left_tool_link": (0, 0.23008, -0.10849),
    "wrist_right_ft_link": (0, -0.23008, -0.11634),
    "wrist_left_ft_link": (0, 0.23008, -0.11634),
    "wrist_right_ft_tool_link": (0, -0.23008, -0.12907),
    "wrist_left_ft_tool_link": (0, 0.23008, -0.12907),
    "hand_right_palm_link": (0, -0.23008, -0.12907),
    "hand_left_palm_link": (0, 0.23008, -0.12907),
    "hand_right_grasping_frame": (0, -0.21008, -0.25907),
    "hand_left_grasping_frame": (0, 0.21008, -0.25907),
    "imu_link": (0, 0, 0),
    "right_laser_link": (0.085, -0.085, -0.78753),
    "left_laser_link": (0.085, 0.085, -0.78753),
    "stereo_link": (0.12653, 0.0365, 0.66019),
    "back_camera_link": (-0.128, 0, 0.46053),
}

COM_FACTS = (-0.0021, -0.0009, -0.0218)
COM_ABOVE_SOLE_FACTS = 0.8387
SOLE_BOX = {"right_sole_link": ((0.025, -0.010, 0.015), (0.210, 0.14, 0.03)),
            "left_sole_link": ((0.025, 0.010, 0.015), (0.210, 0.14, 0.03))}
# strings that must not appear in the model (licence text of the original description); assembled
# from pieces so that this script does not contain them either
FORBIDDEN = ("by-" + "nc-" + "nd", "pal robotics, s.l. " + "all rights " + "reserved")

FAILURES = []


def check(cond, msg):
    if not cond:
        FAILURES.append(msg)
        print("  FAIL: " + msg)
    return cond


# ---------------------------------------------------------------- math helpers
def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rpy_to_matrix(roll, pitch, yaw):
    """URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    return matmul(rz, matmul(ry, rx))


def dist(a, b):
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3)))


def sym_eigenvalues(m):
    """Eigenvalues of a symmetric 3x3 matrix (cyclic Jacobi rotations)."""
    a = [row[:] for row in m]
    for _ in range(100):
        off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
        if off < 1e-40:
            break
        for p, q in ((0, 1), (0, 2), (1, 2)):
            if abs(a[p][q]) < 1e-300:
                continue
            theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
            t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1))
            c = 1 / math.sqrt(t * t + 1)
            s = t * c
            j = [[1.0 if i == k else 0.0 for k in range(3)] for i in range(3)]
            j[p][p] = c
            j[q][q] = c
            j[p][q] = s
            j[q][p] = -s
            a = matmul(transpose(j), matmul(a, j))
    return sorted(a[i][i] for i in range(3))


def fmt(v, n=5):
    return "(" + ", ".join("%.*f" % (n, x) for x in v) + ")"


def floats(s, n, what):
    vals = [float(x) for x in s.split()]
    check(len(vals) == n, "%s: expected %d numbers, got %r" % (what, n, s))
    for x in vals:
        check(math.isfinite(x), "%s: non-finite number in %r" % (what, s))
    return vals


def origin_of(elem, what):
    o = elem.find("origin")
    if o is None:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    return (floats(o.get("xyz", "0 0 0"), 3, what + " origin xyz"),
            floats(o.get("rpy", "0 0 0"), 3, what + " origin rpy"))


# ---------------------------------------------------------------- main
def main():
    path = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_URDF
    path = os.path.normpath(path)
    text = open(path, encoding="utf-8").read()
    print("URDF: %s (%d bytes, %d lines)" % (path, len(text.encode("utf-8")), text.count("\n")))
    root = ET.fromstring(text)  # raises on malformed XML

    print("\n[file]")
    check(root.tag == "robot" and root.get("name") == "reemc", "root must be <robot name=\"reemc\">")
    low = text.lower()
    for s in FORBIDDEN:
        check(s not in low, "forbidden string present: %r" % s)
    check("nan" not in [t.lower() for t in text.replace('"', " ").split()], "a NaN token is present")
    check(root.find(".//mesh") is None, "mesh geometry present (primitives only)")
    for g in root.iter("geometry"):
        for shape in g:
            check(shape.tag in ("box", "cylinder", "sphere"), "non-primitive geometry <%s>" % shape.tag)

    # ---- tree
    links = {l.get("name"): l for l in root.findall("link")}
    joints = root.findall("joint")
    check(len(links) == len(root.findall("link")), "duplicate link names")
    jnames = [j.get("name") for j in joints]
    check(len(set(jnames)) == len(jnames), "duplicate joint names")
    parent_of = {}
    children = {}
    for j in joints:
        p, c = j.find("parent").get("link"), j.find("child").get("link")
        check(p in links, "joint %s: unknown parent %s" % (j.get("name"), p))
        check(c in links, "joint %s: unknown child %s" % (j.get("name"), c))
        check(c not in parent_of, "link %s has two parent joints" % c)
        parent_of[c] = j
        children.setdefault(p, []).append(j)
    roots = [n for n in links if n not in parent_of]
    check(roots == ["base_link"], "the tree root must be base_link only, got %s" % roots)
    check(len(joints) == len(links) - 1, "joints must be links - 1 (tree)")

    # ---- forward kinematics at the zero pose (breadth first from base_link)
    pose = {"base_link": ([0.0, 0.0, 0.0], [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])}
    joint_world = {}
    queue = ["base_link"]
    while queue:
        p = queue.pop(0)
        for j in children.get(p, []):
            c = j.find("child").get("link")
            check(c not in pose, "loop at %s" % c)
            xyz, rpy = origin_of(j, "joint " + j.get("name"))
            pp, pr = pose[p]
            r = matmul(pr, rpy_to_matrix(*rpy))
            d = matvec(pr, xyz)
            pos = [pp[i] + d[i] for i in range(3)]
            pose[c] = (pos, r)
            axis = [0.0, 0.0, 1.0]
            if j.find("axis") is not None:
                axis = floats(j.find("axis").get("xyz"), 3, "joint %s axis" % j.get("name"))
            joint_world[j.get("name")] = (pos, matvec(r, axis))
            queue.append(c)
    check(set(pose) == set(links), "unreachable links: %s" % sorted(set(links) - set(pose)))
    print("  %d links, %d joints, tree rooted at base_link, all reachable" % (len(links), len(joints)))

    # ---- collisions: only the two sole boxes
    print("\n[collision]")
    for name, link in links.items():
        cols = link.findall("collision")
        if name in SOLE_BOX:
            check(len(cols) == 1, "%s needs exactly one collision" % name)
            if cols:
                c = cols[0]
                check(c.get("name") == "sole_contact", "%s collision must be named sole_contact" % name)
                xyz, rpy = origin_of(c, name + " collision")
                size = floats(c.find("geometry/box").get("size"), 3, name + " box size")
                exp_xyz, exp_size = SOLE_BOX[name]
                check(dist(xyz, exp_xyz) < 1e-12 and dist(rpy, (0, 0, 0)) < 1e-12,
                      "%s collision origin %s != %s" % (name, xyz, exp_xyz))
                check(dist(size, exp_size) < 1e-12, "%s collision size %s" % (name, size))
                bottom = xyz[2] - size[2] / 2
                check(abs(bottom) < 1e-12, "%s box bottom must lie in the sole plane" % name)
                print("  %-16s box %s at %s, bottom face z = %.4f" % (name, fmt(size, 3), fmt(xyz, 3), bottom))
        else:
            check(not cols, "unexpected collision on %s" % name)
        check(len(link.findall("visual")) > 0 or name not in LINKS, "moving link %s has no visual" % name)

    # ---- joints
    print("\n[joints]")
    rev = [j for j in joints if j.get("type") == "revolute"]
    others = [j for j in joints if j.get("type") not in ("revolute", "fixed")]
    print("  revolute joints: %d, fixed joints: %d" % (len(rev), len(joints) - len(rev)))
    check(len(rev) == 30, "expected 30 revolute joints, got %d" % len(rev))
    check(not others, "unexpected joint types: %s" % [j.get("type") for j in others])
    check(set(j.get("name") for j in rev) == set(JOINTS_WORLD), "revolute joint names differ from facts section 1")
    worst_p, worst_a = 0.0, 0.0
    for j in rev:
        name = j.get("name")
        axis = floats(j.find("axis").get("xyz"), 3, name + " axis")
        check(axis == [0.0, 0.0, 1.0], "%s axis must be local z" % name)
        lim = j.find("limit")
        dyn = j.find("dynamics")
        check(lim is not None and dyn is not None, "%s needs <limit> and <dynamics>" % name)
        if lim is not None and dyn is not None and name in LIMITS:
            lo, up, vel, eff, damp, fric = LIMITS[name]
            got = [float(lim.get(k)) for k in ("lower", "upper", "velocity", "effort")]
            got += [float(dyn.get(k)) for k in ("damping", "friction")]
            for g, e, what, tol in zip(got, (lo, up, vel, eff, damp, fric),
                                       ("lower", "upper", "velocity", "effort", "damping", "friction"),
                                       (1e-6, 1e-6, 1e-12, 1e-12, 1e-12, 1e-12)):
                check(abs(g - e) <= tol, "%s %s = %r, facts %r" % (name, what, g, e))
        if name in JOINTS_WORLD:
            pos, ax = joint_world[name]
            epos, eax = JOINTS_WORLD[name]
            dp, da = dist(pos, epos), dist(ax, eax)
            worst_p, worst_a = max(worst_p, dp), max(worst_a, da)
            check(dp < 1e-4, "%s world position %s, facts %s" % (name, fmt(pos), fmt(epos)))
            check(da < 1e-3, "%s world axis %s, facts %s" % (name, fmt(ax, 4), fmt(eax, 3)))
            print("  %-18s pos %s  axis %s" % (name, fmt(pos), fmt([0.0 if abs(x) < 5e-9 else x for x in ax], 4)))
    print("  worst deviation from facts section 1: position %.2e m, axis %.2e" % (worst_p, worst_a))

    # ---- inertials
    print("\n[inertials]")
    mass, com_local, inertia = {}, {}, {}
    for name, link in links.items():
        inert = link.find("inertial")
        if inert is None:
            continue
        m = float(inert.find("mass").get("value"))
        check(math.isfinite(m) and m >= 0, "%s mass %r" % (name, m))
        xyz, rpy = origin_of(inert, name + " inertial")
        check(rpy == [0.0, 0.0, 0.0], "%s inertial rpy must be 0" % name)
        it = inert.find("inertia")
        vals = [float(it.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")]
        for v in vals:
            check(math.isfinite(v), "%s inertia not finite" % name)
        ixx, ixy, ixz, iyy, iyz, izz = vals
        mat = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
        if m > 0:
            check(min(ixx, iyy, izz) >= 1e-9, "%s inertia diagonal below 1e-9" % name)
            ev = sym_eigenvalues(mat)
            check(ev[0] > 0, "%s inertia not positive definite: %s" % (name, ev))
            check(ev[0] + ev[1] >= ev[2] * (1 - 1e-9), "%s principal moments violate the triangle inequality %s" % (name, ev))
        mass[name], com_local[name], inertia[name] = m, xyz, mat
    for name, (m, com, com_w) in LINKS.items():
        check(name in mass and abs(mass[name] - m) < 1e-12, "%s mass %r, facts %r" % (name, mass.get(name), m))
        check(name in com_local and dist(com_local[name], com) < 1e-12, "%s COM differs from facts" % name)
        if name in mass:
            p, r = pose[name]
            cw = [p[i] + matvec(r, com_local[name])[i] for i in range(3)]
            check(dist(cw, com_w) < 1.5e-4, "%s world COM %s, facts %s" % (name, fmt(cw, 4), fmt(com_w, 4)))
    massless = sorted(n for n in links if n not in mass or mass[n] == 0)
    print("  %d links with mass, all inertias valid; massless leaf frames: %s" % (len(mass) - len(massless), massless))

    # ---- totals and COM
    def whole_body(names):
        mt = sum(mass[n] for n in names)
        c = [0.0, 0.0, 0.0]
        for n in names:
            p, r = pose[n]
            cw = matvec(r, com_local[n])
            for i in range(3):
                c[i] += mass[n] * (p[i] + cw[i])
        return mt, [x / mt for x in c]

    print("\n[mass]")
    all_m = list(mass)
    urdf_m = [n for n in all_m if n != PAYLOAD]
    total, com_paper = whole_body(all_m)
    total_urdf, com_urdf = whole_body(urdf_m)
    print("  total (paper, with %s): %.6f kg" % (PAYLOAD, total))
    print("  total without %s (urdf): %.6f kg" % (PAYLOAD, total_urdf))
    print("  %s: %.6f kg" % (PAYLOAD, mass.get(PAYLOAD, float("nan"))))
    check(abs(total - TOTAL_PAPER) < 1e-9, "total mass %r != %r" % (total, TOTAL_PAPER))
    check(abs(total_urdf - TOTAL_URDF) < 1e-9, "mass without payload %r != %r" % (total_urdf, TOTAL_URDF))

    print("\n[frames]")
    for name, exp in FRAMES_WORLD.items():
        check(name in pose, "missing frame %s" % name)
        if name in pose:
            p = pose[name][0]
            check(dist(p, exp) < 1e-4, "%s world position %s, facts %s" % (name, fmt(p), fmt(exp)))
            print("  %-26s %s   facts %s   |d| %.1e" % (name, fmt(p), fmt(exp), dist(p, exp)))
    for s in ("right_sole_link", "left_sole_link"):
        r = pose[s][1]
        dev = max(abs(r[i][k] - (1.0 if i == k else 0.0)) for i in range(3) for k in range(3))
        check(dev < 1e-9, "%s axes differ from base axes (max %.2e)" % (s, dev))
        print("  %s axes = base axes (max deviation %.1e)" % (s, dev))
    ft = pose["wrist_right_ft_link"][1]
    print("  wrist_right_ft_link z axis (world) %s, flange x axis %s" %
          (fmt([ft[i][2] for i in range(3)], 3), fmt([pose["wrist_right_ft_tool_link"][1][i][0] for i in range(3)], 3)))

    print("\n[COM, zero pose, base_link frame]")
    sole_z = pose["right_sole_link"][0][2]
    print("  without payload: %s m, %.4f m above the sole plane" % (fmt(com_urdf, 4), com_urdf[2] - sole_z))
    print("  facts:           %s m, %.4f m above the sole plane" % (fmt(COM_FACTS, 4), COM_ABOVE_SOLE_FACTS))
    d = dist(com_urdf, COM_FACTS)
    print("  |difference| = %.2f mm" % (d * 1000))
    check(d < 5e-3, "COM without payload off by %.2f mm" % (d * 1000))
    check(abs((com_urdf[2] - sole_z) - COM_ABOVE_SOLE_FACTS) < 5e-3, "COM height above sole")
    print("  with payload:    %s m, %.4f m above the sole plane" % (fmt(com_paper, 4), com_paper[2] - sole_z))
    upper = [n for n in urdf_m if not n.startswith("leg_")]
    mu, cu = whole_body(upper)
    print("  upper body (all but the 12 leg links): %.4f kg, COM %.4f m above base_link (facts: 46.12 kg, 0.193 m)"
          % (mu, cu[2]))

    print()
    if FAILURES:
        print("FAILED: %d check(s)" % len(FAILURES))
        return 1
    print("OK: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
