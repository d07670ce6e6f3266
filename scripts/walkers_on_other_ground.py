"""Walkers on other ground: each flat best's distance on flat, and the share of it kept on steps and
rough, and its push, by group (controller or encoding)."""
import json, re, collections
from statistics import median
rows = collections.defaultdict(dict)
for line in open('scores.jsonl'):
    d = json.loads(line)
    path, task = d['key'].rsplit(' ', 1)
    rows[path][task] = d['fitness']
groups = collections.defaultdict(list)
for path, t in rows.items():
    if len(t) < 4:
        continue
    m = re.search(r'study/(flat|gvd)/([a-z]+(?:-\d+)?)/run-(\d+)', path)
    study, group, k = m.groups()
    label = {'flat': f'flat study, {group}', 'gvd': f"20 modules, {'generative' if group.startswith('grn') else 'direct'}"}[study]
    flat = t['flat']['distance']
    groups[label].append(dict(k=int(k), flat=flat, steps=t['steps']['distance'], rough=t['rough']['distance'],
                              push=t['push'].get('push', 0.0), walk_push=t['push']['distance']))
print('| bests | n | flat m (median) | steps kept | rough kept | push m | distance kept beside the ball |')
print('|---|---|---|---|---|---|---|')
for label, rs in sorted(groups.items()):
    kept = lambda key: median([r[key] / r['flat'] if r['flat'] > 0 else 0 for r in rs])
    print(f"| {label} | {len(rs)} | {median([r['flat'] for r in rs]):.2f} | {kept('steps'):.2f} | {kept('rough'):.2f} | "
          f"{median([r['push'] for r in rs]):.3f} | {kept('walk_push'):.2f} |")
print()
for label, rs in sorted(groups.items()):
    for r in sorted(rs, key=lambda r: r['k']):
        print(label, r['k'], f"{r['flat']:.3f} {r['steps']:.3f} {r['rough']:.3f} push {r['push']:.3f} walk {r['walk_push']:.3f}")

import sys
if len(sys.argv) > 1:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    order = sorted(groups)
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), sharey=False)
    for ax, (key, title) in zip(axes, [('steps', 'steps'), ('rough', 'rough ground'), ('push', 'push: the ball (m)')]):
        for i, label in enumerate(order):
            rs = groups[label]
            ys = [r[key] / r['flat'] if key != 'push' else r['push'] for r in rs]
            ax.scatter([i] * len(ys), ys, alpha=0.7)
        ax.set_xticks(range(len(order)))
        ax.set_xticklabels([l.replace('flat study, ', '').replace('20 modules, ', '20 mod. ') for l in order], rotation=30, ha='right')
        ax.set_title(title if key == 'push' else f'{title}: share of the flat distance kept')
        if key != 'push':
            ax.axhline(1.0, color='grey', lw=0.8)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=90)
