#!/usr/bin/python3
"""Generates the shipped simulator worlds (worlds/office.yaml, worlds/reception.yaml) and the
office path files (worlds/paths/*.csv). Deterministic (seeded); the output is committed, so
run it only to change the layout:  src/sim/tools/make_worlds.py

Posters: every photograph in worlds/textures/photo_*.jpg is cut into non-overlapping pieces
(4x3 or 3x4 for all but the smallest); each piece is used at most once per world
with a random rotation and size, so no two posters in a world show the same image content
(SIFT data association suffers from repeated posters).
"""
import glob
import math
import os
import random

import cv2

HERE = os.path.dirname(os.path.abspath(__file__))
WORLDS = os.path.normpath(os.path.join(HERE, "..", "..", "..", "worlds"))
T = 0.075  # half wall thickness


def pieces(rng):
    out = []
    for path in sorted(glob.glob(os.path.join(WORLDS, "textures", "photo_*.jpg"))):
        img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
        h, w = img.shape
        if max(w, h) >= 700:
            nx, ny = (4, 3) if w >= h else (3, 4)
        elif max(w, h) >= 400:
            nx, ny = (4, 3) if w >= h else (3, 4)
        else:
            nx, ny = 1, 1
        for j in range(ny):
            for i in range(nx):
                crop = [i / nx, j / ny, (i + 1) / nx, (j + 1) / ny]
                out.append({"file": "textures/" + os.path.basename(path), "crop": crop,
                            "aspect": (w / nx) / (h / ny)})
    rng.shuffle(out)
    return out


class Face:
    """Inner wall surface from p0 to p1, facing yaw (deg), with door gaps (s0, s1)."""

    def __init__(self, p0, p1, yaw, gaps=()):
        self.p0, self.p1, self.yaw, self.gaps = p0, p1, yaw, list(gaps)
        self.length = math.hypot(p1[0] - p0[0], p1[1] - p0[1])

    def point(self, s, off):
        d = ((self.p1[0] - self.p0[0]) / self.length, (self.p1[1] - self.p0[1]) / self.length)
        n = (math.cos(math.radians(self.yaw)), math.sin(math.radians(self.yaw)))
        return (self.p0[0] + s * d[0] + off * n[0], self.p0[1] + s * d[1] + off * n[1])


def place_posters(faces, pool, rng, lower_every=1):
    posters = []
    for f in faces:
        for row in ("upper", "lower"):
            s = 0.12 + rng.uniform(0, 0.2)
            k = 0
            while pool:
                p = pool[-1]
                rot = rng.choice([0, 0, 90, 180, 270])
                aspect = p["aspect"] if rot in (0, 180) else 1 / p["aspect"]
                if row == "upper":
                    h = rng.uniform(0.9, 1.25)
                    zc = rng.uniform(1.45, 1.6)
                else:
                    h = rng.uniform(0.42, 0.58)
                    zc = rng.uniform(0.47, 0.53)
                w = h * aspect
                if w > 1.8:
                    w, h = 1.8, 1.8 / aspect
                if w < 0.35:
                    w, h = 0.35, 0.35 / aspect
                if s + w > f.length - 0.12:
                    break
                if any(s + w > g0 - 0.1 and s < g1 + 0.1 for g0, g1 in f.gaps):
                    s = max(g1 for g0, g1 in f.gaps if s + w > g0 - 0.1) + 0.15
                    continue
                k += 1
                if row == "lower" and k % lower_every:
                    s += w + rng.uniform(0.1, 0.3)
                    continue
                pool.pop()
                x, y = f.point(s + 0.5 * w, 0.012)
                posters.append({"center": [x, y, zc], "yaw": f.yaw, "size": [w, h],
                                "texture": p["file"], "crop": p["crop"], "rotate": rot,
                                "shade": rng.uniform(0.85, 1.1)})
                s += w + rng.uniform(0.08, 0.25)
    return posters


def fmt(v):
    if isinstance(v, float):
        return ("%.3f" % v).rstrip("0").rstrip(".") if abs(v) >= 1e-9 else "0"
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, fmt(x)) for k, x in v.items()) + "}"
    return str(v)


def write_world(name, header, walls, boxes, posters, people):
    path = os.path.join(WORLDS, name + ".yaml")
    with open(path, "w") as out:
        out.write(header)
        out.write("walls:\n")
        for w in walls:
            out.write("  - %s\n" % fmt(w))
        out.write("boxes:\n")
        for b in boxes:
            out.write("  - %s\n" % fmt(b))
        out.write("posters:  # %d, each a different piece of a photograph\n" % len(posters))
        for p in posters:
            out.write("  - %s\n" % fmt(p))
        if people:
            out.write("people:\n")
            for p in people:
                out.write("  - %s\n" % fmt(p))
    print("make_worlds: %s (%d posters)" % (path, len(posters)))


def room_faces(x0, y0, x1, y1, gaps):
    """Inner faces of a rectangular room; gaps = {side: [(s0, s1)]}, s from the face start."""
    return [Face((x0 + T, y0 + T), (x1 - T, y0 + T), 90, gaps.get("s", [])),
            Face((x1 - T, y1 - T), (x0 + T, y1 - T), -90, gaps.get("n", [])),
            Face((x0 + T, y1 - T), (x0 + T, y0 + T), 0, gaps.get("w", [])),
            Face((x1 - T, y0 + T), (x1 - T, y1 - T), 180, gaps.get("e", []))]


def office(walker=False):
    """walker: worlds/office_walker.yaml, the office plus a scripted walker who steps onto the
    navigator's test route (8, 5) -> (13, 5) at t = 4..9 s and stays there (the thesis' plant)."""
    rng = random.Random(2006)
    pool = pieces(rng)
    dw = 1.2  # door width
    header = (
        "# Office: two adjacent 16 x 10 m rooms (A: y 0..10, B: y 10..20) joined by a door at\n"
        "# (8, 10), and a 2.4 m corridor (x 16..18.4) with a door to each room, as in the\n"
        "# thesis' mapping runs. Generated by src/sim/tools/make_worlds.py (format: docs/sim.md).\n"
        + ("# office_walker: + a person who walks from (10.5, 7.5) onto the route (10.5, 5) from t = 4 s\n"
           "# and stands there (the plant of thesis Fig B.6).\n" if walker else "") +
        "name: %s\n" % ("office_walker" if walker else "office") +
        "floor: {min: [-0.1, -0.1], max: [18.5, 20.1], texture: textures/floor_linoleum.jpg, tile: 4}\n"
        "ceiling: {height: 2.6, texture: textures/ceiling_tiles.jpg, tile: 2.4}\n"
        "start: [8, 5, 0]\n"
        "wall_defaults: {thickness: 0.15, height: 2.6, texture: textures/wall_plaster.jpg, tile: 3}\n")
    door = {"width": dw, "height": 2.1}
    walls = [
        {"from": [0.0, 0.0], "to": [18.4, 0.0]},
        {"from": [0.0, 20.0], "to": [18.4, 20.0]},
        {"from": [0.0, 0.0], "to": [0.0, 20.0]},
        {"from": [18.4, 0.0], "to": [18.4, 20.0]},
        {"from": [16.0, 0.0], "to": [16.0, 20.0],
         "doors": [dict(at=5.0, **door), dict(at=15.0, **door)]},
        {"from": [0.0, 10.0], "to": [16.0, 10.0], "doors": [dict(at=8.0, **door)]},
    ]
    g = lambda c, L0: [(c - L0 - dw / 2, c - L0 + dw / 2)]
    faces = (room_faces(0, 0, 16, 10, {"n": g(16 - T - 8, 0), "e": g(5 - T, 0)}) +
             room_faces(0, 10, 16, 20, {"s": g(8 - T, 0), "e": g(15 - 10 - T, 0)}) +
             room_faces(16, 0, 18.4, 20, {"w": [(20 - T - 15 - dw / 2, 20 - T - 15 + dw / 2),
                                                 (20 - T - 5 - dw / 2, 20 - T - 5 + dw / 2)]}))
    posters = place_posters(faces, pool, rng)
    wood = "textures/wood.jpg"
    boxes = [
        {"center": [2.5, 5.0], "size": [1.6, 0.8, 0.75], "yaw": 90.0, "texture": wood, "tile": 0.8},
        {"center": [8.0, 0.4], "size": [1.4, 0.5, 1.1], "texture": wood, "tile": 0.7},
        {"center": [1.2, 15.0], "size": [0.8, 1.6, 0.75], "texture": wood, "tile": 0.8},
        {"center": [8.0, 19.7], "size": [1.8, 0.4, 1.8], "texture": wood, "tile": 0.9},
        {"center": [12.0, 9.7], "size": [1.0, 0.4, 0.9], "texture": wood, "tile": 0.5},
    ]
    # walks along the corridor beside the robot paths (x = 17.2), never through them
    people = [{"path": [[17.85, 1.5], [17.85, 18.5]], "speed": 0.6, "height": 1.75,
               "body": "textures/cloth_2.png"}]
    if walker:
        people.append({"path": [[10.5, 7.5], [10.5, 5.0]], "speed": 0.5, "start_time": 4.0,
                       "once": "true", "height": 1.7, "body": "textures/cloth_1.png"})
    write_world("office_walker" if walker else "office", header, walls, boxes, posters, people)


def reception():
    rng = random.Random(2001)
    pool = pieces(rng)
    header = (
        "# Reception: a 14 x 12 m hall with groups of people and the waiter's home base (a\n"
        "# counter on the west wall; the robot docks at home_base facing into the hall).\n"
        "# Generated by src/sim/tools/make_worlds.py (format: docs/sim.md).\n"
        "name: reception\n"
        "floor: {min: [-0.1, -0.1], max: [14.1, 12.1], texture: textures/floor_stone.jpg, tile: 2}\n"
        "ceiling: {height: 3.0, texture: textures/ceiling_tiles.jpg, tile: 2.4}\n"
        "start: [1.5, 6, 0]\n"
        "home_base: [1.5, 6, 0]\n"
        "wall_defaults: {thickness: 0.15, height: 3.0, texture: textures/wall_plaster.jpg, tile: 3}\n")
    walls = [
        {"from": [0.0, 0.0], "to": [14.0, 0.0]},
        {"from": [14.0, 12.0], "to": [0.0, 12.0], "doors": [{"at": 7.0, "width": 1.6, "height": 2.2}]},
        {"from": [0.0, 12.0], "to": [0.0, 0.0]},
        {"from": [14.0, 0.0], "to": [14.0, 12.0]},
    ]
    faces = room_faces(0, 0, 14, 12, {"n": [(14 - T - 7 - 0.8, 14 - T - 7 + 0.8)]})
    posters = place_posters(faces, pool, rng)
    boxes = [
        {"center": [0.45, 6.0], "size": [0.6, 1.8, 1.0], "texture": "textures/wood.jpg", "tile": 0.6},
        {"center": [12.5, 10.5], "size": [1.2, 0.8, 0.75], "texture": "textures/wood.jpg", "tile": 0.6},
    ]
    people = []
    groups = [((5.0, 3.0), 3), ((9.0, 8.0), 4), ((11.0, 3.5), 2), ((4.5, 9.0), 3)]
    k = 0
    for (cx, cy), n in groups:
        for i in range(n):
            a = 2 * math.pi * i / n + rng.uniform(-0.3, 0.3)
            r = 0.55 + 0.1 * n / 4
            people.append({"at": [cx + r * math.cos(a), cy + r * math.sin(a)],
                           "yaw": math.degrees(a + math.pi), "height": rng.uniform(1.6, 1.85),
                           "body": "textures/cloth_%d.png" % (k % 6)})
            k += 1
    people.append({"path": [[3.0, 11.0], [12.0, 11.0]], "speed": 0.5, "height": 1.7,
                   "body": "textures/cloth_4.png"})
    people.append({"path": [[7.0, 1.2], [7.0, 6.0]], "speed": 0.4, "height": 1.8,
                   "body": "textures/cloth_1.png"})
    write_world("reception", header, walls, boxes, posters, people)


def write_path(name, comment, pts):
    os.makedirs(os.path.join(WORLDS, "paths"), exist_ok=True)
    path = os.path.join(WORLDS, "paths", name)
    L = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
    with open(path, "w") as out:
        out.write("# %s\n# %d waypoints, %.1f m. x,y in metres (world frame); the robot starts at\n"
                  "# the first waypoint facing the second, turns in place toward each next one,\n"
                  "# then drives to it.\n" % (comment, len(pts), L))
        for x, y in pts:
            out.write("%g,%g\n" % (x, y))
    print("make_worlds: %s (%.1f m)" % (path, L))


def paths():
    write_path("office_tour.csv", "Office: a short tour of room A.",
               [(8, 5), (12, 3), (13, 7), (8, 8), (4, 6.5), (4, 3.5)])
    write_path("office_loop50.csv",
               "Office: a closed loop through room A, the corridor and room B.",
               [(4, 3), (12, 3), (14.5, 5), (17.2, 5), (17.2, 15), (14.5, 15), (12, 17), (4, 17),
                (4, 13), (8, 11.6), (8, 8.4), (4, 7), (4, 3)])
    star = []
    for cx, cy in ((8, 5), (8, 15)):
        y0, y1 = cy - 4, cy + 4
        for corner in ((1, y0), (15, y0), (15, y1), (1, y1)):
            star += [(cx, cy), corner]
        star.append((cx, cy))
    star.append((8, 5))
    write_path("office_star.csv",
               "Office: the thesis' star pattern - from each room's centre out to every corner "
               "and back, room A then room B, closing at the start.", star)


if __name__ == "__main__":
    office()
    office(walker=True)
    reception()
    paths()
