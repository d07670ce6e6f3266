//! The grid every organism grows on (SPEC 4): voxels, their six faces, and which blocks of a
//! body share a face. Growth, the body plan, the measures and the blueprint all read it.

use nalgebra::Vector3;
use std::collections::HashMap;

/// A grid cell's integer coordinates. Y is up, as in Bevy.
pub type Voxel = Vector3<i32>;

/// The six face directions of a voxel.
pub const FACES: [[i32; 3]; 6] = [
    [1, 0, 0],
    [-1, 0, 0],
    [0, 1, 0],
    [0, -1, 0],
    [0, 0, 1],
    [0, 0, -1],
];

/// The grid axis (0 x, 1 y, 2 z) a direction along one axis points along; None for zero.
pub fn axis_of(d: Voxel) -> Option<usize> {
    (0..3).find(|&a| d[a] != 0)
}

/// A voxel's coordinates as floats, for the layers that place things in metres.
pub fn to_f32(v: Voxel) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// The blocks sharing a face with `pos`, each with the direction from `pos` to it.
pub fn face_neighbours(
    index: &HashMap<Voxel, usize>,
    pos: Voxel,
) -> impl Iterator<Item = (usize, Voxel)> + '_ {
    FACES.iter().filter_map(move |f| {
        let d = Voxel::from(*f);
        index.get(&(pos + d)).map(|&n| (n, d))
    })
}
