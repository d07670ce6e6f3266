//! What a picture shows, shared by `watchmaker render` and the window's contact sheet: the
//! window's block look, the light, the background and the fixed three-quarter view.

use crate::build::mesh::{AXIS_ROD, AXIS_SRGB, HINGE_SRGB, MOTOR_SRGB, NOOP_SRGB};
use crate::model::body_plan::{BLOCK_EDGE_M, axis_of};
use crate::model::{BlockKind, BodyPlan};
use crate::sim::assembly::to_vec3;
use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};

/// The view: from the front right, above, looking at the body's centre.
const VIEW_DIRECTION: Vec3 = Vec3::new(1.0, 0.8, 1.3);
/// Half the vertical field of view of Bevy's default perspective, in radians.
const HALF_FOV: f32 = 0.4;
pub const BACKGROUND: Color = Color::srgb(0.93, 0.94, 0.95);
/// One shape of a picture: a block, or a hinge's axis rod.
pub type BlockBundle = (Mesh3d, MeshMaterial3d<StandardMaterial>, Transform);

/// The meshes and materials every picture draws with, made once.
#[derive(Resource)]
pub struct Look {
    cube: Handle<Mesh>,
    /// Axis rods along x, y and z.
    rods: [Handle<Mesh>; 3],
    noop: Handle<StandardMaterial>,
    hinge: Handle<StandardMaterial>,
    motor: Handle<StandardMaterial>,
    axis: Handle<StandardMaterial>,
}

impl FromWorld for Look {
    fn from_world(world: &mut World) -> Look {
        let edge = BLOCK_EDGE_M as f32;
        let (t, l) = (AXIS_ROD.0 * edge, AXIS_ROD.1 * edge);
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        let cube = meshes.add(Cuboid::new(edge, edge, edge));
        let rods = [
            meshes.add(Cuboid::new(l, t, t)),
            meshes.add(Cuboid::new(t, l, t)),
            meshes.add(Cuboid::new(t, t, l)),
        ];
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let [noop, hinge, motor, axis] = [NOOP_SRGB, HINGE_SRGB, MOTOR_SRGB, AXIS_SRGB].map(|[r, g, b]| {
            materials.add(StandardMaterial {
                base_color: Color::srgb(r, g, b),
                perceptual_roughness: 0.8,
                ..default()
            })
        });
        Look {
            cube,
            rods,
            noop,
            hinge,
            motor,
            axis,
        }
    }
}

impl Look {
    /// The blocks of `plan` centred on the origin, hinges with their axis rod, and the radius
    /// of their bounding sphere.
    pub fn blocks(&self, plan: &BodyPlan) -> (Vec<BlockBundle>, f32) {
        let (lo, hi) = plan.bounding_box();
        let edge = BLOCK_EDGE_M as f32;
        let centre = (to_vec3(lo) + to_vec3(hi)) / 2.0 * edge;
        let radius = ((to_vec3(hi) - to_vec3(lo)) * edge / 2.0).length() + edge;
        let mut shapes = Vec::new();
        for b in &plan.blocks {
            let at = to_vec3(b.pos) * edge - centre;
            let material = match b.kind {
                BlockKind::Noop => self.noop.clone(),
                BlockKind::Hinge => self.hinge.clone(),
                BlockKind::Motor => self.motor.clone(),
            };
            // Slightly smaller than the grid, so the seams between blocks show.
            let transform = Transform::from_translation(at).with_scale(Vec3::splat(0.96));
            shapes.push((Mesh3d(self.cube.clone()), MeshMaterial3d(material), transform));
            if let Some(a) = b.axis.and_then(axis_of) {
                let rod = (Mesh3d(self.rods[a].clone()), MeshMaterial3d(self.axis.clone()));
                shapes.push((rod.0, rod.1, Transform::from_translation(at)));
            }
        }
        (shapes, radius)
    }
}

/// The camera of the fixed view, far enough out to frame a sphere of `radius` round the
/// origin in a picture of `size`.
pub fn view(radius: f32, size: UVec2) -> Transform {
    let aspect = size.x as f32 / size.y.max(1) as f32;
    let distance = 1.05 * radius / HALF_FOV.tan() / aspect.min(1.0);
    Transform::from_translation(VIEW_DIRECTION.normalize() * distance).looking_at(Vec3::ZERO, Vec3::Y)
}

/// The one light of a picture, from above the front right.
pub fn light() -> (DirectionalLight, Transform) {
    (
        DirectionalLight {
            illuminance: 6_000.0,
            ..default()
        },
        Transform::from_xyz(2.0, 5.0, 3.0).looking_at(Vec3::ZERO, Vec3::Y),
    )
}

/// An image a camera can render into and a screenshot can read back.
pub fn target(size: UVec2) -> Image {
    let mut image = Image::new_uninit(
        Extent3d {
            width: size.x,
            height: size.y,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.texture_descriptor.usage |= TextureUsages::RENDER_ATTACHMENT;
    image
}
