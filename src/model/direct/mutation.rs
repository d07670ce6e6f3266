//! The direct encoding's random draw and mutation (SPEC 11): parameters redrawn, then one
//! structural operator (add, remove a leaf, move a leaf, mirror a branch).

use super::tree::{DirectGenome, DirectNode, Module};
use crate::model::body::{FACES, Voxel, axis_of};
use crate::model::params::MutationRate;
use rand::{Rng, RngExt};
use std::collections::HashSet;
use std::f64::consts::{FRAC_PI_3, TAU};

/// A module drawn as SPEC 11 says: a servo with probability 1/2 (its axis one of the two
/// perpendicular to `face`, amplitude and phase uniform), else a cube.
fn random_module(face: usize, rng: &mut impl Rng) -> Module {
    if rng.random_bool(0.5) {
        Module::Servo {
            axis: perpendicular(face)[rng.random_range(0..2)],
            amplitude: rng.random_range(0.0..=FRAC_PI_3),
            phase: rng.random_range(0.0..TAU),
        }
    } else {
        Module::Cube
    }
}

/// The two positive grid axes perpendicular to face `face`'s direction, x before y before z.
fn perpendicular(face: usize) -> [[i32; 3]; 2] {
    let along = axis_of(Voxel::from(FACES[face])).unwrap_or(0);
    let mut out = [[0; 3]; 2];
    for (slot, a) in (0..3).filter(|&a| a != along).enumerate() {
        out[slot][a] = 1;
    }
    out
}

/// Every (node, block, face) of the expressed body whose neighbouring voxel is free.
fn free_faces(genome: &DirectGenome, max_modules: usize) -> Vec<(usize, usize, usize)> {
    let (plan, laid) = genome.develop(max_modules);
    let taken: HashSet<Voxel> = plan.blocks.iter().map(|b| b.pos).collect();
    let mut free = Vec::new();
    for (node, blocks) in laid.blocks.iter().enumerate() {
        for (block, &i) in blocks.iter().enumerate() {
            for (face, f) in FACES.iter().enumerate() {
                if !taken.contains(&(plan.blocks[i].pos + Voxel::from(*f))) {
                    free.push((node, block, face));
                }
            }
        }
    }
    free
}

/// Adds a module at a uniformly chosen free face of the laid body (a servo whose motor's
/// voxel is taken, or a node past the module limit, is then not expressed); false if none.
fn add_module(genome: &mut DirectGenome, max_modules: usize, rng: &mut impl Rng) -> bool {
    let free = free_faces(genome, max_modules);
    if free.is_empty() {
        return false;
    }
    let (parent, block, face) = free[rng.random_range(0..free.len())];
    genome.nodes.push(DirectNode {
        parent,
        block,
        face,
        module: random_module(face, rng),
    });
    true
}

impl DirectGenome {
    /// A cube and 1 to 4 further modules (uniform), each attached to a uniformly chosen free
    /// face of the body so far.
    pub fn random(rng: &mut impl Rng) -> DirectGenome {
        let mut genome = DirectGenome::default();
        for _ in 0..rng.random_range(1..=4) {
            add_module(&mut genome, usize::MAX, rng);
        }
        genome
    }
}

/// A mutant at rate `rate` (SPEC 11): sinusoids and axes redrawn each with probability m,
/// then with probability 1/2 one structural operator; never the parent itself.
pub fn mutate_direct(
    parent: &DirectGenome,
    rate: MutationRate,
    max_modules: usize,
    rng: &mut impl Rng,
) -> DirectGenome {
    let m = rate.get();
    loop {
        let mut child = parent.clone();
        for node in &mut child.nodes {
            redraw_parameters(node, m, rng);
        }
        if rng.random_bool(0.5) {
            structural(&mut child, max_modules, rng);
        }
        if child != *parent {
            return child;
        }
    }
}

fn redraw_parameters(node: &mut DirectNode, m: f64, rng: &mut impl Rng) {
    let face = node.face;
    if let Module::Servo {
        axis,
        amplitude,
        phase,
    } = &mut node.module
    {
        if rng.random_bool(m) {
            *amplitude = rng.random_range(0.0..=FRAC_PI_3);
        }
        if rng.random_bool(m) {
            *phase = rng.random_range(0.0..TAU);
        }
        if rng.random_bool(m) {
            *axis = perpendicular(face)[rng.random_range(0..2)];
        }
    }
}

/// One of add, remove a leaf, move a leaf, mirror a branch, chosen uniformly.
fn structural(genome: &mut DirectGenome, max_modules: usize, rng: &mut impl Rng) {
    match rng.random_range(0..4) {
        0 => {
            add_module(genome, max_modules, rng);
        }
        1 => {
            if let Some(leaf) = pick_leaf(genome, rng) {
                remove_node(genome, leaf);
            }
        }
        2 => {
            if let Some(leaf) = pick_leaf(genome, rng) {
                move_leaf(genome, leaf, max_modules, rng);
            }
        }
        _ => mirror_branch(genome, max_modules, rng),
    }
}

/// A uniformly chosen leaf (a node nothing is attached to), not the root.
fn pick_leaf(genome: &DirectGenome, rng: &mut impl Rng) -> Option<usize> {
    let parents: HashSet<usize> = genome.nodes.iter().map(|n| n.parent).collect();
    let leaves: Vec<usize> = (1..=genome.nodes.len())
        .filter(|k| !parents.contains(k))
        .collect();
    (!leaves.is_empty()).then(|| leaves[rng.random_range(0..leaves.len())])
}

/// Removes leaf `node`, renumbering the parents of the nodes after it.
fn remove_node(genome: &mut DirectGenome, node: usize) {
    genome.nodes.remove(node - 1);
    for n in &mut genome.nodes {
        if n.parent > node {
            n.parent -= 1;
        }
    }
}

/// Moves leaf `node` to another free face of the body without it.
fn move_leaf(genome: &mut DirectGenome, node: usize, max_modules: usize, rng: &mut impl Rng) {
    let mut without = genome.clone();
    let moved = genome.nodes[node - 1];
    remove_node(&mut without, node);
    // A leaf's parent comes before it, so removing the leaf leaves the parent's number.
    let before = (moved.parent, moved.block, moved.face);
    let free: Vec<(usize, usize, usize)> = free_faces(&without, max_modules)
        .into_iter()
        .filter(|&place| place != before)
        .collect();
    if free.is_empty() {
        return;
    }
    let (parent, block, face) = free[rng.random_range(0..free.len())];
    let module = match moved.module {
        Module::Servo { axis, .. } if Voxel::from(axis).dot(&Voxel::from(FACES[face])) != 0 => {
            random_module_keeping(moved.module, face, rng)
        }
        m => m,
    };
    without.nodes.push(DirectNode {
        parent,
        block,
        face,
        module,
    });
    *genome = without;
}

/// A servo moved to a face its axis lies along takes one of the new face's axes.
fn random_module_keeping(module: Module, face: usize, rng: &mut impl Rng) -> Module {
    match module {
        Module::Servo { amplitude, phase, .. } => Module::Servo {
            axis: perpendicular(face)[rng.random_range(0..2)],
            amplitude,
            phase,
        },
        Module::Cube => Module::Cube,
    }
}

/// Copies a uniformly chosen non-root subtree onto the opposite face of its parent's block,
/// reflected along the attachment axis; the copy keeps only the nodes whose voxels are free.
fn mirror_branch(genome: &mut DirectGenome, max_modules: usize, rng: &mut impl Rng) {
    if genome.nodes.is_empty() {
        return;
    }
    let top = rng.random_range(1..=genome.nodes.len());
    let along = axis_of(Voxel::from(FACES[genome.nodes[top - 1].face])).unwrap_or(0);
    let subtree = subtree(genome, top);
    let mut copy = genome.clone();
    let mut renumbered = std::collections::HashMap::new();
    for &k in &subtree {
        let n = genome.nodes[k - 1];
        let parent = if k == top { n.parent } else { renumbered[&n.parent] };
        let node = DirectNode {
            parent,
            block: n.block,
            face: reflect_face(n.face, along),
            module: reflect_module(n.module, along),
        };
        copy.nodes.push(node);
        renumbered.insert(k, copy.nodes.len());
    }
    // Keep only the copied nodes that were laid, so the copy is added only where it fits.
    let (_, laid) = copy.develop(max_modules);
    let first_copy = genome.nodes.len() + 1;
    let kept: Vec<usize> = (first_copy..=copy.nodes.len())
        .filter(|&k| !laid.blocks[k].is_empty())
        .collect();
    let mut out = genome.clone();
    let mut renumber = std::collections::HashMap::new();
    for k in kept {
        let mut n = copy.nodes[k - 1];
        if n.parent >= first_copy {
            n.parent = renumber[&n.parent];
        }
        out.nodes.push(n);
        renumber.insert(k, out.nodes.len());
    }
    *genome = out;
}

/// Node `top` and every node below it, in node order.
fn subtree(genome: &DirectGenome, top: usize) -> Vec<usize> {
    let mut inside = HashSet::from([top]);
    for k in top + 1..=genome.nodes.len() {
        if inside.contains(&genome.nodes[k - 1].parent) {
            inside.insert(k);
        }
    }
    let mut nodes: Vec<usize> = inside.into_iter().collect();
    nodes.sort_unstable();
    nodes
}

/// The face opposite along axis `along`, other faces unchanged.
fn reflect_face(face: usize, along: usize) -> usize {
    let mut d = FACES[face];
    d[along] = -d[along];
    FACES.iter().position(|f| *f == d).unwrap_or(face)
}

fn reflect_module(module: Module, along: usize) -> Module {
    match module {
        Module::Servo {
            mut axis,
            amplitude,
            phase,
        } => {
            axis[along] = -axis[along];
            Module::Servo {
                axis,
                amplitude,
                phase,
            }
        }
        Module::Cube => Module::Cube,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::direct::DirectError;
    use crate::model::params::{DEFAULT_MAX_MODULES, MAX_NODES};
    use crate::model::rng::slot_rng;
    use proptest::prelude::*;

    /// A genome `mutations` mutants away from a random one.
    fn bred(seed: u64, mutations: usize, max_modules: usize) -> DirectGenome {
        let mut rng = slot_rng(seed, 0);
        let mut genome = DirectGenome::random(&mut rng);
        for _ in 0..mutations {
            genome = mutate_direct(&genome, MutationRate::default(), max_modules, &mut rng);
        }
        genome
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Every genome grows a face-connected body without overlaps, of at most
        /// `max_modules` modules, and is valid.
        #[test]
        fn every_genome_grows_a_connected_body(seed in any::<u64>(), mutations in 0usize..40, max in 1usize..25) {
            let genome = bred(seed, mutations, max);
            prop_assert_eq!(genome.validate(), Ok(()));
            let (plan, laid) = genome.develop(max);
            prop_assert!(plan.is_face_connected());
            let mut voxels: Vec<_> = plan.blocks.iter().map(|b| (b.pos.x, b.pos.y, b.pos.z)).collect();
            voxels.sort_unstable();
            voxels.dedup();
            prop_assert_eq!(voxels.len(), plan.blocks.len(), "two blocks share a voxel");
            prop_assert!(laid.blocks.iter().filter(|b| !b.is_empty()).count() <= max);
            prop_assert_eq!(genome.sinusoids(&laid).len(), plan.hinges().len());
            for &h in &plan.hinges() {
                let b = plan.blocks[h];
                let (axis, forward) = (b.axis.unwrap(), b.forward.unwrap());
                prop_assert_eq!(axis.dot(&forward), 0);
                prop_assert_eq!(plan.blocks[h + 1].pos, b.pos + forward, "the motor follows its hinge");
            }
        }

        /// A mutant always differs from its parent.
        #[test]
        fn every_mutant_differs_from_its_parent(seed in any::<u64>(), mutations in 0usize..20) {
            let parent = bred(seed, mutations, DEFAULT_MAX_MODULES);
            let mut rng = slot_rng(seed, 1);
            let child = mutate_direct(&parent, MutationRate::default(), DEFAULT_MAX_MODULES, &mut rng);
            prop_assert_ne!(child, parent);
        }

        /// A mirrored branch keeps its copy only where its voxels are free: the genome stays
        /// laid without overlaps, and every copied node is expressed.
        #[test]
        fn mirror_keeps_the_copy_where_its_voxels_are_free(seed in any::<u64>(), mutations in 0usize..20) {
            let mut genome = bred(seed, mutations, usize::MAX);
            let before = genome.nodes.len();
            let (old, _) = genome.develop(usize::MAX);
            let mut rng = slot_rng(seed, 2);
            mirror_branch(&mut genome, usize::MAX, &mut rng);
            let (plan, laid) = genome.develop(usize::MAX);
            prop_assert!(plan.is_face_connected());
            prop_assert_eq!(&plan.blocks[..old.blocks.len()], &old.blocks[..], "the original is untouched");
            prop_assert!((before + 1..=genome.nodes.len()).all(|k| !laid.blocks[k].is_empty()));
        }
    }

    /// A servo on the +x face of the root, mirrored: the copy lands on -x with its axis's x
    /// component flipped (a z axis stays z).
    #[test]
    fn a_mirrored_servo_lands_on_the_opposite_face() {
        let servo = Module::Servo {
            axis: [0, 0, 1],
            amplitude: 0.5,
            phase: 1.0,
        };
        let mut genome = DirectGenome {
            nodes: vec![DirectNode {
                parent: 0,
                block: 0,
                face: 0,
                module: servo,
            }],
        };
        mirror_branch(&mut genome, usize::MAX, &mut slot_rng(1, 0));
        assert_eq!(genome.nodes.len(), 2);
        assert_eq!(genome.nodes[1].face, 1);
        let (plan, _) = genome.develop(usize::MAX);
        let positions: Vec<[i32; 3]> = plan.blocks.iter().map(|b| [b.pos.x, b.pos.y, b.pos.z]).collect();
        assert_eq!(
            positions,
            [[0, 0, 0], [1, 0, 0], [2, 0, 0], [-1, 0, 0], [-2, 0, 0]]
        );
    }

    /// Bad trees are refused with what is wrong.
    #[test]
    fn bad_trees_name_the_node() {
        let cube = |parent, block, face| DirectNode {
            parent,
            block,
            face,
            module: Module::Cube,
        };
        let cases = [
            (vec![cube(1, 0, 0)], "parent 1, which does not come before it"),
            (vec![cube(0, 1, 0)], "block 1 of node 0, which has only 1"),
            (vec![cube(0, 0, 6)], "face 6"),
        ];
        for (nodes, says) in cases {
            let e = DirectGenome { nodes }.validate().unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let bad_axis = DirectNode {
            module: Module::Servo {
                axis: [1, 0, 0],
                amplitude: 0.1,
                phase: 0.1,
            },
            ..cube(0, 0, 0)
        };
        let e = DirectGenome {
            nodes: vec![bad_axis],
        }
        .validate()
        .unwrap_err();
        assert!(matches!(e, DirectError::BadAxis { node: 1, .. }), "{e}");
        let many = DirectGenome {
            nodes: vec![cube(0, 0, 0); MAX_NODES + 1],
        };
        assert_eq!(many.validate(), Err(DirectError::TooManyNodes(MAX_NODES + 1)));
    }

    /// At most `max_modules` nodes are expressed, the root counting as one.
    #[test]
    fn max_modules_caps_the_body() {
        let genome = bred(3, 60, usize::MAX);
        let (_, laid) = genome.develop(5);
        assert!(laid.blocks.iter().filter(|b| !b.is_empty()).count() <= 5);
    }
}
