//! Model benchmarks: one GRN step (25 and 100 proteins), developing one genome, generation 0
//! with the viability filter, and one mutation. `cargo bench --bench model`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use watchmaker::model::{
    DevParams, Grn, GrnGenome, MutationRate, Nursery, Protein, Scratch, random_generation, seeded_rng,
};

fn genome_with(proteins: usize, seed: u64) -> GrnGenome {
    let mut rng = seeded_rng(seed);
    let mut g = GrnGenome::random(&mut rng);
    while g.proteins.len() < proteins {
        g.proteins.push(Protein::random_non_output(&mut rng));
    }
    g
}

fn grn_step(c: &mut Criterion) {
    for n in [25, 100] {
        let grn = Grn::new(&genome_with(n, 1));
        let mut state = grn.initial_state();
        let mut scratch = Scratch::default();
        c.bench_function(&format!("grn_step_{n}_proteins"), |b| {
            b.iter(|| grn.step(black_box(&mut state), &mut scratch))
        });
    }
}

fn development(c: &mut Criterion) {
    // Robot 1 of generation 0, seed 1: a genome the viability filter keeps.
    let typical = random_generation(1, Nursery::default()).remove(0);
    let cells = typical.body_plan.blocks.len();
    let genome = typical.genome.genotype();
    c.bench_function(&format!("develop_seed1_robot1_{cells}_blocks"), |b| {
        b.iter(|| black_box(&genome).grow(DevParams::default()))
    });
    c.bench_function("generation0_of_9_with_viability", |b| {
        b.iter(|| random_generation(black_box(1), Nursery::default()))
    });
    let parent = typical.genome;
    let mut rng = seeded_rng(2);
    c.bench_function("mutate_rate_0.1", |b| {
        b.iter(|| black_box(&parent).mutate(MutationRate::default(), DevParams::default(), &mut rng))
    });
}

criterion_group!(benches, grn_step, development);
criterion_main!(benches);
