#!/usr/bin/python3
"""σSLAM benchmark and comparison table (issue #4), one JSON object per line per case.

  bench/slam_bench.py [--bag BAG | --record] [--particles 100,500] [--seed N]
                      [--rate HZ] [--speed M_S] [--compare] [--out-dir DIR]

--record (default when no --bag): records the thesis' star pattern in `office`
(worlds/paths/office_star.csv, 149 m) with sim_record at 320x240.
Cases: slam_offline with the mixture proposal for each particle count (ms/frame including the
SIFT front end and VO, p95, peak RSS, ATE with `evo_ape -a`); with --compare also raw VO
(vo_offline) and the standard proposal, and a markdown table line per method at the end
(the table in docs/slam.md comes from this).
"""
import argparse
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.join(HERE, '..')
sys.path.insert(0, os.path.join(ROOT, 'src'))
from sigma_robot import evaluation, testing  # noqa: E402
from sigma_robot.testing import exe, last_json  # noqa: E402




def run(args):
    return last_json(testing.run(args).stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--bag')
    ap.add_argument('--record', action='store_true')
    ap.add_argument('--particles', default='100,500')
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--rate', default='5')
    ap.add_argument('--speed', default='0.5')
    ap.add_argument('--compare', action='store_true')
    ap.add_argument('--out-dir')
    a = ap.parse_args()
    out = a.out_dir or tempfile.mkdtemp(prefix='slam_bench_')
    os.makedirs(out, exist_ok=True)
    bag = a.bag
    if not bag:
        bag = os.path.join(out, 'star.bag')
        rec = run([exe('sim_record'), '--world', 'office', '--path',
                   os.path.join(ROOT, 'worlds', 'paths', 'office_star.csv'), '--out', bag,
                   '--seed', str(a.seed), '--rate', a.rate, '--speed', a.speed,
                   '--turn-rate', '30'])
        print(json.dumps({'case': 'record', **rec}), flush=True)
    rows = []
    gt = os.path.join(out, 'gt.tum')
    for n in [int(x) for x in a.particles.split(',')]:
        for proposal in (['mixture', 'standard'] if a.compare else ['mixture']):
            traj = os.path.join(out, 'slam_%s_%d.tum' % (proposal, n))
            s = run([exe('slam_offline'), '--bag', bag, '--particles', str(n), '--proposal',
                     proposal, '--seed', str(a.seed), '--out-traj', traj, '--gt-out', gt])
            ate = evaluation.evo_ape(gt, traj, align=True)
            s.update({'case': 'slam_offline', 'bag': bag, 'ate_rmse_m': ate['rmse'],
                      'ate_mean_m': ate['mean']})
            print(json.dumps(s), flush=True)
            rows.append(('%s proposal, %d particles' % (proposal, n), ate['rmse'], ate['mean'],
                         s['ms_per_frame_mean']))
    if a.compare:
        vo = os.path.join(out, 'vo.tum')
        vgt = os.path.join(out, 'vo_gt.tum')
        s = run([exe('vo_offline'), '--bag', bag, '--out', vo, '--gt-out', vgt])
        ate = evaluation.evo_ape(vgt, vo, align=True)
        s.update({'case': 'vo_offline', 'ate_rmse_m': ate['rmse'], 'ate_mean_m': ate['mean']})
        print(json.dumps(s), flush=True)
        rows.insert(0, ('raw VO (vo_offline)', ate['rmse'], ate['mean'],
                        s['features_ms'] + s['vo_ms']))
        print('| method | ATE rmse [m] | ATE mean [m] | ms/frame |')
        print('| --- | --- | --- | --- |')
        for name, rmse, mean, ms in rows:
            print('| %s | %.3f | %.3f | %.0f |' % (name, rmse, mean, ms))


if __name__ == '__main__':
    main()
