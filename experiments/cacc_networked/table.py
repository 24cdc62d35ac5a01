#!/usr/bin/env python3
"""Builds the study's table from finished runs: table.md, table.csv and curves.csv in OUT.

usage: table.py GRID OUT   (run.sh calls it; standard library only)
Per row: R_bar (mean over seeds of each run's mean over the 50 evaluation seeds, with the std over
seeds), episodes ending in collision (mean over seeds, of 50), mean headway and speed, the greedy
actions' histogram (mean over seeds) and epsilon per episode where the channel is private.
"""
import csv
import glob
import json
import os
import statistics
import sys

grid, out = sys.argv[1], sys.argv[2]
rows = []
for line in open(grid):
    line = line.strip()
    if not line or line.startswith('#'):
        continue
    rid, scenario, vehicles, algo, params = [x.strip() for x in line.split('|')]
    rows.append((rid, scenario, int(vehicles), algo, params))


def fmt(x, digits=1):
    return '' if x is None else f'{x:.{digits}f}'


def mean(xs):
    return statistics.fmean(xs) if xs else None


table = []
curves = []
for rid, scenario, vehicles, algo, params in rows:
    evals = []
    for path in sorted(glob.glob(os.path.join(out, 'runs', rid + '-s*', 'eval.json'))):
        seed = path.split('-s')[-1].split('/')[0]
        e = json.load(open(path))
        evals.append(e)
        with open(os.path.join(os.path.dirname(path), 'metrics.csv')) as f:
            for r in csv.DictReader(f):
                if r.get('eval_r_bar'):
                    curves.append([rid, seed, r['env_steps'], r['eval_r_bar'], r['eval_collision']])
    if not evals:
        table.append([rid, scenario, vehicles, algo, params or 'clean', 0] + [None] * 7)
        continue
    m = lambda k: [e['metrics'][k]['mean'] for e in evals]
    r_bar = m('r_bar')
    hist = [e['action_histogram']['vehicle'] for e in evals]
    hist = [mean([h[a] for h in hist]) for a in range(len(hist[0]))]
    eps = [e['metrics']['comm_epsilon_episode']['mean'] for e in evals if 'comm_epsilon_episode' in e['metrics']]
    table.append([rid, scenario, vehicles, algo, params or 'clean', len(evals), mean(r_bar),
                  statistics.pstdev(r_bar) if len(r_bar) > 1 else 0.0, mean(m('collision')) * 50,
                  mean(m('mean_headway_m')), mean(m('mean_speed_mps')), hist, mean(eps) if eps else None])

for path in sorted(glob.glob(os.path.join(out, 'baseline-*.json'))):
    b = json.load(open(path))
    _, scenario, vehicles, policy = os.path.basename(path)[:-5].split('-')
    mm = b['metrics']
    hist = None if policy == 'random' else [1.0 if a == int(policy) else 0.0 for a in range(4)]
    table.append([f'{scenario}-{vehicles}-{"random" if policy == "random" else "constant" + policy}', scenario,
                  int(vehicles), 'random policy' if policy == 'random' else f'constant action {policy}', 'clean', 1,
                  mm['r_bar']['mean'], 0.0, mm['collision']['mean'] * 50, mm['mean_headway_m']['mean'],
                  mm['mean_speed_mps']['mean'], hist or [0.25] * 4, None])

header = ['row', 'scenario', 'vehicles', 'algorithm', 'channel', 'seeds', 'R_bar', 'R_bar std over seeds',
          'collisions of 50', 'headway m', 'speed m/s', 'greedy actions 0/1/2/3', 'epsilon per episode']
with open(os.path.join(out, 'table.csv.partial'), 'w', newline='') as f:
    w = csv.writer(f)
    w.writerow(header)
    for r in table:
        w.writerow(r[:11] + ['/'.join(fmt(x, 3) for x in r[11]) if r[11] else '', fmt(r[12], 0)])
os.replace(os.path.join(out, 'table.csv.partial'), os.path.join(out, 'table.csv'))
with open(os.path.join(out, 'table.md.partial'), 'w') as f:
    f.write('| ' + ' | '.join(header) + ' |\n|' + '---|' * len(header) + '\n')
    for r in table:
        cells = [r[0], r[1], str(r[2]), r[3], r[4].replace('|', '/'), str(r[5]), fmt(r[6]), fmt(r[7]), fmt(r[8]),
                 fmt(r[9], 2), fmt(r[10], 2), '/'.join(fmt(x, 2) for x in r[11]) if r[11] else '', fmt(r[12], 0)]
        f.write('| ' + ' | '.join(cells) + ' |\n')
os.replace(os.path.join(out, 'table.md.partial'), os.path.join(out, 'table.md'))
with open(os.path.join(out, 'curves.csv.partial'), 'w', newline='') as f:
    w = csv.writer(f)
    w.writerow(['row', 'seed', 'env_steps', 'eval_r_bar', 'eval_collision'])
    w.writerows(curves)
os.replace(os.path.join(out, 'curves.csv.partial'), os.path.join(out, 'curves.csv'))
