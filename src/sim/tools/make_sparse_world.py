#!/usr/bin/python3
"""Generates worlds/office_sparse.yaml (issue #10: a world where nobody tuned the front end)
from worlds/office.yaml, and its three textures. Deterministic (seeded); the output is
committed, so run it only to change the layout:  src/sim/tools/make_sparse_world.py

Same rooms, doors, furniture and floor as `office`, but
  - the walls are plain paint (textures/wall_plain.png: a smooth, feature-free grey),
  - only one poster in KEEP_ONE_IN of the office's is kept, none within DOOR_CLEAR m of a door,
  - each door is flanked by featureless glass-like panels (textures/glass.png, 1 m wide,
    full height, both faces), so the camera sees nothing to track while passing a door,
  - two wall sections carry repetitive tiles: REPEAT identical posters of one tile pattern
    (textures/tiles_repeat.png) side by side (SIFT matches them ambiguously).
"""
import math
import os
import random

import cv2
import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
WORLDS = os.path.normpath(os.path.join(HERE, "..", "..", "..", "worlds"))
KEEP_ONE_IN = 6
DOOR_CLEAR = 2.0
REPEAT = 6
OFF = 0.087  # poster plane offset from the wall's centre line (half thickness + 1.2 cm)


def textures():
    rng = np.random.RandomState(10)
    # Plain paint: grey 175 with a very low-frequency shading (a few grey levels), no edges.
    y, x = np.mgrid[0:256, 0:256] / 256.0
    plain = 175 + 3 * np.sin(2 * math.pi * x) * np.cos(2 * math.pi * y)
    cv2.imwrite(os.path.join(WORLDS, "textures", "wall_plain.png"), plain.astype(np.uint8))
    # Glass: a bright smooth vertical gradient (reflection-like), no features.
    glass = np.tile(np.linspace(205, 225, 256)[:, None], (1, 128))
    cv2.imwrite(os.path.join(WORLDS, "textures", "glass.png"), glass.astype(np.uint8))
    # Repetitive tiles: 4 x 4 identical tiles, each with the same small motif.
    tile = np.full((64, 64), 200, np.uint8)
    cv2.rectangle(tile, (0, 0), (63, 63), 90, 3)
    cv2.circle(tile, (32, 32), 14, 60, -1)
    cv2.line(tile, (10, 50), (54, 50), 120, 4)
    noise = rng.randint(-2, 3, (256, 256))
    tiles = np.clip(np.tile(tile, (4, 4)).astype(int) + noise, 0, 255).astype(np.uint8)
    cv2.imwrite(os.path.join(WORLDS, "textures", "tiles_repeat.png"), tiles)


def door_centres(walls):
    out = []
    for w in walls:
        (x0, y0), (x1, y1) = w["from"], w["to"]
        L = math.hypot(x1 - x0, y1 - y0)
        d = ((x1 - x0) / L, (y1 - y0) / L)
        for door in w.get("doors", []):
            out.append((w, (x0 + d[0] * door["at"], y0 + d[1] * door["at"]), d, door["width"]))
    return out


def glass_panels(doors):
    panels = []
    for _, (cx, cy), d, width in doors:
        n = (-d[1], d[0])
        for side in (-1, 1):  # left and right of the opening
            s = side * (0.5 * width + 0.55)
            for face in (-1, 1):  # both faces of the wall
                yaw = math.degrees(math.atan2(face * n[1], face * n[0]))
                panels.append({"center": [cx + s * d[0] + face * OFF * n[0],
                                          cy + s * d[1] + face * OFF * n[1], 1.05],
                               "yaw": round(yaw), "size": [1.0, 2.1],
                               "texture": "textures/glass.png", "crop": [0, 0, 1, 1],
                               "rotate": 0, "shade": 1.0})
    return panels


def tile_run(x0, y0, d, yaw, z=1.2, size=0.6):
    return [{"center": [x0 + k * size * d[0], y0 + k * size * d[1], z], "yaw": yaw,
             "size": [size, size], "texture": "textures/tiles_repeat.png", "crop": [0, 0, 1, 1],
             "rotate": 0, "shade": 1.0} for k in range(REPEAT)]


def fmt(v):
    if isinstance(v, float):
        return ("%.3f" % v).rstrip("0").rstrip(".") if abs(v) >= 1e-9 else "0"
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, fmt(x)) for k, x in v.items()) + "}"
    return str(v)


def main():
    textures()
    with open(os.path.join(WORLDS, "office.yaml")) as f:
        office = yaml.safe_load(f)
    rng = random.Random(10)
    doors = door_centres(office["walls"])
    kept = []
    for p in office["posters"]:
        near_door = any(math.hypot(p["center"][0] - c[0], p["center"][1] - c[1]) < DOOR_CLEAR
                        for _, c, _, _ in doors)
        if not near_door and rng.randrange(KEEP_ONE_IN) == 0:
            kept.append(p)
    panels = glass_panels(doors)
    # Room A's west wall (x = 0, facing +x) and the corridor's east wall (x = 18.4, facing -x).
    tiles = tile_run(OFF, 6.2, (0, 1), 0) + tile_run(18.4 - OFF, 6.7, (0, 1), 180)
    out = os.path.join(WORLDS, "office_sparse.yaml")
    with open(out, "w") as o:
        o.write("# office_sparse: the office's rooms, doors and furniture with plain walls, one poster in\n"
                "# %d (none within %.1f m of a door), glass-like featureless panels beside every door and\n"
                "# two runs of %d identical tiles. Generated by src/sim/tools/make_sparse_world.py.\n"
                % (KEEP_ONE_IN, DOOR_CLEAR, REPEAT))
        o.write("name: office_sparse\n")
        for k in ("floor", "ceiling", "start"):
            o.write("%s: %s\n" % (k, fmt(office[k])))
        wd = dict(office["wall_defaults"])
        wd["texture"] = "textures/wall_plain.png"
        o.write("wall_defaults: %s\n" % fmt(wd))
        o.write("walls:\n")
        for w in office["walls"]:
            o.write("  - %s\n" % fmt(w))
        o.write("boxes:\n")
        for b in office["boxes"]:
            o.write("  - %s\n" % fmt(b))
        o.write("posters:  # %d photograph pieces kept of %d, %d glass panels, %d tiles\n"
                % (len(kept), len(office["posters"]), len(panels), len(tiles)))
        for p in kept + panels + tiles:
            o.write("  - %s\n" % fmt(p))
        for k in office:
            if k not in ("name", "floor", "ceiling", "start", "wall_defaults", "walls", "boxes",
                         "posters"):
                o.write("%s:\n" % k)
                for x in office[k]:
                    o.write("  - %s\n" % fmt(x))
    print("wrote %s: %d posters kept, %d glass panels, %d tiles" % (out, len(kept), len(panels),
                                                                   len(tiles)))


if __name__ == "__main__":
    main()
