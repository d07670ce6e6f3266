//! Two groups of evolution runs compared as seeds/002 and seeds/003 compare them: at each
//! checkpoint of evaluations, each run's best fitness so far; per group n, median and
//! quartiles; the two-sided Mann-Whitney U test as SciPy's `mannwhitneyu(method="auto")`
//! computes it, and the Vargha-Delaney A12.

use super::search::quantile;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One run's curve: (evaluations so far, best fitness) after each generation.
pub type Curve = Vec<(u64, f64)>;

#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("{0}: no run-<k>/evolution.csv in it")]
    NoRuns(String),
    #[error("{path}: {problem}")]
    Csv { path: String, problem: String },
    #[error("{0}: cannot read the folder: {1}")]
    Folder(String, std::io::Error),
}

/// Every `run-<k>/evolution.csv` below `dir`, by k.
pub fn read_group(dir: &Path) -> Result<Vec<Curve>, CompareError> {
    let shown = || dir.display().to_string();
    let runs: Vec<PathBuf> = runs_in(dir)
        .map_err(|e| CompareError::Folder(shown(), e))?
        .into_iter()
        .map(|run| run.join(super::run_folder::CURVE_FILE))
        .filter(|p| p.is_file())
        .collect();
    if runs.is_empty() {
        return Err(CompareError::NoRuns(shown()));
    }
    runs.iter().map(|p| read_curve(p)).collect()
}

/// The `run-<k>` folders of `dir`, by k.
fn runs_in(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut runs: Vec<(u64, PathBuf)> = std::fs::read_dir(dir)?
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let k = name.strip_prefix("run-")?.parse::<u64>().ok()?;
            Some((k, e.path()))
        })
        .collect();
    runs.sort();
    Ok(runs.into_iter().map(|(_, p)| p).collect())
}

/// What the runs of `dir` selected for, as the session of its first run records it; none
/// when that cannot be read (a folder of curves alone).
pub fn fitness_of(dir: &Path) -> Option<crate::breeding::Fitness> {
    let first = runs_in(dir).ok()?.into_iter().next()?;
    let session = crate::files::load_session(&first.join(super::run_folder::SESSION_FILE)).ok()?;
    session.nodes.iter().rev().find_map(|n| match &n.origin {
        crate::breeding::Origin::Searched { run, .. } => Some(run.plan.fitness),
        crate::breeding::Origin::Random
        | crate::breeding::Origin::Bred { .. }
        | crate::breeding::Origin::Loaded { .. }
        | crate::breeding::Origin::Learned { .. } => None,
    })
}

/// The task the runs in `dir` were on, if its first run's session says.
pub fn task_of(dir: &Path) -> Option<crate::model::Task> {
    let first = runs_in(dir).ok()?.into_iter().next()?;
    let session = crate::files::load_session(&first.join(super::run_folder::SESSION_FILE)).ok()?;
    session.nodes.last().map(|n| n.settings.task)
}

#[derive(serde::Deserialize)]
struct Row {
    evaluations: u64,
    best: f64,
}

fn read_curve(path: &Path) -> Result<Curve, CompareError> {
    let bad = |problem: String| CompareError::Csv {
        path: path.display().to_string(),
        problem,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let mut curve = Curve::new();
    for row in reader.deserialize::<Row>() {
        let row = row.map_err(|e| bad(e.to_string()))?;
        if !row.best.is_finite() {
            return Err(bad(format!("best = {} is not a number", row.best)));
        }
        curve.push((row.evaluations, row.best));
    }
    if curve.is_empty() {
        return Err(bad("no generations".into()));
    }
    Ok(curve)
}

/// The best fitness a run had reached after `evaluations` (its first value before that).
pub fn best_by(curve: &Curve, evaluations: u64) -> f64 {
    curve
        .iter()
        .take_while(|(e, _)| *e <= evaluations)
        .map(|(_, b)| *b)
        .fold(curve[0].1, f64::max)
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Group {
    pub n: usize,
    pub median: f64,
    pub p25: f64,
    pub p75: f64,
}

impl Group {
    fn of(values: &[f64]) -> Group {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        Group {
            n: v.len(),
            median: quantile(&v, 0.5),
            p25: quantile(&v, 0.25),
            p75: quantile(&v, 0.75),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Checkpoint {
    pub evaluations: u64,
    pub a: Group,
    pub b: Group,
    pub u: f64,
    pub p: f64,
    pub a12: f64,
}

/// The groups at each of `at` (increasing).
pub fn checkpoints(a: &[Curve], b: &[Curve], at: &[u64]) -> Vec<Checkpoint> {
    at.iter()
        .map(|&e| {
            let va: Vec<f64> = a.iter().map(|c| best_by(c, e)).collect();
            let vb: Vec<f64> = b.iter().map(|c| best_by(c, e)).collect();
            let (u, p) = mann_whitney(&va, &vb);
            Checkpoint {
                evaluations: e,
                a: Group::of(&va),
                b: Group::of(&vb),
                u,
                p,
                a12: a12(&va, &vb),
            }
        })
        .collect()
}

/// A group's median and quartiles of the best fitness so far at every evaluation count any
/// of its runs reports: (evaluations, median, p25, p75).
pub fn band(curves: &[Curve]) -> Vec<(f64, f64, f64, f64)> {
    let mut at: Vec<u64> = curves.iter().flatten().map(|(e, _)| *e).collect();
    at.sort_unstable();
    at.dedup();
    at.into_iter()
        .map(|e| {
            let g = Group::of(&curves.iter().map(|c| best_by(c, e)).collect::<Vec<_>>());
            (e as f64, g.median, g.p25, g.p75)
        })
        .collect()
}

/// Ranks 1..=n of `values`, ties sharing their average rank, and the sizes of the tie groups.
fn ranks(values: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks = vec![0.0; values.len()];
    let mut ties = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        let average = (start + end + 1) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = average;
        }
        ties.push(end - start);
        start = end;
    }
    (ranks, ties)
}

/// The Mann-Whitney U of `a` against `b` (U1, the first group's) and its two-sided p, as
/// SciPy's `mannwhitneyu(a, b, method="auto")`: exact when either group has at most 8 values
/// and there are no ties, otherwise the normal approximation with the tie and continuity
/// corrections.
pub fn mann_whitney(a: &[f64], b: &[f64]) -> (f64, f64) {
    let (n1, n2) = (a.len(), b.len());
    let all: Vec<f64> = a.iter().chain(b).copied().collect();
    let (r, ties) = ranks(&all);
    let u1 = r[..n1].iter().sum::<f64>() - (n1 * (n1 + 1)) as f64 / 2.0;
    let u = u1.max((n1 * n2) as f64 - u1);
    let tied = ties.iter().any(|&t| t > 1);
    let p = if (n1 <= 8 || n2 <= 8) && !tied {
        2.0 * exact_sf(n1, n2, u.round() as usize)
    } else {
        let n = (n1 + n2) as f64;
        let tie_term: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum();
        let s = ((n1 * n2) as f64 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)))).sqrt();
        let z = (u - (n1 * n2) as f64 / 2.0 - 0.5) / s;
        2.0 * normal_sf(z)
    };
    (u1, p.clamp(0.0, 1.0))
}

/// P(U >= u) under the null hypothesis: the share of the C(n1 + n2, n1) orders of the two
/// groups whose U is at least `u`.
fn exact_sf(n1: usize, n2: usize, u: usize) -> f64 {
    // counts[i][j][k]: orders of i values of the first group and j of the second with U = k.
    let max = n1 * n2;
    let mut counts = vec![vec![vec![0.0_f64; max + 1]; n2 + 1]; n1 + 1];
    for row in counts[0].iter_mut() {
        row[0] = 1.0;
    }
    for i in 1..=n1 {
        counts[i][0][0] = 1.0;
        for j in 1..=n2 {
            for k in 0..=i * j {
                // The largest value is of the first group (it beats all j) or of the second.
                let first = if k >= j { counts[i - 1][j][k - j] } else { 0.0 };
                counts[i][j][k] = first + counts[i][j - 1][k];
            }
        }
    }
    let all = &counts[n1][n2];
    let total: f64 = all.iter().sum();
    all[u.min(max + 1)..].iter().sum::<f64>() / total
}

/// The standard normal's upper tail.
fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// Vargha and Delaney's A12: the probability that a value of `a` beats one of `b`, ties
/// counting half.
pub fn a12(a: &[f64], b: &[f64]) -> f64 {
    let wins: f64 = a
        .iter()
        .flat_map(|x| {
            b.iter().map(move |y| {
                if x > y {
                    1.0
                } else if x == y {
                    0.5
                } else {
                    0.0
                }
            })
        })
        .sum();
    wins / (a.len() * b.len()).max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Expected values from SciPy 1.17.1, `scipy.stats.mannwhitneyu(a, b)` (method "auto").
    #[test]
    fn mann_whitney_agrees_with_scipy() {
        let cases: [(&[f64], &[f64], f64, f64); 4] = [
            // exact: no ties, 4 and 5 values
            (
                &[1.1, 2.3, 0.4, 5.0],
                &[3.3, 4.4, 6.1, 7.2, 8.0],
                SCIPY[0].0,
                SCIPY[0].1,
            ),
            // exact: 8 against 12
            (&A8, &B12, SCIPY[1].0, SCIPY[1].1),
            // asymptotic: ties
            (
                &[1.0, 2.0, 2.0, 3.0, 4.0],
                &[2.0, 3.0, 3.0, 5.0, 6.0, 7.0],
                SCIPY[2].0,
                SCIPY[2].1,
            ),
            // asymptotic: 12 against 12, no ties
            (&A12V, &B12, SCIPY[3].0, SCIPY[3].1),
        ];
        for (k, (a, b, u, p)) in cases.into_iter().enumerate() {
            let (got_u, got_p) = mann_whitney(a, b);
            assert_eq!(got_u, u, "case {k}: U");
            assert!(
                (got_p - p).abs() < 1e-12,
                "case {k}: p {got_p} against SciPy's {p}"
            );
        }
    }

    const A8: [f64; 8] = [0.31, 0.12, 0.45, 0.27, 0.58, 0.09, 0.33, 0.41];
    const B12: [f64; 12] = [
        0.22, 0.51, 0.62, 0.48, 0.71, 0.39, 0.55, 0.66, 0.44, 0.35, 0.6, 0.8,
    ];
    const A12V: [f64; 12] = [
        0.31, 0.12, 0.45, 0.27, 0.58, 0.09, 0.33, 0.41, 0.25, 0.15, 0.36, 0.53,
    ];
    /// (U, p) for the cases above.
    const SCIPY: [(f64, f64); 4] = [
        (2.0, 0.06349206349206349),
        (17.0, 0.015860919266492024),
        (6.0, 0.11390314458853068),
        (26.0, 0.008615558118820473),
    ];

    #[test]
    fn a12_counts_wins_and_half_ties() {
        assert_eq!(a12(&[1.0, 2.0], &[1.0, 0.0]), (0.5 + 1.0 + 1.0 + 1.0) / 4.0);
        assert_eq!(a12(&[0.0], &[1.0]), 0.0);
    }

    #[test]
    fn best_so_far_reads_the_curve_up_to_the_checkpoint() {
        let c: Curve = vec![(36, 0.1), (72, 0.3), (108, 0.2), (144, 0.5)];
        assert_eq!(
            (
                best_by(&c, 36),
                best_by(&c, 100),
                best_by(&c, 144),
                best_by(&c, 10)
            ),
            (0.1, 0.3, 0.5, 0.1)
        );
    }
}
