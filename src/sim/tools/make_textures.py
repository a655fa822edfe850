#!/usr/bin/python3
"""Builds worlds/textures/: grey, downscaled copies of photographs from Debian's opencv-doc
samples (real image structure for SIFT) plus seeded procedural surface textures (floor,
walls, ceiling, wood, clothes). Deterministic; rerun only to change the texture set.

    src/sim/tools/make_textures.py [--src /usr/share/doc/opencv-doc/examples/data] [--out worlds/textures]
"""
import argparse
import os

import cv2
import numpy as np

# Photographs of distinct scenes (pairs showing the same scene, e.g. graf1/graf3, are left out
# so that no two posters share content). name -> long side in pixels after downscaling.
PHOTOS = {
    "aero1.jpg": 512, "aloeL.jpg": 768, "apple.jpg": 512, "baboon.jpg": 512,
    "basketball1.png": 512, "board.jpg": 512, "box_in_scene.png": 512, "building.jpg": 768,
    "butterfly.jpg": 512, "cards.png": 512, "chicky_512.png": 512, "ela_original.jpg": 768,
    "fruits.jpg": 512, "graf1.png": 768, "home.jpg": 512, "leuvenA.jpg": 768, "messi5.jpg": 512,
    "orange.jpg": 512, "rubberwhale1.png": 512, "smarties.png": 412, "squirrel_cls.jpg": 512,
    "starry_night.jpg": 768, "stuff.jpg": 512, "Blender_Suzanne1.jpg": 512,
    "HappyFish.jpg": 259, "pca_test1.jpg": 768, "text_defocus.jpg": 512,
}


def noise(rng, size, octaves, persistence=0.55):
    """Multi-octave value noise in [0, 1], tileable (wrap-around upsampling)."""
    acc = np.zeros((size, size), np.float32)
    amp, total = 1.0, 0.0
    for o in range(octaves):
        n = 2 ** (o + 2)
        grid = rng.random((n, n)).astype(np.float32)
        big = np.tile(grid, (3, 3))
        up = cv2.resize(big, (3 * size, 3 * size), interpolation=cv2.INTER_CUBIC)
        acc += amp * up[size:2 * size, size:2 * size]
        total += amp
        amp *= persistence
    acc /= total
    return (acc - acc.min()) / max(1e-6, acc.max() - acc.min())


def save(out, name, img):
    path = os.path.join(out, name)
    img = np.clip(img, 0, 255).astype(np.uint8)
    if name.endswith(".jpg"):
        cv2.imwrite(path, img, [cv2.IMWRITE_JPEG_QUALITY, 88])
    else:
        cv2.imwrite(path, img)
    return path


def procedural(out):
    rng = np.random.default_rng(20071201)
    # Floor: speckled linoleum, blotches at several scales plus fine speckles (4 m tile).
    f = noise(rng, 512, 8, 0.8) * 110 + 60
    speck = rng.random((512, 512))
    f[speck > 0.97] -= 60
    f[speck < 0.02] += 50
    save(out, "floor_linoleum.jpg", cv2.GaussianBlur(f, (3, 3), 0.6))
    # Second floor (reception): large stone tiles with veins, 2 m tile.
    g = noise(rng, 512, 6) * 70 + 110
    v = noise(rng, 512, 5)
    g -= 60 * np.exp(-((v - 0.5) ** 2) / 0.0008)
    g[:, :3] = 70
    g[:3, :] = 70
    save(out, "floor_stone.jpg", g)
    # Walls: low-contrast plaster with stains (3 m tile).
    w = noise(rng, 512, 7, 0.6) * 60 + 150
    save(out, "wall_plaster.jpg", w)
    # Ceiling: acoustic tiles, 0.6 m grid in a 2.4 m tile (4 x 4 tiles of 128 px).
    c = noise(rng, 512, 6) * 30 + 185 + (rng.random((512, 512)) - 0.5) * 30
    for k in range(0, 512, 128):
        c[k:k + 4, :] = 120
        c[:, k:k + 4] = 120
    save(out, "ceiling_tiles.jpg", c)
    # Wood for furniture: distorted rings.
    y, x = np.mgrid[0:256, 0:512].astype(np.float32)
    d = noise(rng, 512, 5)[:256, :] * 40
    wood = 130 + 45 * np.sin((y + d) * 0.35) + 20 * noise(rng, 512, 7)[:256, :]
    save(out, "wood.jpg", wood)
    # Clothes: six patterns for people's bodies (64 x 160 px per body side).
    for k in range(6):
        yy, xx = np.mgrid[0:160, 0:64].astype(np.float32)
        base = 50 + 25 * k
        if k % 3 == 0:
            img = base + 60.0 * (np.sin(yy * (0.3 + 0.1 * k)) > 0)
        elif k % 3 == 1:
            img = base + 55.0 * (((xx // 8) + (yy // 8)) % 2)
        else:
            img = base + 80 * noise(rng, 160, 5)[:, :64]
        img[110:, :] = 40 + 10 * k  # trousers
        img += (rng.random(img.shape) - 0.5) * 20
        save(out, "cloth_%d.png" % k, img)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--src", default="/usr/share/doc/opencv-doc/examples/data")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "..", "worlds", "textures"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for name, side in sorted(PHOTOS.items()):
        img = cv2.imread(os.path.join(a.src, name), cv2.IMREAD_GRAYSCALE)
        if img is None:
            raise SystemExit("make_textures: cannot read %s (is opencv-doc installed?)" %
                             os.path.join(a.src, name))
        s = side / max(img.shape)
        if s < 1:
            img = cv2.resize(img, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
        save(a.out, "photo_" + os.path.splitext(name)[0].lower() + ".jpg", img)
    procedural(a.out)
    total = sum(os.path.getsize(os.path.join(a.out, f)) for f in os.listdir(a.out))
    print("make_textures: %d files, %.2f MB in %s" % (len(os.listdir(a.out)), total / 1e6, a.out))


if __name__ == "__main__":
    main()
