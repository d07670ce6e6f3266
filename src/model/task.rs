//! Tasks (SPEC 13): the ground a robot is dropped on and what it is scored for. The arena is
//! plain data, computed from the task and the robot's footprint as dropped; the sim builds
//! it into the robot's own world. Coordinates are the sim's: y up, metres.

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Margin around the robot's footprint that stays level in every arena.
pub const START_MARGIN_M: f64 = 0.05;
/// How far past the start square an arena reaches (Chebyshev distance); beyond it, the plane.
pub const ARENA_REACH_M: f64 = 2.5;
/// Width of one terrace of `steps`.
pub const TERRACE_WIDTH_M: f64 = 0.20;
/// Rise of one terrace of `steps` (two fifths of a block).
pub const TERRACE_RISE_M: f64 = 0.02;
/// Terraces of `steps`; the last reaches on to the arena's edge.
pub const TERRACES: u32 = 10;
/// Spacing of `rough`'s height field nodes.
pub const FIELD_SPACING_M: f64 = 0.10;
/// Highest bump of `rough`.
pub const FIELD_BUMP_M: f64 = 0.03;
/// The seed of `rough` when none is named.
pub const DEFAULT_ROUGH_SEED: u64 = 1;
/// `push`'s ball.
pub const BALL_RADIUS_M: f64 = 0.05;
pub const BALL_MASS_KG: f64 = 0.10;
/// Gap between the robot's footprint and the ball, along +x.
pub const BALL_GAP_M: f64 = 0.01;

/// What a robot is dropped on and scored for. Written as on the command line (`flat`,
/// `steps`, `rough:7`, `push`) in every file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Task {
    /// The plane.
    #[default]
    Flat,
    /// Square terraces rising away from the start in every direction.
    Steps,
    /// A height field of bumps drawn from `seed`.
    Rough { seed: u64 },
    /// The plane and a ball beside the robot, scored by how far the ball goes.
    Push,
}

impl Task {
    /// One of each arena, the rough one at its default seed.
    pub const ALL: [Task; 4] = [
        Task::Flat,
        Task::Steps,
        Task::Rough {
            seed: DEFAULT_ROUGH_SEED,
        },
        Task::Push,
    ];

    pub fn is_flat(&self) -> bool {
        *self == Task::Flat
    }

    /// The arena's name without its seed.
    pub fn name(self) -> &'static str {
        match self {
            Task::Flat => "flat",
            Task::Steps => "steps",
            Task::Rough { .. } => "rough",
            Task::Push => "push",
        }
    }

    /// Whether the arena has a ball, and so a `push` fitness.
    pub fn has_ball(self) -> bool {
        self == Task::Push
    }
}

impl std::fmt::Display for Task {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Task::Rough { seed } => write!(f, "rough:{seed}"),
            other => f.write_str(other.name()),
        }
    }
}

/// A task that is not `flat`, `steps`, `rough`, `rough:SEED` or `push`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown task {0:?}: flat, steps, rough[:SEED] (SEED a whole number) or push")]
pub struct UnknownTask(pub String);

impl std::str::FromStr for Task {
    type Err = UnknownTask;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let unknown = || UnknownTask(s.to_string());
        match s.split_once(':') {
            Some(("rough", seed)) => seed
                .parse()
                .map(|seed| Task::Rough { seed })
                .map_err(|_| unknown()),
            Some(_) => Err(unknown()),
            None => match s {
                "flat" => Ok(Task::Flat),
                "steps" => Ok(Task::Steps),
                "rough" => Ok(Task::Rough {
                    seed: DEFAULT_ROUGH_SEED,
                }),
                "push" => Ok(Task::Push),
                _ => Err(unknown()),
            },
        }
    }
}

impl From<Task> for String {
    fn from(task: Task) -> String {
        task.to_string()
    }
}

impl TryFrom<String> for Task {
    type Error = UnknownTask;

    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

/// The horizontal box of a robot's blocks as dropped: its centre and half extents along x
/// and z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    pub centre_x: f64,
    pub centre_z: f64,
    pub half_x: f64,
    pub half_z: f64,
}

/// A static box of the arena.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Cuboid {
    pub centre: [f64; 3],
    pub half_extents: [f64; 3],
}

/// Heights on a square grid: node (i, j) stands at x = origin[0] + i spacing,
/// z = origin[1] + j spacing, `heights_m[i][j]` above the plane; bilinear triangles between.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeightField {
    pub origin: [f64; 2],
    pub spacing_m: f64,
    pub heights_m: Vec<Vec<f64>>,
}

/// `push`'s ball, resting on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Ball {
    pub centre: [f64; 3],
    pub radius_m: f64,
    pub mass_kg: f64,
}

/// What one robot is dropped into, besides the plane: centred on its drop point `p`, level
/// within `r_m` of it (Chebyshev distance).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Arena {
    pub task: Task,
    pub p: [f64; 3],
    pub r_m: f64,
    pub cuboids: Vec<Cuboid>,
    pub height_field: Option<HeightField>,
    pub ball: Option<Ball>,
}

impl Arena {
    /// The arena of `task` for a robot whose blocks, as dropped, cover `footprint`.
    pub fn of(task: Task, footprint: Footprint) -> Arena {
        let p = [footprint.centre_x, 0.0, footprint.centre_z];
        let r_m = footprint.half_x.max(footprint.half_z) + START_MARGIN_M;
        let mut arena = Arena {
            task,
            p,
            r_m,
            cuboids: Vec::new(),
            height_field: None,
            ball: None,
        };
        match task {
            Task::Flat => {}
            Task::Steps => arena.cuboids = (1..=TERRACES).flat_map(|k| terrace(p, r_m, k)).collect(),
            Task::Rough { seed } => arena.height_field = Some(rough_field(p, r_m, seed)),
            Task::Push => {
                arena.ball = Some(Ball {
                    centre: [
                        p[0] + footprint.half_x + BALL_GAP_M + BALL_RADIUS_M,
                        BALL_RADIUS_M,
                        p[2],
                    ],
                    radius_m: BALL_RADIUS_M,
                    mass_kg: BALL_MASS_KG,
                })
            }
        }
        arena
    }

    /// Half the side of the square the arena covers, about `p`.
    pub fn half_side_m(&self) -> f64 {
        self.r_m + ARENA_REACH_M
    }

    /// Height of the ground at (x, z): the plane, a terrace's top or the field's surface.
    pub fn ground_height(&self, x: f64, z: f64) -> f64 {
        let on_cuboids = self
            .cuboids
            .iter()
            .filter(|c| {
                (x - c.centre[0]).abs() <= c.half_extents[0] && (z - c.centre[2]).abs() <= c.half_extents[2]
            })
            .map(|c| c.centre[1] + c.half_extents[1])
            .fold(0.0, f64::max);
        let on_field = self.height_field.as_ref().map_or(0.0, |f| f.height(x, z));
        on_cuboids.max(on_field)
    }
}

/// Terrace `k` of `steps` (1 to [`TERRACES`]): its square ring about `p`, from
/// R + (k - 1) w to R + k w (the last to the arena's edge), as four boxes from the plane up
/// to k rises: two full-width strips along x, two between them along z.
fn terrace(p: [f64; 3], r_m: f64, k: u32) -> [Cuboid; 4] {
    let inner = r_m + f64::from(k - 1) * TERRACE_WIDTH_M;
    let outer = match k {
        TERRACES => r_m + ARENA_REACH_M,
        _ => r_m + f64::from(k) * TERRACE_WIDTH_M,
    };
    let top = TERRACE_RISE_M * f64::from(k);
    let (middle, half_width) = ((inner + outer) / 2.0, (outer - inner) / 2.0);
    let strip_along_x = |sign: f64| Cuboid {
        centre: [p[0], top / 2.0, p[2] + sign * middle],
        half_extents: [outer, top / 2.0, half_width],
    };
    let strip_along_z = |sign: f64| Cuboid {
        centre: [p[0] + sign * middle, top / 2.0, p[2]],
        half_extents: [half_width, top / 2.0, inner],
    };
    [
        strip_along_x(-1.0),
        strip_along_x(1.0),
        strip_along_z(-1.0),
        strip_along_z(1.0),
    ]
}

/// `rough`'s field about `p`: nodes every [`FIELD_SPACING_M`] out to the arena's edge, 0 in
/// the start square, elsewhere each its own draw of `seed` and its grid coordinates.
fn rough_field(p: [f64; 3], r_m: f64, seed: u64) -> HeightField {
    let n = ((r_m + ARENA_REACH_M) / FIELD_SPACING_M).ceil() as i64;
    let level = |i: i64| (i as f64 * FIELD_SPACING_M).abs() <= r_m;
    let heights_m = (-n..=n)
        .map(|i| {
            (-n..=n)
                .map(|j| match level(i) && level(j) {
                    true => 0.0,
                    false => node_height(seed, i, j),
                })
                .collect()
        })
        .collect();
    let corner = n as f64 * FIELD_SPACING_M;
    HeightField {
        origin: [p[0] - corner, p[2] - corner],
        spacing_m: FIELD_SPACING_M,
        heights_m,
    }
}

/// Node (i, j)'s height, uniform in [0, FIELD_BUMP_M]: a generator of its own, seeded by the
/// field's seed and the node's coordinates, so no node depends on how many others there are.
fn node_height(seed: u64, i: i64, j: i64) -> f64 {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&i.to_le_bytes());
    key[16..24].copy_from_slice(&j.to_le_bytes());
    let mut rng = crate::model::SeededRng::from_seed(key);
    rng.random_range(0.0..=FIELD_BUMP_M)
}

impl HeightField {
    /// Nodes along each side.
    pub fn side(&self) -> usize {
        self.heights_m.len()
    }

    /// The surface at (x, z): bilinear between the four nodes around it (Rapier's two
    /// triangles agree with it on the nodes and the cell's edges), 0 off the field.
    pub fn height(&self, x: f64, z: f64) -> f64 {
        let u = (x - self.origin[0]) / self.spacing_m;
        let v = (z - self.origin[1]) / self.spacing_m;
        let last = (self.side() - 1) as f64;
        if !(0.0..=last).contains(&u) || !(0.0..=last).contains(&v) {
            return 0.0;
        }
        let (i, j) = (
            (u.floor() as usize).min(self.side() - 2),
            (v.floor() as usize).min(self.side() - 2),
        );
        let (a, b) = (u - i as f64, v - j as f64);
        let h = &self.heights_m;
        (1.0 - a) * (1.0 - b) * h[i][j]
            + a * (1.0 - b) * h[i + 1][j]
            + (1.0 - a) * b * h[i][j + 1]
            + a * b * h[i + 1][j + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn footprint(x: f64, z: f64, half_x: f64, half_z: f64) -> Footprint {
        Footprint {
            centre_x: x,
            centre_z: z,
            half_x,
            half_z,
        }
    }

    #[test]
    fn tasks_read_as_they_are_written() {
        for task in Task::ALL.into_iter().chain([Task::Rough { seed: 77 }]) {
            assert_eq!(task.to_string().parse::<Task>(), Ok(task));
        }
        assert_eq!("rough".parse::<Task>(), Ok(Task::Rough { seed: 1 }));
        for bad in ["stairs", "rough:abc", "rough:", "steps:2", "Flat", ""] {
            assert!(bad.parse::<Task>().is_err(), "{bad}");
        }
    }

    #[test]
    fn terrace_k_rises_k_steps_on_its_ring() {
        let (px, pz, r) = (3.0, -1.5, 0.25 + START_MARGIN_M);
        let arena = Arena::of(Task::Steps, footprint(px, pz, 0.25, 0.1));
        assert!((arena.r_m - r).abs() < 1e-12);
        assert_eq!(arena.cuboids.len(), 40);
        for k in 1..=TERRACES {
            let inner = r + f64::from(k - 1) * TERRACE_WIDTH_M;
            let outer = if k == TERRACES {
                r + ARENA_REACH_M
            } else {
                r + f64::from(k) * TERRACE_WIDTH_M
            };
            let top = TERRACE_RISE_M * f64::from(k);
            // Just inside the ring, in the middle of it and at its outer edge, in every
            // direction: the ground is k rises up.
            for d in [inner + 1e-6, (inner + outer) / 2.0, outer - 1e-6] {
                for (dx, dz) in [(d, 0.0), (-d, 0.3 * d), (0.5 * d, d), (-d, -d), (0.2, -d)] {
                    let h = arena.ground_height(px + dx, pz + dz);
                    assert!((h - top).abs() < 1e-12, "k {k} at ({dx}, {dz}): {h}");
                }
            }
        }
        assert_eq!(
            arena.ground_height(px + r - 1e-6, pz - r + 1e-6),
            0.0,
            "the start square is level"
        );
        assert_eq!(
            arena.ground_height(px + r + ARENA_REACH_M + 0.01, pz),
            0.0,
            "beyond the arena, the plane"
        );
        for c in &arena.cuboids {
            assert!(
                (c.centre[1] - c.half_extents[1]).abs() < 1e-12,
                "every terrace stands on the plane"
            );
        }
    }

    #[test]
    fn the_rough_field_is_level_at_the_start_and_bumpy_up_to_three_centimetres_elsewhere() {
        let arena = Arena::of(Task::Rough { seed: 1 }, footprint(0.7, 0.2, 0.12, 0.31));
        let field = arena.height_field.as_ref().unwrap();
        let n = (field.side() / 2) as i64;
        assert!(
            n as f64 * FIELD_SPACING_M >= arena.half_side_m(),
            "the field reaches the arena's edge"
        );
        let mut bumps = 0;
        for (i, row) in field.heights_m.iter().enumerate() {
            for (j, &h) in row.iter().enumerate() {
                let x = field.origin[0] + i as f64 * FIELD_SPACING_M - arena.p[0];
                let z = field.origin[1] + j as f64 * FIELD_SPACING_M - arena.p[2];
                if x.abs() <= arena.r_m && z.abs() <= arena.r_m {
                    assert_eq!(h, 0.0, "a start-square node at ({x}, {z})");
                } else {
                    assert!((0.0..=FIELD_BUMP_M).contains(&h));
                    bumps += usize::from(h > 0.0);
                }
            }
        }
        assert!(
            bumps > 1000,
            "the field outside the start square is not flat: {bumps}"
        );
    }

    #[test]
    fn two_robots_meet_the_same_field_about_their_starts_and_another_seed_another() {
        let field = |task, x, z| Arena::of(task, footprint(x, z, 0.2, 0.2)).height_field.unwrap();
        let (a, b) = (
            field(Task::Rough { seed: 4 }, 0.0, 0.0),
            field(Task::Rough { seed: 4 }, 5.3, -2.1),
        );
        assert_eq!(a.heights_m, b.heights_m);
        assert!((b.origin[0] - a.origin[0] - 5.3).abs() < 1e-12);
        let c = field(Task::Rough { seed: 5 }, 0.0, 0.0);
        assert_ne!(a.heights_m, c.heights_m);
        // A wider robot's field reaches two nodes further (0.45 + 2.5 m against 0.25 + 2.5 m)
        // and agrees node for node where both have bumps.
        let wide = Arena::of(Task::Rough { seed: 4 }, footprint(0.0, 0.0, 0.4, 0.4))
            .height_field
            .unwrap();
        assert_eq!((a.side(), wide.side()), (57, 61));
        assert_eq!(wide.heights_m[2][2..59], a.heights_m[0][..]);
    }

    #[test]
    fn the_ball_rests_a_centimetre_beyond_the_footprint_along_x() {
        for (half_x, half_z) in [(0.1, 0.3), (0.35, 0.05)] {
            let arena = Arena::of(Task::Push, footprint(1.0, -2.0, half_x, half_z));
            let ball = arena.ball.unwrap();
            assert!((ball.centre[0] - ball.radius_m - (1.0 + half_x) - 0.01).abs() < 1e-12);
            assert_eq!([ball.centre[1], ball.centre[2]], [0.05, -2.0]);
            assert_eq!((ball.radius_m, ball.mass_kg), (0.05, 0.10));
            assert!(arena.cuboids.is_empty() && arena.height_field.is_none());
        }
        let flat = Arena::of(Task::Flat, footprint(0.0, 0.0, 0.1, 0.1));
        assert!(flat.cuboids.is_empty() && flat.height_field.is_none() && flat.ball.is_none());
    }
}
