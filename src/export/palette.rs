//! The one look of a block wherever it is drawn: in the window, in `render`'s pictures and
//! the window's contact sheets, and in the exported glTF. Colours say the kind (noop grey,
//! hinge orange, motor blue), a dark rod marks a hinge's axis, and blocks are drawn a little
//! smaller than the grid so the seams between them show.

use crate::model::{BLOCK_EDGE_M, BlockKind};
use bevy::prelude::*;

/// Block colours, sRGB.
pub const NOOP_SRGB: [f32; 3] = [0.80, 0.82, 0.86];
pub const HINGE_SRGB: [f32; 3] = [0.96, 0.62, 0.16];
pub const MOTOR_SRGB: [f32; 3] = [0.16, 0.42, 0.86];
pub const AXIS_SRGB: [f32; 3] = [0.10, 0.10, 0.12];
/// Glow of the robot under the pointer and of the selected one.
pub const HOVERED_SRGB: [f32; 3] = [0.70, 0.86, 1.0];
pub const SELECTED_SRGB: [f32; 3] = [1.0, 0.84, 0.20];
pub const ROUGHNESS: f32 = 0.6;
/// A block is drawn this fraction of its size.
pub const BLOCK_GAP: f32 = 0.94;
/// The axis rod: its thickness and length as fractions of a block's edge.
pub const AXIS_ROD: (f32, f32) = (0.18, 1.12);

pub fn srgb(kind: BlockKind) -> [f32; 3] {
    match kind {
        BlockKind::Noop => NOOP_SRGB,
        BlockKind::Hinge => HINGE_SRGB,
        BlockKind::Motor => MOTOR_SRGB,
    }
}

pub fn colour([r, g, b]: [f32; 3]) -> Color {
    Color::srgb(r, g, b)
}

/// How a robot is drawn in the window: plain, under the pointer, or chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Highlight {
    Plain,
    Hovered,
    Selected,
}

/// One shape to spawn: a block, or a hinge's axis rod.
pub type MeshPiece = (Mesh3d, MeshMaterial3d<StandardMaterial>, Transform);

/// The meshes and materials of the look, made once.
#[derive(Resource)]
pub struct Palette {
    /// A unit cube and a unit cylinder along y, scaled per use.
    pub cube: Handle<Mesh>,
    pub rod: Handle<Mesh>,
    /// Per kind (noop, hinge, motor) and highlight (plain, hovered, selected).
    blocks: [[Handle<StandardMaterial>; 3]; 3],
    pub axis: Handle<StandardMaterial>,
}

impl FromWorld for Palette {
    fn from_world(world: &mut World) -> Self {
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        let cube = meshes.add(Cuboid::new(1.0, 1.0, 1.0));
        let rod = meshes.add(Cylinder::new(0.5, 1.0));
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let mut material = |rgb: [f32; 3], glow: Option<[f32; 3]>| {
            materials.add(StandardMaterial {
                base_color: colour(rgb),
                perceptual_roughness: ROUGHNESS,
                emissive: glow.map_or(LinearRgba::BLACK, |g| colour(g).to_linear() * 0.2),
                ..default()
            })
        };
        let blocks = [NOOP_SRGB, HINGE_SRGB, MOTOR_SRGB].map(|c| {
            [
                material(c, None),
                material(c, Some(HOVERED_SRGB)),
                material(c, Some(SELECTED_SRGB)),
            ]
        });
        let axis = material(AXIS_SRGB, None);
        Palette {
            cube,
            rod,
            blocks,
            axis,
        }
    }
}

impl Palette {
    pub fn block(&self, kind: BlockKind, highlight: Highlight) -> Handle<StandardMaterial> {
        let k = match kind {
            BlockKind::Noop => 0,
            BlockKind::Hinge => 1,
            BlockKind::Motor => 2,
        };
        self.blocks[k][highlight as usize].clone()
    }

    /// A block (or a hinge half) of `half_extents` at `at`, drawn `BLOCK_GAP` of its size.
    pub fn cuboid(&self, kind: BlockKind, at: Vec3, half_extents: Vec3) -> MeshPiece {
        let transform = Transform::from_translation(at).with_scale(2.0 * half_extents * BLOCK_GAP);
        (
            Mesh3d(self.cube.clone()),
            MeshMaterial3d(self.block(kind, Highlight::Plain)),
            transform,
        )
    }

    /// A hinge's axis rod along `axis` through `at`.
    pub fn axis_rod(&self, axis: Vec3, at: Vec3) -> MeshPiece {
        let edge = BLOCK_EDGE_M as f32;
        let transform = Transform {
            translation: at,
            rotation: Quat::from_rotation_arc(Vec3::Y, axis.normalize()),
            scale: Vec3::new(AXIS_ROD.0, AXIS_ROD.1, AXIS_ROD.0) * edge,
        };
        (
            Mesh3d(self.rod.clone()),
            MeshMaterial3d(self.axis.clone()),
            transform,
        )
    }
}
