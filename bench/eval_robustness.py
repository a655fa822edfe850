#!/usr/bin/python3
"""`make eval-robustness` (issue #10): 5 seeded random paths of >= 50 m in `office` and
`office_sparse`, each recorded once (sim_record, 5 Hz, 0.4 m/s, 30 deg/s turns, wheel odometry
with a random walk and 1 % / 2 % systematic errors) and run through the offline tools (the
nodelets' own front-end classes) with and without the wheel-odometry bridge, same bag:
  VO (vo_offline): aligned ATE as % of the distance (target <= 1 % with the bridge)
  sigma-SLAM (slam_offline, 100 particles): aligned ATE (target <= 0.15 m); in office_sparse
    also the standard proposal (the mixture / standard / VO table, item 6)
  sigma-MCL (mcl_offline, global start, truth map of a mapping tour: a panorama per room and
    the curated loop both ways, robustness.MAP_TOUR): frame within 0.2 m / 6 deg (target <= 35)
    and the longest run beyond that afterwards (target <= 30). Rows measured with another map
    (the curated loop alone, before) stay in the file but are ignored (re-measured).
Results: one JSON object per run appended to out/robustness.jsonl (re-running skips the runs
already there; --fresh starts over), then out/robustness.md (the tables), also written
between the markers of docs/robustness.md.

  bench/eval_robustness.py [--seeds 1,2,3,4,5] [--worlds office,office_sparse] [--length 50]
      [--fresh] [--render-only] [--particles 100] [--runs vo,slam,slam_standard,mcl]
      [--map-cache DIR (default out/robustness_maps: the truth maps are built once)]
      [--bags DIR (<world>_<seed>.bag: recorded there when missing, reused and kept)]
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from sigma_robot import robustness as rb  # noqa: E402

OUT = os.path.join(rb.REPO, 'out')
JSONL = os.path.join(OUT, 'robustness.jsonl')
DOC = os.path.join(rb.REPO, 'docs', 'robustness.md')
BEGIN, END = '<!-- random-path table: begin (make eval-robustness) -->', \
    '<!-- random-path table: end -->'


def load():
    rows = {}
    if os.path.exists(JSONL):
        for line in open(JSONL):
            if line.strip():
                r = json.loads(line)
                if r['run'].startswith('mcl_') and r.get('map_tour') != rb.MAP_TOUR:
                    continue  # measured in another map: re-measured
                rows[(r['world'], r['seed'], r['run'])] = r
    return rows


def append(row):
    with open(JSONL, 'a') as f:
        f.write(json.dumps(row, sort_keys=True) + '\n')


def runs(world):
    out = [('vo', True), ('vo', False), ('slam', True), ('slam', False), ('mcl', True),
           ('mcl', False)]
    if world == 'office_sparse':
        out.append(('slam_standard', True))
    return out


def evaluate(args, rows):
    os.makedirs(OUT, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix='eval_robustness_')
    try:
        for world in args.worlds:
            map_dir = None
            for seed in args.seeds:
                todo = [(k, w) for k, w in runs(world)
                        if (k in args.runs or '%s_%s' % (k, 'wheel' if w else 'vo_only') in args.runs) and
                        (world, seed, '%s_%s' % (k, 'wheel' if w else 'vo_only')) not in rows]
                if not todo:
                    continue
                path = os.path.join(tmp, '%s_%d.csv' % (world, seed))
                p = rb.make_path(world, seed, args.length, path)
                bag = os.path.join(args.bags or tmp, '%s_%d.bag' % (world, seed))
                kept = bool(args.bags)  # --bags: recorded there once, reused and kept
                if not os.path.exists(bag):
                    try:
                        rb.record(world, path, bag, seed)
                    except AssertionError as e:  # e.g. the robot got stuck: say so, go on
                        print('%s seed %d: recording failed, skipped: %s' % (world, seed, e),
                              file=sys.stderr, flush=True)
                        continue
                for kind, wheel in todo:
                    tag = '%s_%s' % (kind, 'wheel' if wheel else 'vo_only')
                    if kind == 'vo':
                        res = rb.vo(bag, tmp, tag, wheel=wheel)
                    elif kind == 'slam':
                        res = rb.slam(bag, tmp, tag, wheel=wheel, particles=args.particles)
                    elif kind == 'slam_standard':
                        res = rb.slam(bag, tmp, tag, wheel=wheel, particles=args.particles,
                                      proposal='standard')
                    else:
                        if map_dir is None:
                            os.makedirs(args.map_cache, exist_ok=True)
                            map_dir = rb.build_map(world, args.map_cache)
                        res = rb.mcl(bag, map_dir, tmp, tag, wheel=wheel)
                    res.pop('log', None)
                    row = {'world': world, 'seed': seed, 'run': tag, 'path_m': p['length_m'],
                           'door_crossings': p['door_crossings'],
                           'near_wall_goals': p['near_wall_goals']}
                    row.update(res)
                    append(row)
                    rows[(world, seed, tag)] = row
                    print(json.dumps(row, sort_keys=True), flush=True)
                if not kept:
                    os.remove(bag)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def fmt(v, f='%.3f'):
    return '—' if v is None else f % v


def render(rows):
    lines = ['| world | seed | path m | VO ATE % (bridge / VO only) | VO frames bridged | '
             'σSLAM ATE m (bridge / VO only) | σMCL converged frame (bridge / VO only) | '
             'σMCL longest lost run (bridge / VO only) |', '|' + '---|' * 8]
    worlds = sorted({k[0] for k in rows})
    for world in worlds:
        for seed in sorted({k[1] for k in rows if k[0] == world}):
            g = lambda run: rows.get((world, seed, run), {})  # noqa: E731
            vw, vn, sw, sn, mw, mn = (g('vo_wheel'), g('vo_vo_only'), g('slam_wheel'),
                                      g('slam_vo_only'), g('mcl_wheel'), g('mcl_vo_only'))
            path_m = (vw or vn or sw or mw).get('path_m')
            lines.append('| %s | %d | %s | %s / %s | %s | %s / %s | %s / %s | %s / %s |' % (
                world, seed, fmt(path_m, '%.1f'), fmt(vw.get('drift_pct'), '%.2f'),
                fmt(vn.get('drift_pct'), '%.2f'),
                fmt(vw.get('sources', {}).get('wheel'), '%d') if vw else '—',
                fmt(sw.get('ate')), fmt(sn.get('ate')),
                fmt(mw.get('converged_frame'), '%d'), fmt(mn.get('converged_frame'), '%d'),
                fmt(mw.get('lost_max'), '%d'), fmt(mn.get('lost_max'), '%d')))
    lines += ['', '**Mixture vs standard vs VO** (office_sparse, same bags, wheel bridge on, '
              '100 particles):', '',
              '| seed | VO ATE m | σSLAM standard ATE m | σSLAM mixture ATE m | mixture frames |',
              '|---|---|---|---|---|']
    for seed in sorted({k[1] for k in rows if k[0] == 'office_sparse'}):
        g = lambda run: rows.get(('office_sparse', seed, run), {})  # noqa: E731
        lines.append('| %d | %s | %s | %s | %s |' % (
            seed, fmt(g('vo_wheel').get('ate')), fmt(g('slam_standard_wheel').get('ate')),
            fmt(g('slam_wheel').get('ate')), fmt(g('slam_wheel').get('mixture_frames'), '%d')))
    table = '\n'.join(lines) + '\n'
    with open(os.path.join(OUT, 'robustness.md'), 'w') as f:
        f.write(table)
    if os.path.exists(DOC):
        doc = open(DOC).read()
        if BEGIN in doc and END in doc:
            doc = doc[:doc.index(BEGIN) + len(BEGIN)] + '\n' + table + doc[doc.index(END):]
            tmp = DOC + '.tmp'
            with open(tmp, 'w') as f:
                f.write(doc)
            os.replace(tmp, DOC)
    print(table)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', default='1,2,3,4,5')
    ap.add_argument('--worlds', default='office,office_sparse')
    ap.add_argument('--length', type=float, default=50)
    ap.add_argument('--particles', type=int, default=100)
    ap.add_argument('--fresh', action='store_true')
    ap.add_argument('--render-only', action='store_true')
    ap.add_argument('--runs', default='vo,slam,slam_standard,mcl',
                    help='which tools to run (e.g. mcl: only the sigma-MCL rows), or single runs '
                    '(e.g. vo_wheel,slam_wheel: only the columns with the bridge)')
    ap.add_argument('--map-cache', default=os.path.join(OUT, 'robustness_maps'))
    ap.add_argument('--bags', help='folder of the bags (<world>_<seed>.bag, same path and '
                    'seed): recorded there when missing, reused and kept')
    args = ap.parse_args()
    args.seeds = [int(s) for s in args.seeds.split(',')]
    args.worlds = args.worlds.split(',')
    args.runs = args.runs.split(',')
    if args.fresh and os.path.exists(JSONL):
        os.remove(JSONL)
    rows = load()
    if not args.render_only:
        evaluate(args, rows)
    render(rows)


if __name__ == '__main__':
    main()
