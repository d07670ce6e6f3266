//! The gene regulatory network (SPEC 2): affinities computed once per genome, then a
//! synchronous step on a cell's concentrations. A cell's state is a plain `Vec<f64>` in
//! chromosome order, so copying it on division is a clone.

use super::genome::{GrnGenome, PRECISION, Protein, ProteinKind};

/// GRN steps a cell runs before choosing each development action (the paper's 25).
pub const STEPS_PER_ACTION: usize = 25;

#[derive(Clone, Debug)]
pub struct Grn {
    n: usize,
    delta: f64,
    /// `A+[i][j]` and `A-[i][j]`, row-major N x N, i regulated by j.
    enhance: Vec<f64>,
    inhibit: Vec<f64>,
    /// Chromosome indices of the proteins a step updates (outputs and regulatory).
    regulated: Vec<usize>,
    /// Chromosome indices of the regulators (inputs and regulatory).
    regulators: Vec<usize>,
    /// `(A+ - A-)[i][j] / N` for regulated i (rows) and regulators j (columns): e_i - h_i is
    /// then one dot product instead of two.
    net: Vec<f64>,
    /// (chromosome index, identifier) of every input protein, for the hormonal system.
    inputs: Vec<(usize, u8)>,
}

impl Grn {
    pub fn new(genome: &GrnGenome) -> Self {
        Self::from_proteins(&genome.proteins, genome.beta, genome.delta)
    }

    /// A network from any protein list; the development model always passes a whole genome,
    /// tests pass small hand-made networks.
    pub fn from_proteins(proteins: &[Protein], beta: f64, delta: f64) -> Self {
        let n = proteins.len();
        let p = i32::from(PRECISION);
        let matching = |tag: fn(&Protein) -> u8| -> Vec<i32> {
            let mut u = Vec::with_capacity(n * n);
            for pi in proteins {
                for pj in proteins {
                    u.push(p - (i32::from(tag(pi)) - i32::from(pj.id)).abs());
                }
            }
            u
        };
        // The maximum runs over all ordered pairs (SPEC 2), so every exponent is <= 0.
        let affinity = |u: Vec<i32>| -> Vec<f64> {
            let max = u.iter().copied().max().unwrap_or(0);
            u.into_iter().map(|v| (beta * f64::from(v - max)).exp()).collect()
        };
        let enhance = affinity(matching(|q| q.enhancer));
        let inhibit = affinity(matching(|q| q.inhibitor));

        let indices = |keep: fn(ProteinKind) -> bool| -> Vec<usize> {
            (0..n).filter(|&i| keep(proteins[i].kind)).collect()
        };
        let regulated = indices(|k| k != ProteinKind::Input);
        let regulators = indices(|k| k != ProteinKind::Output);
        let inv_n = 1.0 / n as f64;
        let mut net = Vec::with_capacity(regulated.len() * regulators.len());
        for &i in &regulated {
            for &j in &regulators {
                net.push((enhance[i * n + j] - inhibit[i * n + j]) * inv_n);
            }
        }
        let inputs = (0..n)
            .filter(|&i| proteins[i].kind == ProteinKind::Input)
            .map(|i| (i, proteins[i].id))
            .collect();
        Grn {
            n,
            delta,
            enhance,
            inhibit,
            regulated,
            regulators,
            net,
            inputs,
        }
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// `A+[i][j]`: how strongly j enhances i.
    pub fn enhancing(&self, i: usize, j: usize) -> f64 {
        self.enhance[i * self.n + j]
    }

    /// `A-[i][j]`: how strongly j inhibits i.
    pub fn inhibiting(&self, i: usize, j: usize) -> f64 {
        self.inhibit[i * self.n + j]
    }

    /// (chromosome index, identifier) of each input protein.
    pub fn inputs(&self) -> &[(usize, u8)] {
        &self.inputs
    }

    /// The first cell's state: every protein at 1/N.
    pub fn initial_state(&self) -> Vec<f64> {
        vec![1.0 / self.n as f64; self.n]
    }

    /// One synchronous step: every new value from the old state, then the write. `scratch`
    /// is reused between calls so a development run allocates nothing per step.
    pub fn step(&self, c: &mut [f64], scratch: &mut Scratch) {
        debug_assert_eq!(c.len(), self.n);
        let width = self.regulators.len();
        let Scratch { regulators, fresh } = scratch;
        regulators.clear();
        regulators.extend(self.regulators.iter().map(|&j| c[j]));
        fresh.clear();
        let mut sum = 0.0;
        for (row, &i) in self.regulated.iter().enumerate() {
            let weights = &self.net[row * width..(row + 1) * width];
            let drive: f64 = weights.iter().zip(regulators.iter()).map(|(w, cj)| w * cj).sum();
            let value = (c[i] + self.delta * drive).max(0.0);
            sum += value;
            fresh.push(value);
        }
        // A dead network (every non-input at 0) stays dead rather than dividing by zero.
        for (&i, &value) in self.regulated.iter().zip(fresh.iter()) {
            c[i] = if sum > 0.0 { value / sum } else { value };
        }
    }

    pub fn run(&self, c: &mut [f64], steps: usize, scratch: &mut Scratch) {
        for _ in 0..steps {
            self.step(c, scratch);
        }
    }
}

/// Buffers one step needs; keep one per development run.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    regulators: Vec<f64>,
    fresh: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::grn::{OUTPUT_COUNT, ProteinKind::*};
    use crate::model::rng::seeded_rng;
    use rand::{RngExt, seq::SliceRandom};

    fn protein(id: u8, enhancer: u8, inhibitor: u8, kind: ProteinKind) -> Protein {
        Protein {
            id,
            enhancer,
            inhibitor,
            kind,
        }
    }

    fn non_input_sum(grn: &Grn, proteins: &[Protein], c: &[f64]) -> f64 {
        assert_eq!(grn.len(), c.len());
        proteins
            .iter()
            .zip(c)
            .filter(|(p, _)| p.kind != Input)
            .map(|(_, v)| v)
            .sum()
    }

    #[test]
    fn non_inputs_sum_to_one_and_inputs_stay_after_every_step() {
        for seed in 0..20 {
            let mut rng = seeded_rng(seed);
            let g = GrnGenome::random(&mut rng);
            let grn = Grn::new(&g);
            let mut c = grn.initial_state();
            let mut scratch = Scratch::default();
            for round in 0..10 {
                for &(i, _) in grn.inputs() {
                    c[i] = rng.random_range(0.0..=0.05);
                }
                let inputs: Vec<f64> = grn.inputs().iter().map(|&(i, _)| c[i]).collect();
                for _ in 0..STEPS_PER_ACTION {
                    grn.step(&mut c, &mut scratch);
                    let s = non_input_sum(&grn, &g.proteins, &c);
                    assert!((s - 1.0).abs() < 1e-12, "seed {seed} round {round}: sum {s}");
                    assert!(c.iter().all(|v| *v >= 0.0 && v.is_finite()));
                    let now: Vec<f64> = grn.inputs().iter().map(|&(i, _)| c[i]).collect();
                    assert_eq!(now, inputs, "a step must not touch the inputs");
                }
            }
        }
    }

    #[test]
    fn with_delta_zero_a_normalised_state_is_a_fixed_point() {
        let mut g = GrnGenome::random(&mut seeded_rng(5));
        let mut scratch = Scratch::default();
        let mut c = Grn::new(&g).initial_state();
        Grn::new(&g).run(&mut c, 3, &mut scratch); // any normalised state
        g.delta = 0.0; // below the genome's range, but the GRN itself must handle it
        let grn = Grn::new(&g);
        let before = c.clone();
        grn.run(&mut c, 50, &mut scratch);
        for (a, b) in before.iter().zip(&c) {
            assert!((a - b).abs() < 1e-15, "{a} moved to {b}");
        }
    }

    #[test]
    fn reordering_non_outputs_permutes_the_trajectory_only() {
        for seed in 0..10 {
            let mut rng = seeded_rng(100 + seed);
            let g = GrnGenome::random(&mut rng);
            let mut order: Vec<usize> = (OUTPUT_COUNT..g.proteins.len()).collect();
            order.shuffle(&mut rng);
            let mut h = g.clone();
            for (slot, &from) in order.iter().enumerate() {
                h.proteins[OUTPUT_COUNT + slot] = g.proteins[from];
            }
            // perm[k] = where protein k of g now sits in h
            let mut perm: Vec<usize> = (0..g.proteins.len()).collect();
            for (slot, &from) in order.iter().enumerate() {
                perm[from] = OUTPUT_COUNT + slot;
            }
            let (a, b) = (Grn::new(&g), Grn::new(&h));
            let (mut ca, mut cb) = (a.initial_state(), b.initial_state());
            let mut scratch = Scratch::default();
            for k in 0..g.proteins.len() {
                if g.proteins[k].kind == Input {
                    let v = rng.random_range(0.0..0.05);
                    ca[k] = v;
                    cb[perm[k]] = v;
                }
            }
            for _ in 0..100 {
                a.step(&mut ca, &mut scratch);
                b.step(&mut cb, &mut scratch);
                for k in 0..g.proteins.len() {
                    assert!((ca[k] - cb[perm[k]]).abs() < 1e-12, "seed {seed} protein {k}");
                }
            }
        }
    }

    /// A 3-protein network worked by hand, p = 64, beta = delta = 1, N = 3:
    ///   P0 Input      id 10 enh 10 inh  0
    ///   P1 Regulatory id 20 enh 10 inh 30
    ///   P2 Output     id 40 enh 20 inh 10
    /// u+[i][j] = 64 - |enh_i - id_j|: rows P0, P1 = (64, 54, 34); row P2 = (54, 64, 44);
    /// u+max = 64. u-[i][j] = 64 - |inh_i - id_j|: P0 (54, 44, 24), P1 (44, 54, 54),
    /// P2 (64, 54, 34); u-max = 64. With e = exp(-10), over the regulators j = P0, P1:
    ///   A+[1] = (1, e)    A-[1] = (e^2, e)
    ///   A+[2] = (e, 1)    A-[2] = (1, e)
    /// Step 1 from c = (1/3, 1/3, 1/3):
    ///   e1 - h1 = (1/3)(1/3)(1 + e - e^2 - e) = (1 - e^2)/9   -> c1 = 1/3 + (1 - e^2)/9
    ///   e2 - h2 = (1/3)(1/3)(e + 1 - 1 - e)   = 0             -> c2 = 1/3
    ///   sum = (7 - e^2)/9, so c1 = (4 - e^2)/(7 - e^2) ~ 4/7 and c2 = 3/(7 - e^2) ~ 3/7.
    /// Step 2 from (1/3, a, b):
    ///   e1 - h1 = (1/3)(c0 (1 - e^2) + a (e - e)) = (1 - e^2)/9 -> c1 = a + (1 - e^2)/9
    ///   e2 - h2 = (1/3)(c0 (e - 1) + a (1 - e)) = (1 - e)(a - 1/3)/3 -> c2 = b + that,
    ///   then both divided by their sum.
    #[test]
    fn three_protein_network_matches_the_hand_computation() {
        let proteins = [
            protein(10, 10, 0, Input),
            protein(20, 10, 30, Regulatory),
            protein(40, 20, 10, Output),
        ];
        let grn = Grn::from_proteins(&proteins, 1.0, 1.0);
        let e = (-10.0f64).exp();
        assert_eq!(grn.enhancing(1, 0), 1.0);
        assert!((grn.enhancing(1, 1) - e).abs() < 1e-18);
        assert!((grn.inhibiting(1, 0) - e * e).abs() < 1e-20);
        assert_eq!(grn.inhibiting(2, 0), 1.0);

        let mut c = grn.initial_state();
        let mut scratch = Scratch::default();
        grn.step(&mut c, &mut scratch);
        let (a, b) = ((4.0 - e * e) / (7.0 - e * e), 3.0 / (7.0 - e * e));
        assert_eq!(c[0], 1.0 / 3.0);
        assert!(
            (c[1] - a).abs() < 1e-15 && (c[1] - 4.0 / 7.0).abs() < 1e-8,
            "{}",
            c[1]
        );
        assert!(
            (c[2] - b).abs() < 1e-15 && (c[2] - 3.0 / 7.0).abs() < 1e-8,
            "{}",
            c[2]
        );

        grn.step(&mut c, &mut scratch);
        let c1 = a + (1.0 - e * e) / 9.0;
        let c2 = b + (1.0 - e) * (a - 1.0 / 3.0) / 3.0;
        assert!((c[1] - c1 / (c1 + c2)).abs() < 1e-15);
        assert!((c[2] - c2 / (c1 + c2)).abs() < 1e-15);
    }

    #[test]
    fn a_dead_network_stays_dead() {
        // P1 is inhibited by P0 far more than it is enhanced; with a large delta it drops to 0.
        let proteins = [protein(0, 63, 0, Input), protein(63, 63, 0, Output)];
        let grn = Grn::from_proteins(&proteins, 2.0, 100.0);
        let mut c = vec![1.0, 0.5];
        let mut scratch = Scratch::default();
        grn.run(&mut c, 5, &mut scratch);
        assert_eq!(c, vec![1.0, 0.0]);
    }
}
