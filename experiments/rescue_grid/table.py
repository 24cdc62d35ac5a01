#!/usr/bin/env python3
"""Builds the rescue study's table from finished runs: table.md, table.csv and curves.csv in OUT.

usage: table.py GRID OUT   (run.sh calls it; standard library only)
Per setting, from each seed's episodes.csv (training) and eval.json (the final policy, greedy,
1000 episodes): the first training episode that mapped the whole board (counted from 1) and its
steps; the mean over the training episodes of the per-drone return, of the team's summed return,
of the cells explored and of the exploration rate; the greedy evaluation's convergence rate,
cells explored and steps. Each is the mean over seeds with a 95% Student-t interval over seeds;
a seed that never converged counts in "converged seeds", not in the episode's mean. The random
team of the same setting (run.sh's random-*.json) is beside it. curves.csv holds 25-episode means
of the per-drone and team rewards and of the cells explored, per setting and seed.
"""
import csv
import glob
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from study_tables import interval_text as fmt, write_csv, write_text  # noqa: E402

BLOCK = 25

grid, out = sys.argv[1], sys.argv[2]
settings = []
for line in open(grid):
    line = line.strip()
    if not line or line.startswith('#'):
        continue
    sid, agents, share, overrides = [x.strip() for x in line.split('|')]
    settings.append((sid, int(agents), share))


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


table, curves = [], []
for sid, agents, share in settings:
    runs = sorted(glob.glob(os.path.join(out, 'runs', sid + '-s*', 'eval.json')))
    col = {k: [] for k in ['first', 'first_steps', 'reward', 'team', 'cells', 'rate', 'eval_converged', 'eval_cells',
                           'eval_steps', 'eval_rate', 'episodes']}
    seeds, firsts = [], []
    for path in runs:
        run_dir = os.path.dirname(path)
        seed = run_dir.rsplit('-s', 1)[1]
        seeds.append(seed)
        episodes = read_csv(os.path.join(run_dir, 'episodes.csv'))
        col['episodes'].append(len(episodes))
        first = next((r for r in episodes if float(r['converged']) == 1.0), None)
        firsts.append(str(int(first['episode']) + 1) if first else 'never')
        if first:
            col['first'].append(int(first['episode']) + 1)
            col['first_steps'].append(float(first['steps']))
        col['reward'].append(statistics.fmean(float(r['return/uav']) for r in episodes))
        col['team'].append(statistics.fmean(float(r['team_return_sum']) for r in episodes))
        col['cells'].append(statistics.fmean(float(r['cells_explored']) for r in episodes))
        col['rate'].append(statistics.fmean(float(r['exploration_rate']) for r in episodes))
        e = json.load(open(path))
        col['eval_converged'].append(e['metrics']['converged']['mean'])
        col['eval_cells'].append(e['metrics']['cells_explored']['mean'])
        col['eval_steps'].append(e['metrics']['steps']['mean'])
        col['eval_rate'].append(e['metrics']['exploration_rate']['mean'])
        for start in range(0, len(episodes) - BLOCK + 1, BLOCK):
            block = episodes[start:start + BLOCK]
            curves.append({'setting': sid, 'seed': seed, 'episode': start + BLOCK,
                           'reward': f"{statistics.fmean(float(r['return/uav']) for r in block):.4f}",
                           'team_reward_sum': f"{statistics.fmean(float(r['team_return_sum']) for r in block):.4f}",
                           'cells_explored': f"{statistics.fmean(float(r['cells_explored']) for r in block):.4f}"})
    random_path = os.path.join(out, f'random-n{agents}-share-{share}.json')
    random_cells = random_rate = ''
    if os.path.exists(random_path):
        r = json.load(open(random_path))
        cells = r['metrics']['cells_explored']
        half = 1.96 * cells['std'] / math.sqrt(r['episodes'])
        random_cells = f"{cells['mean']:.2f} ± {half:.2f}"
        random_rate = f"{r['metrics']['exploration_rate']['mean']:.3f}"
    table.append({
        'setting': sid, 'agents': agents, 'share_maps': share, 'seeds': len(seeds),
        'converged_seeds': f"{len(col['first'])}/{len(seeds)}", 'first_convergence': fmt(col['first'], 0),
        'first_per_seed': ' / '.join(firsts), 'first_steps': fmt(col['first_steps'], 1),
        'train_reward': fmt(col['reward']), 'train_team_reward_sum': fmt(col['team']),
        'train_cells': fmt(col['cells']), 'train_rate': fmt(col['rate'], 3),
        'eval_converged': fmt(col['eval_converged'], 3), 'eval_cells': fmt(col['eval_cells']),
        'eval_steps': fmt(col['eval_steps'], 1), 'eval_rate': fmt(col['eval_rate'], 3),
        'random_cells': random_cells, 'random_rate': random_rate,
        'episodes': ' / '.join(str(n) for n in col['episodes'])})

fields = list(table[0].keys()) if table else ['setting']
write_csv(out, 'table.csv', fields, table)
write_csv(out, 'curves.csv', ['setting', 'seed', 'episode', 'reward', 'team_reward_sum', 'cells_explored'], curves)

lines = ['Training (means over the training episodes; mean ± 95% over seeds):', '',
         '| setting | drones | shared maps | seeds | converged seeds | first convergence (episode) | per seed | '
         'its steps | reward per drone | team reward sum | cells explored | exploration rate |',
         '|---|---|---|---|---|---|---|---|---|---|---|---|']
for t in table:
    lines.append(f"| {t['setting']} | {t['agents']} | {t['share_maps']} | {t['seeds']} | {t['converged_seeds']} | "
                 f"{t['first_convergence']} | {t['first_per_seed']} | {t['first_steps']} | {t['train_reward']} | "
                 f"{t['train_team_reward_sum']} | {t['train_cells']} | {t['train_rate']} |")
lines += ['', 'The final policy, greedy, 1000 episodes (mean ± 95% over seeds), beside a random team '
          '(1000 episodes, ± 95% over episodes):', '',
          '| setting | convergence rate | cells explored | exploration rate | steps | random: cells explored | '
          'random: exploration rate |',
          '|---|---|---|---|---|---|---|']
for t in table:
    lines.append(f"| {t['setting']} | {t['eval_converged']} | {t['eval_cells']} | {t['eval_rate']} | "
                 f"{t['eval_steps']} | {t['random_cells']} | {t['random_rate']} |")
write_text(out, 'table.md', lines)
