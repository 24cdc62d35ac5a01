#!/usr/bin/env python3
"""Builds the UAV CTDE study's table from finished runs: table.md, table.csv and curves.csv in OUT.

usage: table.py GRID OUT   (run.sh calls it; standard library only)
Per row and group: the final 1000-episode greedy return (covey's per-agent definition), the mean
over seeds with a 95% interval over seeds (Student's t), the seeds' values, and the env's episode
metrics (means over seeds). Part (d) adds, per run, the first evaluation during training that
reaches 95% of the improvement from a random team (at the same N) to the run's final return: its
env-steps and training seconds (collection and updates; evaluations excluded).
"""
import csv
import glob
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from study_tables import interval, write_csv, write_text  # noqa: E402

grid, out = sys.argv[1], sys.argv[2]
rows = []
for line in open(grid):
    line = line.strip()
    if not line or line.startswith('#'):
        continue
    rid, part, config, overrides = [x.strip() for x in line.split('|')]
    rows.append((rid, part, config, overrides))


def fmt(m, h=None, digits=2):
    if m is None:
        return ''
    return f'{m:.{digits}f}' + ('' if h is None else f' ± {h:.{digits}f}')


def read_metrics(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def random_return(n):
    path = os.path.join(out, f'random-spread-n{n}.json')
    if not os.path.exists(path):
        return None
    return json.load(open(path))['returns']['agent']['mean']


def spread_agents(overrides):
    for o in overrides.split():
        if o.startswith('env.params.N='):
            return int(o.split('=')[1])
    return 3


table, curves, convergence = [], [], []
for rid, part, config, overrides in rows:
    runs = sorted(glob.glob(os.path.join(out, 'runs', rid + '-s*', 'eval.json')))
    per_group, per_metric, seeds = {}, {}, []
    for path in runs:
        run_dir = os.path.dirname(path)
        seed = run_dir.rsplit('-s', 1)[1]
        seeds.append(seed)
        e = json.load(open(path))
        for g, v in e['groups'].items():
            per_group.setdefault(g, []).append(v['return_mean'])
        for name, v in e['metrics'].items():
            per_metric.setdefault(name, []).append(v['mean'])
        metrics = read_metrics(os.path.join(run_dir, 'metrics.csv'))
        for r in metrics:
            for key, value in r.items():
                if key.startswith('eval_return/') and value != '':
                    curves.append({'row': rid, 'seed': seed, 'env_steps': r['env_steps'], 'train_s': r['wall_s'],
                                   'group': key.split('/', 1)[1], 'eval_return': value})
        if part == 'd' or rid == 'a-maddpg':
            n = spread_agents(overrides)
            base, final = random_return(n), e['groups']['agent']['return_mean']
            reached = None
            if base is not None:
                threshold = base + 0.95 * (final - base)
                for r in metrics:
                    value = r.get('eval_return/agent', '')
                    if value != '' and float(value) >= threshold:
                        reached = (int(float(r['env_steps'])), float(r['wall_s']))
                        break
            convergence.append({'N': n, 'row': rid, 'seed': seed, 'random': base, 'final': final,
                                'env_steps': reached[0] if reached else None, 'train_s': reached[1] if reached else None})
    for g, xs in sorted(per_group.items()):
        m, h = interval(xs)
        table.append({'row': rid, 'part': part, 'config': config, 'overrides': overrides, 'group': g,
                      'seeds': len(xs), 'return': fmt(m, h), 'per_seed': ' / '.join(f'{x:.2f}' for x in xs),
                      'metrics': '; '.join(f'{k} {fmt(statistics.fmean(v))}' for k, v in sorted(per_metric.items()))})

write_csv(out, 'table.csv', ['row', 'part', 'config', 'overrides', 'group', 'seeds', 'return', 'per_seed', 'metrics'],
          table)
write_csv(out, 'curves.csv', ['row', 'seed', 'group', 'env_steps', 'train_s', 'eval_return'], curves)

lines = ['| row | group | seeds | final return (mean ± 95% over seeds) | per seed | episode metrics (means) |',
         '|---|---|---|---|---|---|']
for t in table:
    lines.append(f"| {t['row']} | {t['group']} | {t['seeds']} | {t['return']} | {t['per_seed']} | {t['metrics']} |")
lines += ['', '| N | row | seed | random team | final | env-steps to 95% of the improvement | training s |',
          '|---|---|---|---|---|---|---|']
for c in sorted(convergence, key=lambda c: (c['N'], c['seed'])):
    lines.append(f"| {c['N']} | {c['row']} | {c['seed']} | {fmt(c['random'])} | {fmt(c['final'])} | "
                 f"{'' if c['env_steps'] is None else c['env_steps']} | {fmt(c['train_s'], digits=0)} |")
write_text(out, 'table.md', lines)
