//! The hormonal system (SPEC 3): one Bézier surface of order (10, 10) per protein identifier,
//! indexed by development time (x) and stem identifier (y), gives each input its concentration.

use super::genome::GrnGenome;

/// Order of each surface along both axes; 11 x 11 checkpoints.
pub const ORDER: usize = 10;
/// Input concentrations are normalised into `[0, INPUT_MAX]` so they do not flood the GRN.
pub const INPUT_MAX: f64 = 0.05;

/// `C(10, i)` for i in 0..=10.
const BINOMIAL: [f64; ORDER + 1] = [
    1.0, 10.0, 45.0, 120.0, 210.0, 252.0, 210.0, 120.0, 45.0, 10.0, 1.0,
];

/// The 11 Bernstein weights `B_i(x) = C(10,i) x^i (1-x)^(10-i)`.
pub fn bernstein(x: f64) -> [f64; ORDER + 1] {
    let mut w = [0.0; ORDER + 1];
    for (i, wi) in w.iter_mut().enumerate() {
        // powi(0) is 1 even for 0.0, so the corners need no special case.
        *wi = BINOMIAL[i] * x.powi(i as i32) * (1.0 - x).powi((ORDER - i) as i32);
    }
    w
}

/// `x = t / (T - 1)` (0 when T = 1), and likewise `y = s / (S - 1)`.
pub fn axis(index: usize, count: usize) -> f64 {
    if count <= 1 {
        0.0
    } else {
        index as f64 / (count - 1) as f64
    }
}

/// The surface of identifier `k` at `(x, y)`: a value in [-1, 1].
pub fn surface_value(genome: &GrnGenome, k: u8, wx: &[f64; ORDER + 1], wy: &[f64; ORDER + 1]) -> f64 {
    surface_of(genome.surface(k), wx, wy)
}

/// One surface's 11 x 11 checkpoints at the Bernstein weights `wx`, `wy`.
pub fn surface_of(grid: &[f64], wx: &[f64; ORDER + 1], wy: &[f64; ORDER + 1]) -> f64 {
    let mut z = 0.0;
    for (i, bx) in wx.iter().enumerate() {
        let row = &grid[i * (ORDER + 1)..(i + 1) * (ORDER + 1)];
        let inner: f64 = row.iter().zip(wy).map(|(kij, by)| kij * by).sum();
        z += bx * inner;
    }
    z
}

/// The input concentration `0.05 (z + 1) / 2`. The clamp only absorbs rounding: the weights
/// are non-negative and sum to 1, so z is in [-1, 1] up to an ulp or two.
pub fn input_concentration(z: f64) -> f64 {
    (INPUT_MAX * (z + 1.0) / 2.0).clamp(0.0, INPUT_MAX)
}

/// Sets every input protein of one stem cell at development step `t` (SPEC 3).
pub fn set_inputs(
    genome: &GrnGenome,
    inputs: &[(usize, u8)],
    state: &mut [f64],
    (t, max_steps): (usize, usize),
    (s, max_stems): (usize, usize),
) {
    let wx = bernstein(axis(t, max_steps));
    let wy = bernstein(axis(s, max_stems));
    for &(index, id) in inputs {
        state[index] = input_concentration(surface_value(genome, id, &wx, &wy));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::grn::{CHECKPOINTS_PER_SURFACE, PRECISION};
    use crate::model::rng::seeded_rng;
    use rand::RngExt;

    #[test]
    fn bernstein_weights_sum_to_one_and_are_non_negative() {
        let mut rng = seeded_rng(1);
        let xs = [0.0, 1.0, 0.5, 1.0 / 19.0, 1.0 / 9.0];
        for x in xs
            .into_iter()
            .chain((0..1000).map(|_| rng.random_range(0.0..=1.0)))
        {
            let w = bernstein(x);
            let sum: f64 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "x = {x}: sum {sum}");
            assert!(w.iter().all(|v| *v >= 0.0));
        }
    }

    #[test]
    fn corners_of_the_surface_are_the_corner_checkpoints() {
        let g = GrnGenome::random(&mut seeded_rng(2));
        for k in [0u8, 17, PRECISION - 1] {
            let grid = g.surface(k);
            let at = |x: f64, y: f64| surface_value(&g, k, &bernstein(x), &bernstein(y));
            assert_eq!(at(0.0, 0.0), grid[0]);
            assert_eq!(at(0.0, 1.0), grid[10]);
            assert_eq!(at(1.0, 0.0), grid[110]);
            assert_eq!(at(1.0, 1.0), grid[CHECKPOINTS_PER_SURFACE - 1]);
        }
    }

    #[test]
    fn input_concentration_stays_in_range_even_for_extreme_surfaces() {
        let mut rng = seeded_rng(3);
        let mut g = GrnGenome::random(&mut rng);
        for fill in [1.0, -1.0] {
            g.hormones.iter_mut().for_each(|v| *v = fill);
            for _ in 0..200 {
                let (wx, wy) = (
                    bernstein(rng.random_range(0.0..=1.0)),
                    bernstein(rng.random_range(0.0..=1.0)),
                );
                let c = input_concentration(surface_value(&g, rng.random_range(0..PRECISION), &wx, &wy));
                assert!((0.0..=INPUT_MAX).contains(&c), "{c}");
            }
        }
        assert_eq!(input_concentration(1.0), INPUT_MAX);
        assert_eq!(input_concentration(-1.0), 0.0);
        assert_eq!(input_concentration(0.0), 0.025);
    }

    #[test]
    fn set_inputs_reads_time_along_i_and_the_stem_along_j() {
        let mut g = GrnGenome::random(&mut seeded_rng(4));
        let k = 9u8;
        let base = usize::from(k) * CHECKPOINTS_PER_SURFACE;
        g.hormones[base] = -1.0; // (i, j) = (0, 0): t = 0, s = 0
        g.hormones[base + 110] = 1.0; // (10, 0): last step, s = 0
        g.hormones[base + 10] = 0.0; // (0, 10): t = 0, last stem
        let inputs = [(3usize, k)];
        let mut state = vec![0.5; 5];
        let mut at = |t, s| {
            set_inputs(&g, &inputs, &mut state, (t, 20), (s, 10));
            state[3]
        };
        assert_eq!(at(0, 0), 0.0);
        assert_eq!(at(19, 0), INPUT_MAX);
        assert_eq!(at(0, 9), INPUT_MAX / 2.0);
        assert_eq!(state[..3], [0.5; 3], "only the inputs are set");
    }

    #[test]
    fn axes_follow_the_spec() {
        assert_eq!(axis(0, 1), 0.0);
        assert_eq!(axis(19, 20), 1.0);
        assert_eq!(axis(3, 10), 3.0 / 9.0);
    }
}
