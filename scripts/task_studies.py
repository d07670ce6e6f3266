"""The task studies' tables and figures, from the runs under study/ (study/<task>/<controller>/run-<k>/):
sensing, grn and sine on flat, rough and steps, and the four controllers on push. Only finished runs
(those with best.ron) count, so it can be run while the others go on.

    python3 scripts/task_studies.py [study] [figures-prefix] [--runs N]

prints `watchmaker compare` at 25/50/100% for each pair, as markdown rows, and with a prefix draws
PREFIX-sensing.png (median best so far on each arena, interquartile bands) and PREFIX-push.png;
with --runs N, only runs 0 to N - 1 of each group off flat ground count (the flat study is complete)."""
import argparse, csv, json, pathlib, subprocess, tempfile
from statistics import median

parser = argparse.ArgumentParser()
parser.add_argument('study', nargs='?', default='study')
parser.add_argument('prefix', nargs='?')
parser.add_argument('--runs', type=int)
args = parser.parse_args()
root, prefix = pathlib.Path(args.study), args.prefix
exe = 'watchmaker'
scratch = pathlib.Path(tempfile.mkdtemp())


def finished(task, controller):
    """A folder of links to the group's finished runs, as compare reads a folder of runs."""
    folder = scratch / task / controller
    if folder.exists():
        return folder
    folder.mkdir(parents=True)
    for run in sorted((root / task / controller).glob('run-*')):
        if (run / 'best.ron').exists() and (args.runs is None or task == 'flat' or int(run.name[4:]) < args.runs):
            (folder / run.name).symlink_to(run.resolve())
    return folder


def compare_rows(task, a, b):
    fa, fb = finished(task, a), finished(task, b)
    if len(list(fa.iterdir())) < 2 or len(list(fb.iterdir())) < 2:
        return
    out = subprocess.run([exe, 'compare', str(fa), str(fb), '--json'], capture_output=True, text=True)
    for c in json.loads(out.stdout)['checkpoints']:
        side = lambda s: f"{s['median']:.3f} [{s['p25']:.3f}, {s['p75']:.3f}] m"
        p = f"**{c['p']:.3f}**" if c['p'] < 0.05 else f"{c['p']:.3f}"
        print(f"| {task}: {a} (A, n = {c['a']['n']}) vs {b} (B, n = {c['b']['n']}) | {c['evaluations']} | "
              f"{side(c['a'])} | {side(c['b'])} | {c['u']:.1f} | {p} | {c['a12']:.2f} |")


def curves(task, controller):
    runs = [list(csv.DictReader(open(r / 'evolution.csv'))) for r in sorted(finished(task, controller).iterdir())]
    if not runs:
        return None
    n = min(len(r) for r in runs)
    xs = [int(runs[0][i]['evaluations']) for i in range(n)]
    at = lambda i: sorted(float(r[i]['best']) for r in runs)
    def q(v, f):  # linear between ranks, as compare's quartiles
        x = f * (len(v) - 1)
        i = min(int(x), len(v) - 2) if len(v) > 1 else 0
        return v[i] + (v[i + 1] - v[i]) * (x - i) if len(v) > 1 else v[0]
    return xs, [median(at(i)) for i in range(n)], [q(at(i), 0.25) for i in range(n)], [q(at(i), 0.75) for i in range(n)], len(runs)


print('| comparison | evaluations | A: median [p25, p75] | B: median [p25, p75] | U | p | A12 |')
print('|---|---|---|---|---|---|---|')
for task in ['flat', 'rough', 'steps']:
    for a, b in [('sensing', 'grn'), ('grn', 'sine'), ('sensing', 'sine')]:
        compare_rows(task, a, b)
pushers = ['oscillator', 'grn', 'sine', 'sensing']
for i, a in enumerate(pushers):
    for b in pushers[i + 1:]:
        compare_rows('push', a, b)
print()
for task, controllers in [('flat', ['sensing', 'grn', 'sine']), ('rough', ['sensing', 'grn', 'sine']),
                          ('steps', ['sensing', 'grn', 'sine']), ('push', pushers)]:
    for c in controllers:
        bests = [float(list(csv.DictReader(open(r / 'evolution.csv')))[-1]['best'])
                 for r in sorted(finished(task, c).iterdir())]
        print(task, c, len(bests), ' '.join(f'{b:.3f}' for b in bests))

# Does a good pusher also walk? Each push best dropped once on push and once on flat ground, as
# evolve scores a drop (15 s after the 5 s settle), with when its ball first went faster than
# 0.5 m/s and how fast it still rolled in the last second.
def dropped(best, task):
    out = subprocess.run([exe, 'control', str(best), '--sim', '--seconds', '15', '--task', task, '--json'],
                         capture_output=True, text=True)
    return json.loads(out.stdout)


def speeds(run):
    ball, dt = run['ball_m'], 1.0 / run['tick_hz']
    return [((b[0] - a[0]) ** 2 + (b[2] - a[2]) ** 2) ** 0.5 / dt for a, b in zip(ball, ball[1:])]


walkers = []
for c in pushers:
    for run in sorted(finished('push', c).iterdir()):
        push, flat = dropped(run / 'best.ron', 'push'), dropped(run / 'best.ron', 'flat')
        v = speeds(push)
        fast = next((i for i, x in enumerate(v) if x > 0.5), None)
        kick = f"{push['start_s'] + fast / push['tick_hz']:.2f} s" if fast is not None else 'never'
        last = v[-push['tick_hz']:]
        size = list(csv.DictReader(open(run / 'evolution.csv')))[-1]['best_size']
        walkers.append((c, run.name, push['fitness']['push'], flat['fitness']['distance']))
        print(f"pusher {c} {run.name}: {size} blocks, ball {push['fitness']['push']:.3f} m, "
              f"own distance beside it {push['fitness']['distance']:.3f} m, on flat {flat['fitness']['distance']:.3f} m, "
              f"ball past 0.5 m/s at {kick}, {sum(last) / len(last):.2f} m/s in the last second")
if len(walkers) >= 5:
    from scipy.stats import spearmanr
    rho = spearmanr([w[2] for w in walkers], [w[3] for w in walkers])
    print(f"ball against flat distance over {len(walkers)} pushers: Spearman rho {rho.statistic:.2f}, p={rho.pvalue:.3g}")

if prefix:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    colours = {'sensing': 'tab:red', 'grn': 'tab:green', 'sine': 'tab:purple', 'oscillator': 'tab:grey'}
    for name, panels in [('sensing', [('flat', 'flat ground'), ('rough', 'rough ground'), ('steps', 'steps')]),
                         ('push', [('push', 'push: how far the ball went')])]:
        fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels) + 1, 3.8), squeeze=False)
        for ax, (task, title) in zip(axes[0], panels):
            for c in (pushers if task == 'push' else ['sensing', 'grn', 'sine']):
                got = curves(task, c)
                if got is None:
                    continue
                xs, mid, lo, hi, n = got
                ax.plot(xs, mid, color=colours[c], label=f'{c} (n = {n})')
                ax.fill_between(xs, lo, hi, color=colours[c], alpha=0.15)
            ax.set_title(title)
            ax.set_xlabel('evaluations')
            ax.set_ylabel('best so far (m)')
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(f'{prefix}-{name}.png', dpi=90)
