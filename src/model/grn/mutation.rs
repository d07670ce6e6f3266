//! Mutation (SPEC 7): every protein, each of beta/delta and every checkpoint is hit with
//! probability m; a hit protein is changed, followed by a new protein, or deleted. No
//! crossover: the paper leaves it out on purpose.

use super::genome::{
    GrnGenome, MAX_PROTEINS, OUTPUT_COUNT, PRECISION, Protein, ProteinKind, random_checkpoint,
    random_dynamics,
};
use crate::model::params::MutationRate;
use rand::{Rng, RngExt};

/// A mutant of `parent`, never identical to it: an unchanged draw is mutated again.
pub fn mutate(parent: &GrnGenome, rate: MutationRate, rng: &mut impl Rng) -> GrnGenome {
    loop {
        let child = mutate_once(parent, rate.get(), rng);
        if child != *parent {
            return child;
        }
    }
}

fn mutate_once<R: Rng>(parent: &GrnGenome, m: f64, rng: &mut R) -> GrnGenome {
    let mut outputs = Vec::with_capacity(OUTPUT_COUNT);
    // New proteins inserted "after" an output go right after the nine outputs.
    let mut after_outputs = Vec::new();
    let mut rest = Vec::with_capacity(parent.proteins.len());
    let mut len = parent.proteins.len();
    for (i, &p) in parent.proteins.iter().enumerate() {
        let is_output = i < OUTPUT_COUNT;
        let kept = if is_output { &mut outputs } else { &mut rest };
        if !rng.random_bool(m) {
            kept.push(p);
            continue;
        }
        match rng.random_range(0..3) {
            // At MAX_PROTEINS an insertion becomes a change, so a lineage cannot outgrow
            // what a file may hold.
            1 if len < MAX_PROTEINS => {
                kept.push(p);
                let new = Protein::random_non_output(rng);
                if is_output {
                    after_outputs.push(new)
                } else {
                    rest.push(new)
                }
                len += 1;
            }
            2 if !is_output => len -= 1,
            _ => kept.push(changed(p, is_output, rng)),
        }
    }
    outputs.extend(after_outputs);
    outputs.extend(rest);
    let mut redraw = |v: f64, draw: fn(&mut R) -> f64| if rng.random_bool(m) { draw(rng) } else { v };
    let beta = redraw(parent.beta, random_dynamics);
    let delta = redraw(parent.delta, random_dynamics);
    let hormones = parent
        .hormones
        .iter()
        .map(|&v| redraw(v, random_checkpoint))
        .collect();
    GrnGenome {
        proteins: outputs,
        beta,
        delta,
        hormones,
    }
}

/// One attribute redrawn: an output picks one of its three tags; any other protein one of
/// its three tags or its kind, which flips between Input and Regulatory.
fn changed(mut p: Protein, is_output: bool, rng: &mut impl Rng) -> Protein {
    let attributes = if is_output { 3 } else { 4 };
    match rng.random_range(0..attributes) {
        0 => p.id = rng.random_range(0..PRECISION),
        1 => p.enhancer = rng.random_range(0..PRECISION),
        2 => p.inhibitor = rng.random_range(0..PRECISION),
        _ => {
            p.kind = match p.kind {
                ProteinKind::Input => ProteinKind::Regulatory,
                _ => ProteinKind::Input,
            }
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::grn::HORMONE_LEN;
    use crate::model::params::RATE_RANGE;
    use crate::model::rng::seeded_rng;
    use proptest::prelude::*;

    #[test]
    fn rate_outside_its_range_is_refused() {
        assert!(MutationRate::new(0.0).is_err());
        assert!(MutationRate::new(1.5).is_err());
        assert!(MutationRate::new(f64::NAN).is_err());
        assert_eq!(MutationRate::new(0.1).unwrap().get(), 0.1);
    }

    #[test]
    fn output_hits_insert_right_after_the_outputs_and_are_never_deleted() {
        let parent = GrnGenome::random(&mut seeded_rng(9));
        let rate = MutationRate::new(1.0).unwrap();
        for seed in 0..50 {
            let child = mutate(&parent, rate, &mut seeded_rng(seed));
            assert_eq!(child.count(ProteinKind::Output), OUTPUT_COUNT);
            child.validate().unwrap();
            // Every checkpoint is redrawn at rate 1.
            assert!(child.hormones.iter().zip(&parent.hormones).all(|(a, b)| a != b));
        }
    }

    #[test]
    fn mutation_grows_no_chromosome_past_the_limit() {
        let mut g = GrnGenome::random(&mut seeded_rng(1));
        while g.proteins.len() < MAX_PROTEINS {
            g.proteins.push(Protein::random_non_output(&mut seeded_rng(
                g.proteins.len() as u64
            )));
        }
        let child = mutate(&g, MutationRate::new(1.0).unwrap(), &mut seeded_rng(2));
        assert!(child.proteins.len() <= MAX_PROTEINS);
        child.validate().unwrap();
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn a_tenth_of_the_checkpoints_change_outputs_stay_first_and_no_clone(parent_seed in any::<u64>(), seed in any::<u64>()) {
            let parent = GrnGenome::random(&mut seeded_rng(parent_seed));
            let child = mutate(&parent, MutationRate::default(), &mut seeded_rng(seed));
            let changed = child.hormones.iter().zip(&parent.hormones).filter(|(a, b)| a != b).count();
            // Binomial(7744, 0.1): mean 774.4, sd 26.4; 0.085..0.115 is about 4.4 sd each side.
            let fraction = changed as f64 / HORMONE_LEN as f64;
            prop_assert!((0.085..=0.115).contains(&fraction), "{} of {} checkpoints changed", changed, HORMONE_LEN);
            prop_assert_ne!(&child, &parent);
            prop_assert!(child.proteins[..OUTPUT_COUNT].iter().all(|p| p.kind == ProteinKind::Output));
            prop_assert!(child.proteins[OUTPUT_COUNT..].iter().all(|p| p.kind != ProteinKind::Output));
            prop_assert!(child.validate().is_ok());
        }

        #[test]
        fn a_low_rate_still_never_clones(seed in any::<u64>()) {
            let parent = GrnGenome::random(&mut seeded_rng(seed));
            let child = mutate(&parent, MutationRate::new(*RATE_RANGE.start()).unwrap(), &mut seeded_rng(seed ^ 1));
            prop_assert_ne!(child, parent);
        }
    }
}
