#!/usr/bin/env python3
"""Builds the ARE study's table from finished runs: table.md, table.csv and curves.csv in OUT.

usage: table.py GRID OUT   (run.sh calls it; standard library only)
Per row: the final policy's greedy per-agent return over 1000 episodes at each team size its row
lists (the first is the trained N; eval-N<k>.json of covey eval --param N=k, the policy
unchanged, the same episode seeds at every size as for the random team), with collisions per
episode; the mean over seeds with a 95% interval over seeds (Student's t) and the seeds' values;
a uniform random team's return at each size beside it; the training seconds and env-steps/s
(collection and updates; evaluations excluded). curves.csv holds each run's periodic evaluation
during training (200 episodes every 100k env-steps, as the config says) with its training seconds.
"""
import csv
import glob
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from study_tables import interval_text as fmt, write_csv, write_text  # noqa: E402

grid, out = sys.argv[1], sys.argv[2]
rows = []
for line in open(grid):
    line = line.strip()
    if not line or line.startswith('#'):
        continue
    rid, config, sizes, overrides = [x.strip() for x in line.split('|')]
    rows.append((rid, config, [int(n) for n in sizes.split()], overrides))


def read_metrics(path):
    with open(path) as f:
        return list(csv.DictReader(f))


random = {}
for path in glob.glob(os.path.join(out, 'random-spread-N*.json')):
    n = int(os.path.basename(path)[len('random-spread-N'):-len('.json')])
    random[n] = json.load(open(path))['groups']['agent']['return_mean']

sizes_all = sorted({n for _, _, sizes, _ in rows for n in sizes})
table, curves = [], []
for rid, config, sizes, overrides in rows:
    runs = sorted(glob.glob(os.path.join(out, 'runs', rid + '-s*', 'eval.json')))
    if not runs:
        continue
    seeds, seconds, rates = [], [], []
    returns = {n: [] for n in sizes}
    collisions = {n: [] for n in sizes}
    for path in runs:
        run_dir = os.path.dirname(path)
        seed = run_dir.rsplit('-s', 1)[1]
        seeds.append(seed)
        metrics = read_metrics(os.path.join(run_dir, 'metrics.csv'))
        last = metrics[-1]
        seconds.append(float(last['wall_s']))
        rates.append(float(last['env_steps']) / float(last['wall_s']))
        for n in sizes:
            f = os.path.join(run_dir, f'eval-N{n}.json')
            if not os.path.exists(f):
                continue
            e = json.load(open(f))
            returns[n].append(e['groups']['agent']['return_mean'])
            collisions[n].append(e['metrics']['collisions']['mean'])
        for r in metrics:
            if r.get('eval_return/agent'):
                curves.append({'row': rid, 'seed': seed, 'env_steps': r['env_steps'], 'wall_s': r['wall_s'],
                               'eval_return': r['eval_return/agent']})
    entry = {'row': rid, 'overrides': overrides, 'seeds': ' '.join(seeds),
             'training_s': fmt(seconds, 0), 'env_steps_per_s': fmt(rates, 0)}
    for n in sizes_all:
        entry[f'return_N{n}'] = fmt(returns[n]) if n in returns else ''
        entry[f'seeds_N{n}'] = ' '.join(f'{x:.2f}' for x in returns[n]) if n in returns else ''
        entry[f'collisions_N{n}'] = fmt(collisions[n]) if n in collisions else ''
    table.append(entry)

fields = ['row', 'overrides', 'seeds', 'training_s', 'env_steps_per_s']
for n in sizes_all:
    fields += [f'return_N{n}', f'seeds_N{n}', f'collisions_N{n}']
write_csv(out, 'table.csv', fields, table)
write_csv(out, 'curves.csv', ['row', 'seed', 'env_steps', 'wall_s', 'eval_return'], curves)

lines = ['| row | ' + ' | '.join(f'return at N={n} (collisions)' for n in sizes_all) +
         ' | training s | env-steps/s | seeds |',
         '|---|' + '---|' * len(sizes_all) + '---|---|---|']
for t in table:
    cells = []
    for n in sizes_all:
        cells.append(f"{t[f'return_N{n}']} ({t[f'collisions_N{n}']})" if t[f'return_N{n}'] else '')
    lines.append(f"| {t['row']} | " + ' | '.join(cells) + f" | {t['training_s']} | {t['env_steps_per_s']} | "
                 f"{t['seeds']} |")
lines.append('| random team | ' + ' | '.join(f'{random[n]:.2f}' if n in random else '' for n in sizes_all) +
             ' | | | |')
write_text(out, 'table.md', lines)
