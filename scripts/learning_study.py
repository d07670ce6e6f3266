"""The learning study's table: each body's distance before and after 300 tries, its size and
actuated hinges, and the period learned; Wilcoxon signed-rank per group, and the generative
against direct gap before and after (Mann-Whitney)."""
import csv, json, re, subprocess, sys, pathlib
from scipy.stats import wilcoxon, mannwhitneyu, spearmanr
from statistics import median

root = pathlib.Path('.')
exe = 'watchmaker'
rows = []
for line in subprocess.run(['bash', 'scripts/learning_study_jobs.sh'], capture_output=True, text=True).stdout.splitlines():
    label, genome = line.split()
    learned = root / label / 'learned.ron'
    if not learned.exists():
        continue
    text = learned.read_text()
    m = re.search(r'learned: Some\("([^"]*)"\)', text)
    summary = m.group(1) if m else ''
    nums = re.search(r'before ([0-9.]+) m, after ([0-9.]+) m', summary)
    period = float(re.search(r'period_s: ([0-9.e+-]+)', text).group(1))
    hinges = text.count('amplitude:')
    plan = json.loads(subprocess.run([exe, 'develop', genome, '--json'], capture_output=True, text=True).stdout)
    blocks = len(plan['blocks'] if 'blocks' in plan else plan['body']['blocks'])
    curve = list(csv.DictReader(open(root / label / 'learning.csv')))
    best = [float(c['best']) for c in curve]
    # The tries after which the best first came within 5% of the final best.
    near = next(int(c['evaluations']) for c, b in zip(curve, best) if b >= 0.95 * best[-1])
    rows.append(dict(label=label, group=label.split('/')[0], blocks=blocks, hinges=hinges,
                     before=float(nums.group(1)), after=float(nums.group(2)), period=period,
                     tries=int(curve[-1]['evaluations']), near=near))
w = csv.writer(sys.stdout)
w.writerow(['body', 'blocks', 'actuated hinges', 'before m', 'after m', 'gain m', 'period s', 'tries',
            'tries to 95% of the final best'])
for r in rows:
    w.writerow([r['label'], r['blocks'], r['hinges'], f"{r['before']:.3f}", f"{r['after']:.3f}",
                f"{r['after'] - r['before']:.3f}", f"{r['period']:.2f}", r['tries'], r['near']])
print()
for g in sorted({r['group'] for r in rows}) + ['all']:
    rs = [r for r in rows if g in (r['group'], 'all')]
    b, a = [r['before'] for r in rs], [r['after'] for r in rs]
    p = wilcoxon(a, b).pvalue if len(rs) >= 5 else float('nan')
    print(f"{g}: n={len(rs)} median before {median(b):.3f} after {median(a):.3f} "
          f"median ratio {median([x / max(y, 1e-9) for x, y in zip(a, b)]):.2f} Wilcoxon p={p:.4g} "
          f"median period {median([r['period'] for r in rs]):.2f} s")
if len(rows) >= 5:
    ratio = [r['after'] / max(r['before'], 1e-9) for r in rows]
    for key in ['blocks', 'hinges']:
        rho = spearmanr([r[key] for r in rows], ratio)
        print(f"gain ratio against {key}: Spearman rho {rho.statistic:.2f}, p={rho.pvalue:.3g}")
gen = [r for r in rows if r['group'] == 'grn-20']
dire = [r for r in rows if r['group'] == 'direct-20']
if len(gen) >= 3 and len(dire) >= 3:
    for when in ['before', 'after']:
        x, y = [r[when] for r in gen], [r[when] for r in dire]
        u = mannwhitneyu(x, y, alternative='two-sided')
        print(f"generative vs direct {when}: medians {median(x):.3f} / {median(y):.3f}, "
              f"gap {median(x) - median(y):.3f} m, p={u.pvalue:.4g}, A12={u.statistic / (len(x) * len(y)):.2f}")

# With a file name, the figure: each learning's best so far against its tries, by group.
if len(sys.argv) > 1:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    colours = {'grn-20': 'tab:blue', 'direct-20': 'tab:orange', 'farthest': 'tab:green'}
    names = {'grn-20': 'generative, 20 modules', 'direct-20': 'direct, 20 modules', 'farthest': 'farthest-pick lineage'}
    fig, ax = plt.subplots(figsize=(7, 4))
    for r in rows:
        curve = list(csv.DictReader(open(root / r['label'] / 'learning.csv')))
        ax.plot([int(c['evaluations']) for c in curve], [float(c['best']) for c in curve],
                color=colours[r['group']], label=names[r['group']], alpha=0.8)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys())
    ax.set_xlabel('tries')
    ax.set_ylabel('best distance so far (m)')
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=90)
