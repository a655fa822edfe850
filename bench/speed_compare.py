#!/usr/bin/python3
"""Before / after, in the same run (issue 16): the benches of an older build and of this one,
alternately (before, after, before, after, ...), so both see the same load; prints every JSON
line tagged "version" and a markdown table of medians with the after/before ratio.

  bench/speed_compare.py --before DIR [--rounds 2] [--kitti] [--table out/speed_compare.md]
  bench/speed_compare.py --before DIR --from-jsonl out/speed_compare.jsonl   (table only)

DIR holds an older build's binaries in DIR/bin and its shared libraries in DIR/lib (run with
LD_LIBRARY_PATH=DIR/lib), e.g. from a worktree of the older commit after `make build`:
  mkdir -p DIR/bin DIR/lib; cp OLD/.ws/devel/lib/*.so DIR/lib/
  cp OLD/.ws/devel/lib/sigma_robot/{features_bench,odometry_bench,mcl_bench,\\
slam_filter_bench,vo_offline,slam_offline} DIR/bin/
The older build needs the per-stage fields (commit ba71a17 or later). --kitti adds vo_offline
and slam_offline (50 particles) on the KITTI excerpt ($SIGMA_KITTI_DATA or
../shared/data/kitti_excerpt_1) and checks that both versions write the same trajectory.
"""
import argparse
import filecmp
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))
AFTER = os.path.join(ROOT, '.ws', 'devel', 'lib', 'sigma_robot')


def kitti_dir():
    for c in (os.environ.get('SIGMA_KITTI_DATA', ''),
              os.path.join(ROOT, '..', 'shared', 'data', 'kitti_excerpt_1'),
              os.path.join(ROOT, '..', '..', 'shared', 'data', 'kitti_excerpt_1')):
        if c and os.path.isfile(os.path.join(c, 'calib.txt')):
            return c
    return None


def cases(kitti, tmp):
    out = [
        ('features', ['features_bench', '--stages-only', '--frames', '5', '--sizes',
                      '320x240,1241x376'],
         lambda r: '%dx%d' % (r['width'], r['height']),
         ['extract_ms', 'stereo_match_ms', 'checks_ms', 'ms_per_frame', 'cpu_ms_per_frame',
          'opencv_sift_ms', 'total_vs_opencv_sift']),
        ('odometry', ['odometry_bench', '--frames', '15', '--resolution', '320x240,640x480'],
         lambda r: '%dx%d' % (r['width'], r['height']),
         ['frame_match_ms', 'vo_solve_ms', 'front_end_ms_per_frame', 'opencv_bf_knn_ms',
          'frame_match_vs_opencv']),
        ('slam_filter', ['slam_filter_bench', '--frames', '30', '--particles', '100,500,5000'],
         lambda r: '%d particles' % r['particles'],
         ['ms_per_frame_mean', 'cpu_ms_per_frame', 'stages_ms.associate', 'stages_ms.weights',
          'stages_ms.resample', 'stages_ms.map_update', 'ms_per_frame_1_thread', 'ate_rmse_m']),
        ('mcl', ['mcl_bench', '20', '1', '--particles', '100,500,5000'],
         lambda r: '%d particles' % r['particles'],
         ['ms_per_update_mean', 'cpu_ms_per_update_mean', 'ms_correspondences',
          'ms_dual_proposal', 'ms_filter', 'ms_per_update_1_thread']),
    ]
    if kitti:
        params = os.path.join(ROOT, 'params', 'kitti.yaml')
        out += [
            ('kitti_vo', ['vo_offline', '--folder', kitti, '--params', params, '--out',
                          os.path.join(tmp, 'vo_{v}.tum')],
             lambda r: 'KITTI %dx%d' % (r['width'], r['height']),
             ['features_ms', 'vo_ms', 'stages_ms.extract', 'stages_ms.stereo_match',
              'stages_ms.frame_match', 'stages_ms.vo_solve', 'end_drift_percent']),
            ('kitti_slam', ['slam_offline', '--folder', kitti, '--params', params, '--particles',
                            '50', '--seed', '1', '--out-traj', os.path.join(tmp, 'slam_{v}.tum')],
             lambda r: 'KITTI 50 particles',
             ['ms_per_frame_mean', 'front_end_ms_mean', 'slam_ms_mean', 'stages_ms.associate',
              'stages_ms.map_update', 'stages_ms.weights', 'end_drift_percent']),
        ]
    return out


def get(r, key):
    for k in key.split('.'):
        r = r.get(k, {}) if isinstance(r, dict) else {}
    return r if isinstance(r, (int, float)) else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--before', required=True)
    ap.add_argument('--rounds', type=int, default=2)
    ap.add_argument('--kitti', action='store_true')
    ap.add_argument('--table')
    ap.add_argument('--from-jsonl', help='only the table, from the JSON lines of an earlier run')
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='speed_compare_')
    kitti = kitti_dir() if a.kitti else None
    if a.kitti and not kitti:
        print('speed_compare: no KITTI excerpt; skipping the KITTI cases', file=sys.stderr)
    values = {}  # (case, label, key, version) -> [values]
    order = []

    def add(r, label, keys, v):
        for k in keys:
            x = get(r, k)
            if x is None:
                continue
            key = (r['speed_compare'], label(r), k)
            if key not in order:
                order.append(key)
            values.setdefault(key + (v,), []).append(x)

    if a.from_jsonl:
        spec = {c[0]: c for c in cases('kitti', tmp)}
        with open(a.from_jsonl) as f:
            for line in f:
                if line.startswith('{'):
                    r = json.loads(line)
                    _, _, label, keys = spec[r['speed_compare']]
                    add(r, label, keys, r['version'])
        kitti = None
    for rnd in range(0 if a.from_jsonl else a.rounds):
        for name, args, label, keys in cases(kitti, tmp):
            for v in ('before', 'after'):
                exe = os.path.join(a.before, 'bin', args[0]) if v == 'before' else \
                    os.path.join(AFTER, args[0])
                env = dict(os.environ)
                if v == 'before':
                    env['LD_LIBRARY_PATH'] = os.path.join(a.before, 'lib')
                cmd = ['nice', '-n', '5', exe] + [x.replace('{v}', v) for x in args[1:]]
                print('speed_compare: round %d %s %s' % (rnd + 1, v, name), file=sys.stderr,
                      flush=True)
                p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.DEVNULL, universal_newlines=True)
                if p.returncode != 0:
                    sys.exit('speed_compare: %s failed (%d)' % (' '.join(cmd), p.returncode))
                for line in p.stdout.splitlines():
                    if not line.startswith('{'):
                        continue
                    r = json.loads(line)
                    r.update({'speed_compare': name, 'version': v, 'round': rnd + 1})
                    print(json.dumps(r), flush=True)
                    add(r, label, keys, v)
    lines = ['| case | metric | before | after | after / before |', '| --- | --- | --- | --- | --- |']
    for key in order:
        b = values.get(key + ('before',))
        f = values.get(key + ('after',))
        if not b or not f:
            continue
        mb, mf = statistics.median(b), statistics.median(f)
        ratio = '%.2f' % (mf / mb) if mb else '—'
        lines.append('| %s %s | %s | %.3g | %.3g | %s |' % (key[0], key[1], key[2], mb, mf, ratio))
    if kitti:
        for t in ('vo', 'slam'):
            same = filecmp.cmp(os.path.join(tmp, '%s_before.tum' % t),
                               os.path.join(tmp, '%s_after.tum' % t), shallow=False)
            lines.append('| kitti_%s | trajectory file identical | | | %s |' % (t, 'yes' if same else 'NO'))
    table = '\n'.join(lines)
    print(table)
    if a.table:
        os.makedirs(os.path.dirname(os.path.abspath(a.table)), exist_ok=True)
        with open(a.table, 'w') as f:
            f.write(table + '\n')


if __name__ == '__main__':
    main()
