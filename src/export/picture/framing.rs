//! How a picture is framed, shared by `watchmaker render` and the window's contact sheet: the
//! body centred in the palette's look, the light, the background and the fixed three-quarter
//! view.

use crate::export::palette::{MeshPiece, Palette};
use crate::model::{BLOCK_EDGE_M, BlockKind, BodyPlan, to_f32};
use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};

/// The view: from the front right, above, looking at the body's centre.
const VIEW_DIRECTION: Vec3 = Vec3::new(1.0, 0.8, 1.3);
/// Half the vertical field of view of Bevy's default perspective, in radians.
const HALF_FOV: f32 = 0.4;
pub const BACKGROUND: Color = Color::srgb(0.93, 0.94, 0.95);

/// The blocks of `plan` centred on the origin in the palette's look, hinges with their axis
/// rod, and the radius of their bounding sphere.
pub fn body(palette: &Palette, plan: &BodyPlan) -> (Vec<MeshPiece>, f32) {
    let (lo, hi) = plan.bounding_box();
    let edge = BLOCK_EDGE_M as f32;
    let at = |v| Vec3::from_array(to_f32(v)) * edge;
    let centre = (at(lo) + at(hi)) / 2.0;
    let radius = ((at(hi) - at(lo)) / 2.0).length() + edge;
    let mut shapes = Vec::new();
    for b in &plan.blocks {
        let place = at(b.pos) - centre;
        shapes.push(palette.cuboid(b.kind, place, Vec3::splat(edge / 2.0)));
        if let Some(axis) = b.axis.filter(|_| b.kind == BlockKind::Hinge) {
            shapes.push(palette.axis_rod(Vec3::from_array(to_f32(axis)), place));
        }
    }
    (shapes, radius)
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
