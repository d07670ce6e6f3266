//! `watchmaker stats`: what random genomes grow into. Genome `i` is drawn from stream `i` of
//! the seed (as generation 0's slots are), so a run is reproducible and its genomes do not
//! depend on the thread count; they are developed on every core (rayon).

use crate::model::{DevParams, GrnGenome, Morphology, Shape, Viability, develop, slot_rng};
use rayon::prelude::*;
use serde::Serialize;

/// Quantiles reported for each measure.
pub const QUANTILES: [f64; 7] = [0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0];
pub const HISTOGRAM_BINS: usize = 10;

/// What one random genome grew into.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampled {
    pub morphology: Morphology,
    /// Passes the filter generation 0 redraws by (`Viability::default`).
    pub viable: bool,
}

/// The body of each of `genomes` random genomes of `seed`, in genome order.
pub fn sample(seed: u64, genomes: usize, params: DevParams) -> Vec<Sampled> {
    let viability = Viability::default();
    (0..genomes)
        .into_par_iter()
        .map(|i| {
            let genome = GrnGenome::random(&mut slot_rng(seed, i));
            let plan = develop(&genome, params).1.body_plan();
            Sampled {
                morphology: Morphology::of(&plan),
                viable: viability.accepts(&plan),
            }
        })
        .collect()
}

/// One measure's distribution: its quantiles and an equal-width histogram.
#[derive(Clone, Debug, Serialize)]
pub struct Distribution {
    pub measure: &'static str,
    /// At [`QUANTILES`] (nearest rank).
    pub quantiles: Vec<f64>,
    pub mean: f64,
    /// Counts in equal bins from the smallest to the largest value.
    pub histogram: Vec<usize>,
    pub low: f64,
    pub high: f64,
}

impl Distribution {
    pub fn of(measure: &'static str, values: &[f64]) -> Distribution {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let at = |q: f64| match n {
            0 => 0.0,
            _ => sorted[((q * (n - 1) as f64).round() as usize).min(n - 1)],
        };
        let (low, high) = (at(0.0), at(1.0));
        let mut histogram = vec![0; HISTOGRAM_BINS];
        for &v in &sorted {
            let bin = if high > low {
                ((v - low) / (high - low) * HISTOGRAM_BINS as f64) as usize
            } else {
                0
            };
            histogram[bin.min(HISTOGRAM_BINS - 1)] += 1;
        }
        Distribution {
            measure,
            quantiles: QUANTILES.iter().map(|&q| at(q)).collect(),
            mean: if n == 0 {
                0.0
            } else {
                sorted.iter().sum::<f64>() / n as f64
            },
            histogram,
            low,
            high,
        }
    }
}

/// How many bodies of each shape class.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Shapes {
    pub line: usize,
    pub flat: usize,
    pub three_d: usize,
}

/// A measure's name and how to read it off a body.
type Measure = (&'static str, fn(&Morphology) -> f64);

/// The distributions over a set of bodies.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub bodies: usize,
    pub shapes: Shapes,
    pub distributions: Vec<Distribution>,
}

impl Summary {
    pub fn of<'a>(bodies: impl Iterator<Item = &'a Morphology>) -> Summary {
        let bodies: Vec<&Morphology> = bodies.collect();
        let mut shapes = Shapes::default();
        for b in &bodies {
            match b.shape {
                Shape::Line => shapes.line += 1,
                Shape::Flat => shapes.flat += 1,
                Shape::ThreeD => shapes.three_d += 1,
            }
        }
        let measures: [Measure; 5] = [
            ("size", |m| m.size as f64),
            ("hinges", |m| m.counts.hinge as f64),
            ("actuated hinges", |m| m.actuated_hinges as f64),
            ("symmetry", |m| m.symmetry),
            ("regularity", |m| m.regularity),
        ];
        let distributions = measures
            .iter()
            .map(|(name, f)| Distribution::of(name, &bodies.iter().map(|m| f(m)).collect::<Vec<_>>()))
            .collect();
        Summary {
            bodies: bodies.len(),
            shapes,
            distributions,
        }
    }
}

/// What a sample of random genomes grew into: the `stats --json` document.
#[derive(Clone, Debug, Serialize)]
pub struct Survey {
    pub seed: u64,
    pub genomes: usize,
    pub max_steps: usize,
    pub max_stem_cells: usize,
    /// Every genome as drawn, no filter.
    pub all: Summary,
    /// The filter generation 0 redraws by.
    pub viability: Viability,
    /// Those that pass it.
    pub viable: Summary,
}

impl Survey {
    pub fn new(seed: u64, params: DevParams, bodies: &[Sampled]) -> Survey {
        let viable = bodies.iter().filter(|b| b.viable).map(|b| &b.morphology);
        Survey {
            seed,
            genomes: bodies.len(),
            max_steps: params.max_steps,
            max_stem_cells: params.max_stem_cells,
            all: Summary::of(bodies.iter().map(|b| &b.morphology)),
            viability: Viability::default(),
            viable: Summary::of(viable),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_and_histogram_of_one_to_ten() {
        let values: Vec<f64> = (1..=10).map(f64::from).collect();
        let d = Distribution::of("n", &values);
        assert_eq!(d.quantiles, vec![1.0, 2.0, 3.0, 6.0, 8.0, 9.0, 10.0]);
        assert_eq!(d.mean, 5.5);
        assert_eq!(d.histogram.iter().sum::<usize>(), 10);
        assert_eq!(
            d.histogram,
            vec![1; HISTOGRAM_BINS],
            "the largest value lands in the last bin"
        );
        let flat = Distribution::of("same", &[3.0, 3.0]);
        assert_eq!((flat.histogram[0], flat.low, flat.high), (2, 3.0, 3.0));
    }

    #[test]
    fn a_sample_does_not_depend_on_the_thread_count() {
        let params = DevParams::default();
        let parallel = sample(7, 12, params);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let serial = one.install(|| sample(7, 12, params));
        assert_eq!(parallel, serial);
        assert_eq!(
            parallel[..5],
            sample(7, 5, params)[..],
            "genome i is drawn from stream i"
        );
    }
}
