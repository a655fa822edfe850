"""Trajectory evaluation against ground truth (TUM files), for tests and benchmarks.

ATE/RPE come from evo (PyPI, in the developer venv the Makefile creates: ``$SIGMA_VENV``,
default ``<repo>/.venv``); per-frame errors without alignment are computed here with numpy.
"""
import os
import re
import subprocess

import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..'))


def venv_bin(name):
    """Path of an executable in the developer venv; raises with a hint when it is missing."""
    venv = os.environ.get('SIGMA_VENV', os.path.join(REPO, '.venv'))
    path = os.path.join(venv, 'bin', name)
    if not os.access(path, os.X_OK):
        raise RuntimeError('%s not found in the venv %s: run `make venv` (creates it with '
                           'numpy<2 and evo)' % (name, venv))
    return path


def evo_ape(gt_tum, est_tum, align=True, extra=()):
    """Runs `evo_ape tum GT EST [-a]` and returns its statistics as a dict of floats
    (rmse, mean, median, std, min, max, sse)."""
    cmd = [venv_bin('evo_ape'), 'tum', gt_tum, est_tum] + (['-a'] if align else []) + list(extra)
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True).stdout
    stats = {}
    for key, value in re.findall(r'^\s*(rmse|mean|median|std|min|max|sse)\s+([-+0-9.eE]+)\s*$',
                                 out, re.M):
        stats[key] = float(value)
    if 'rmse' not in stats:
        raise RuntimeError('could not parse evo_ape output:\n' + out)
    return stats


def read_tum(path):
    """(N,) stamps, (N,3) positions, (N,4) quaternions x y z w."""
    data = np.loadtxt(path, ndmin=2)
    if data.shape[1] != 8:
        raise ValueError('%s: expected 8 columns (t x y z qx qy qz qw), got %d'
                         % (path, data.shape[1]))
    return data[:, 0], data[:, 1:4], data[:, 4:8]


def quat_to_matrix(q):
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def per_frame_errors(gt_tum, est_tum, max_dt=1e-3):
    """Matches poses by stamp (|dt| <= max_dt) and returns a dict of arrays:
    stamps, position error [m], rotation error [deg] (full 3-D angle) and heading error [deg]
    (angle between the optical axes projected on the world x-y plane). No alignment."""
    tg, pg, qg = read_tum(gt_tum)
    te, pe, qe = read_tum(est_tum)
    idx = np.searchsorted(tg, te)
    stamps, dpos, drot, dhead = [], [], [], []
    for i, t in enumerate(te):
        cands = [j for j in (idx[i] - 1, idx[i]) if 0 <= j < len(tg)]
        if not cands:
            continue
        j = min(cands, key=lambda k: abs(tg[k] - t))
        if abs(tg[j] - t) > max_dt:
            continue
        Rg, Re = quat_to_matrix(qg[j]), quat_to_matrix(qe[i])
        cosang = (np.trace(Rg.T @ Re) - 1) / 2
        ag = np.arctan2(Rg[1, 2], Rg[0, 2])  # optical z axis (3rd column) heading
        ae = np.arctan2(Re[1, 2], Re[0, 2])
        stamps.append(t)
        dpos.append(np.linalg.norm(pe[i] - pg[j]))
        drot.append(np.degrees(np.arccos(np.clip(cosang, -1, 1))))
        dhead.append(abs(np.degrees(np.arctan2(np.sin(ae - ag), np.cos(ae - ag)))))
    return {'stamps': np.array(stamps), 'position': np.array(dpos),
            'rotation_deg': np.array(drot), 'heading_deg': np.array(dhead)}


def path_length(tum):
    """Length [m] of a TUM trajectory's positions."""
    _, p, _ = read_tum(tum)
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def settled_at(err, pos, deg, start=0, angle='heading_deg'):
    """First frame index >= start from which err['position'] < pos and err[angle] < deg hold
    until the end (None if never). err is a per_frame_errors() dict."""
    ok = (np.asarray(err['position']) < pos) & (np.asarray(err[angle]) < deg)
    first = None
    for k in range(start, len(ok)):
        if ok[k] and first is None:
            first = k
        elif not ok[k]:
            first = None
    return first


def emit_table(text, path=None):
    """Prints a bench's Markdown table and, with `path`, writes it there too."""
    import sys
    sys.stdout.write(text)
    if path:
        with open(path, 'w') as f:
            f.write(text)
