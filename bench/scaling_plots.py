#!/usr/bin/python3
"""Scaling curves of the front end and the filters (issue 16), as matplotlib PNGs.

  bench/scaling_plots.py [--full] [--out-dir docs] [--jsonl FILE]

Runs the benches (devel space sourced, or the binaries found beside this checkout) and plots
per-stage time, each with the baseline the bench measured in the same run:
  perf_image_size.png  features_bench --stages-only, 320x240 -> 1241x376: detect, describe,
                       the matcher's extraction (left + right) and stereo matching, against
                       OpenCV's cv::SIFT::detectAndCompute on the same left image;
  perf_particles.png   slam_filter_bench and mcl_bench, 100 -> 5,000 particles: stages on
                       all cores, and the whole update on one thread;
  perf_landmarks.png   mcl_bench, 1k -> 100k map landmarks (500 particles): the kd-tree
                       correspondences against OpenCV's FlannBasedMatcher on the same map.
Every bench line is printed (JSON) and appended to --jsonl when given. The default sizes keep
`make bench` short (about 3 minutes on an idle 2-core machine); --full uses more points and
frames.
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))


def exe(name):
    for d in os.environ.get('CMAKE_PREFIX_PATH', '').split(':') + [os.path.join(ROOT, '.ws', 'devel')]:
        p = os.path.join(d, 'lib', 'sigma_robot', name)
        if d and os.access(p, os.X_OK):
            return p
    sys.exit('scaling_plots: %s not built (make build)' % name)


def run(args, log):
    print('scaling_plots: ' + ' '.join([os.path.basename(args[0])] + args[1:]), file=sys.stderr,
          flush=True)
    out = subprocess.run(['nice', '-n', '5'] + args, check=True, stdout=subprocess.PIPE,
                         universal_newlines=True).stdout
    rows = []
    for line in out.splitlines():
        if line.startswith('{'):
            rows.append(json.loads(line))
            print(line, flush=True)
            if log:
                log.write(line + '\n')
    return rows


def stage(rows, key, name):
    return [r[key].get(name, 0.0) for r in rows]


def style(ax, xlabel, ylabel, log=True, fontsize=8):
    """The axes of every plot here: log-log (unless log=False), grid, legend."""
    if log:
        ax.set_xscale('log')
        ax.set_yscale('log')
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which='both' if log else 'major')
    ax.legend(fontsize=fontsize)


def save(fig, out_dir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--full', action='store_true')
    ap.add_argument('--out-dir', default=os.path.join(ROOT, 'docs'))
    ap.add_argument('--jsonl')
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    log = open(a.jsonl, 'a') if a.jsonl else None
    full = a.full
    sizes = ('320x240,480x360,640x480,800x450,1024x376,1241x376' if full
             else '320x240,640x480,1241x376')
    particles = '100,250,500,1000,2000,5000' if full else '100,500,2000,5000'
    landmarks = '1000,3000,10000,30000,100000' if full else '1000,10000,100000'

    # --- image size ---
    img = run([exe('features_bench'), '--stages-only', '--frames', '10' if full else '4',
               '--sizes', sizes], log)
    px = [r['width'] * r['height'] / 1e3 for r in img]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(px, [r['opencv_sift_ms'] for r in img], 'k--o',
            label='baseline: cv::SIFT::detectAndCompute, left image')
    ax.plot(px, [r['detect_ms'] for r in img], '-^', label='detect (left, cv::SIFT::detect)')
    ax.plot(px, [r['describe_ms'] for r in img], '-v', label='describe (left, cv::SIFT::compute)')
    ax.plot(px, [r['extract_ms'] for r in img], '-s', label='matcher: extract left + right')
    ax.plot(px, [r['stereo_match_ms'] for r in img], '-d', label='matcher: stereo match')
    ax.plot(px, [r['ms_per_frame'] for r in img], '-o', lw=2, label='matcher: total')
    for r, x in zip(img, px):
        ax.annotate('%dx%d' % (r['width'], r['height']), (x, r['ms_per_frame']), fontsize=7,
                    textcoords='offset points', xytext=(3, 4))
    ax.set_title('SIFT stereo front end vs image size (aloe pair, same run)')
    style(ax, 'image size [kpixel] (keypoint budget 600 per 320x240)',
          'ms per stereo pair (wall)', log=False)
    save(fig, a.out_dir, 'perf_image_size.png')

    # --- particles ---
    slam = run([exe('slam_filter_bench'), '--frames', '60' if full else '25', '--particles',
                particles], log)
    mcl = run([exe('mcl_bench'), '30' if full else '12', '1', '--particles', particles], log)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    n = [r['particles'] for r in slam]
    ax = axs[0]
    for s in ('associate', 'proposal', 'weights', 'resample', 'map_update'):
        ax.plot(n, stage(slam, 'stages_ms', s), '-o', label=s)
    ax.plot(n, [r['ms_per_frame_mean'] for r in slam], 'k-o', lw=2, label='total (all cores)')
    ax.plot(n, [r['ms_per_frame_1_thread'] for r in slam], 'k--', label='baseline: total, 1 thread')
    ax.set_title('σSLAM filter per frame (synthetic room, ~250 features)')
    n = [r['particles'] for r in mcl]
    ax = axs[1]
    for s in ('correspondences', 'dual_proposal', 'proposal', 'weights', 'resample', 'estimate'):
        ax.plot(n, stage(mcl, 'stages_ms', s), '-o', label=s)
    ax.plot(n, [r['ms_per_update_mean'] for r in mcl], 'k-o', lw=2, label='total (all cores)')
    ax.plot(n, [r['ms_per_update_1_thread'] for r in mcl], 'k--', label='baseline: total, 1 thread')
    ax.set_title('σMCL update (15k-landmark map, ~280 features)')
    for ax in axs:
        style(ax, 'particles', 'ms (wall)', fontsize=7)
    save(fig, a.out_dir, 'perf_particles.png')

    # --- landmarks ---
    lm = run([exe('mcl_bench'), '20' if full else '8', '1', '--particles', '500', '--landmarks',
              landmarks], log)
    L = [r['map_landmarks'] for r in lm]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(L, [r['ms_correspondences'] for r in lm], '-o', label='σMCL correspondences (kd-tree)')
    ax.plot(L, [r['opencv_flann_ms'] for r in lm], 'k--o',
            label='baseline: cv::FlannBasedMatcher knn, same map')
    ax.plot(L, [r['ms_per_update_mean'] for r in lm], '-s', label='σMCL whole update, 500 particles')
    ax.set_title('σMCL vs map size (synthetic room, same run)')
    style(ax, 'map landmarks', 'ms per frame (wall)')
    save(fig, a.out_dir, 'perf_landmarks.png')
    print('scaling_plots: wrote perf_image_size.png, perf_particles.png, perf_landmarks.png '
          'to ' + a.out_dir, file=sys.stderr)


if __name__ == '__main__':
    main()
