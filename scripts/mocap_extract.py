#!/usr/bin/env python3
"""Extract both arms of a BVH motion-capture recording for the bench's recorded-motion scenes.

Writes an extract (by default assets/mocap/cmu_141_16_arms.csv; the bench's other one,
cmu_141_30_arms.csv, with --out): per kept frame, the shoulder, elbow and wrist of each arm,
in centimetres, in the frame of that arm's clavicle (the parent of the upper-arm joint). In that
frame the shoulder stays put and the elbow and wrist move only with the recorded
rotations of the upper arm and forearm, so the arm is a two-bone chain whose bone lengths are
the recording's own: the bench's validity check rebuilds them from the synthesized outlines.

The sources are CMU Graphics Lab Motion Capture Database subject 141, trials 16 and 30, as
converted to BVH (files of the una-dinosauria/cmu-mocap collection, data/141/141_16.bvh and
data/141/141_30.bvh). Their units are the CMU skeletons' (1/0.45 inch); they are converted to
centimetres here.

Usage: python3 scripts/mocap_extract.py SOURCE.bvh [--every N] [--out PATH]
(from the repository root; numpy only).
"""

import argparse
import math
import pathlib

import numpy as np

# One BVH length unit of the CMU conversion, in centimetres (the ASF files' 0.45 scale).
CM_PER_UNIT = 2.54 / 0.45

ARMS = {
    "right": ("RightArm", "RightForeArm", "RightHand"),
    "left": ("LeftArm", "LeftForeArm", "LeftHand"),
}


class Joint:
    def __init__(self, name, parent):
        self.name = name
        self.parent = parent
        self.offset = np.zeros(3)
        self.channels = []
        self.first_channel = 0


def parse(path):
    """The joints by name (in file order) and the motion as a frames x channels array."""
    tokens = pathlib.Path(path).read_text().split()
    joints = {}
    stack = []
    i = 0
    channel = 0
    assert tokens[0] == "HIERARCHY", "not a BVH file"
    i = 1
    while tokens[i] != "MOTION":
        t = tokens[i]
        if t in ("ROOT", "JOINT"):
            j = Joint(tokens[i + 1], stack[-1] if stack else None)
            joints[j.name] = j
            pending = j
            i += 2
        elif t == "End":
            pending = Joint(None, stack[-1])
            i += 2
        elif t == "{":
            stack.append(pending)
            i += 1
        elif t == "}":
            stack.pop()
            i += 1
        elif t == "OFFSET":
            stack[-1].offset = np.array([float(x) for x in tokens[i + 1 : i + 4]])
            i += 4
        elif t == "CHANNELS":
            n = int(tokens[i + 1])
            stack[-1].channels = tokens[i + 2 : i + 2 + n]
            stack[-1].first_channel = channel
            channel += n
            i += 2 + n
        else:
            raise ValueError(f"unexpected token {t!r} at {i}")
    assert tokens[i + 1] == "Frames:"
    frames = int(tokens[i + 2])
    assert tokens[i + 3 : i + 5] == ["Frame", "Time:"]
    values = np.array([float(x) for x in tokens[i + 6 :]])
    assert values.size == frames * channel, (values.size, frames, channel)
    return joints, values.reshape(frames, channel)


def axis_rotation(axis, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def local_rotation(joint, row):
    """The joint's rotation in its parent's frame: its rotation channels in file order."""
    r = np.eye(3)
    for k, name in enumerate(joint.channels):
        if name.endswith("rotation"):
            r = r @ axis_rotation(name[0], row[joint.first_channel + k])
    return r


def arm(joints, row, names):
    """Shoulder, elbow and wrist in the clavicle's frame, BVH units."""
    upper, fore, hand = (joints[n] for n in names)
    assert fore.parent is upper and hand.parent is fore
    shoulder = upper.offset
    r_upper = local_rotation(upper, row)
    elbow = shoulder + r_upper @ fore.offset
    wrist = elbow + r_upper @ local_rotation(fore, row) @ hand.offset
    return shoulder, elbow, wrist


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("source")
    ap.add_argument("--every", type=int, default=1, help="keep every N-th frame")
    ap.add_argument("--out", default="assets/mocap/cmu_141_16_arms.csv")
    a = ap.parse_args()
    joints, motion = parse(a.source)
    columns = ["frame"]
    for side in ARMS:
        for point in ("shoulder", "elbow", "wrist"):
            columns += [f"{side}_{point}_{c}" for c in "xyz"]
    out = pathlib.Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w") as f:
        f.write(",".join(columns) + "\n")
        # The conversion's first frame is its rest pose, not part of the recording.
        for frame in range(1, motion.shape[0], a.every):
            fields = [str(frame + 1)]
            for names in ARMS.values():
                for p in arm(joints, motion[frame], names):
                    fields += [f"{v * CM_PER_UNIT:.3f}" for v in p]
            f.write(",".join(fields) + "\n")
    print(f"wrote {out}: {len(range(1, motion.shape[0], a.every))} of {motion.shape[0]} frames")


if __name__ == "__main__":
    main()
