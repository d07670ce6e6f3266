//! `watchmaker render`: pictures of body plans without simulating them. Bevy renders
//! offscreen into an image (no window), with the window's block look, from a fixed
//! three-quarter view, and each picture is read back and saved as PNG; `--sheet` tiles them
//! into one contact sheet.

use crate::build::mesh::{AXIS_ROD, AXIS_SRGB, HINGE_SRGB, MOTOR_SRGB, NOOP_SRGB};
use crate::model::body_plan::BLOCK_EDGE_M;
use crate::model::{BlockKind, BodyPlan};
use crate::sim::assembly::to_vec3;
use bevy::app::SubApps;
use bevy::asset::RenderAssetUsages;
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::RenderPlugin;
use bevy::render::render_resource::{Extent3d, PollType, TextureDimension, TextureFormat, TextureUsages};
use bevy::render::renderer::RenderDevice;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::window::ExitCondition;
use bevy::winit::WinitPlugin;
use std::path::{Path, PathBuf};

/// Updates to wait for one picture to be read back and written before giving up.
const MAX_UPDATES_PER_PICTURE: usize = 120;
/// Frames drawn before each picture is read back.
const WARM_UP_UPDATES: usize = 3;
/// The view: from the front right, above, looking at the body's centre.
const VIEW_DIRECTION: Vec3 = Vec3::new(1.0, 0.8, 1.3);

#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error(
        "no graphics adapter was found (a GPU, or software Vulkan such as Mesa's llvmpipe under xvfb-run)"
    )]
    NoAdapter,
    #[error("{0}: the picture was not written")]
    NotWritten(String),
    #[error("{path}: cannot write the contact sheet: {reason}")]
    Sheet { path: String, reason: String },
}

/// The body plan's blocks, to be spawned.
#[derive(Component)]
struct Shown;

/// An offscreen renderer whose update loop is pumped by hand.
pub struct Renderer {
    apps: SubApps,
    target: RenderTarget,
    size: UVec2,
    look: Look,
}

impl Renderer {
    /// Fails with [`PictureError::NoAdapter`] when wgpu finds no adapter (Bevy panics then).
    pub fn new(size: UVec2) -> Result<Renderer, PictureError> {
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let built = std::panic::catch_unwind(|| Renderer::build(size));
        std::panic::set_hook(hook);
        built.map_err(|_| PictureError::NoAdapter)
    }

    fn build(size: UVec2) -> Renderer {
        let mut app = App::new();
        app.add_plugins(
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: None,
                    exit_condition: ExitCondition::DontExit,
                    ..default()
                })
                .set(RenderPlugin {
                    synchronous_pipeline_compilation: true,
                    ..default()
                })
                .disable::<WinitPlugin>(),
        );
        app.finish();
        app.cleanup();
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
        let target: RenderTarget = app.world_mut().resource_mut::<Assets<Image>>().add(image).into();
        let world = app.world_mut();
        world.insert_resource(ClearColor(Color::srgb(0.93, 0.94, 0.95)));
        world.insert_resource(GlobalAmbientLight {
            brightness: 400.0,
            ..default()
        });
        world.spawn((Camera3d::default(), target.clone(), Transform::IDENTITY));
        world.spawn((
            DirectionalLight {
                illuminance: 6_000.0,
                ..default()
            },
            Transform::from_xyz(2.0, 5.0, 3.0).looking_at(Vec3::ZERO, Vec3::Y),
        ));
        let look = Look::new(app.world_mut());
        Renderer {
            apps: std::mem::take(app.sub_apps_mut()),
            target,
            size,
            look,
        }
    }

    fn update(&mut self) {
        self.apps.update();
        let device = self.apps.main.world().resource::<RenderDevice>();
        let _ = device.wgpu_device().poll(PollType::Wait {
            submission_index: None,
            timeout: None,
        });
    }

    /// Renders `plan` into `path` (PNG), which must not exist yet ([`free_names`]).
    pub fn picture(&mut self, plan: &BodyPlan, path: &Path) -> Result<(), PictureError> {
        let world = self.apps.main.world_mut();
        let old: Vec<Entity> = world
            .query_filtered::<Entity, With<Shown>>()
            .iter(world)
            .collect();
        for e in old {
            world.despawn(e);
        }
        let radius = spawn_blocks(world, &self.look, plan);
        let aspect = self.size.x as f32 / self.size.y.max(1) as f32;
        let distance = 1.05 * radius / (0.4f32).tan() / aspect.min(1.0);
        let mut cameras = world.query_filtered::<&mut Transform, With<Camera3d>>();
        for mut t in cameras.iter_mut(world) {
            *t = Transform::from_translation(VIEW_DIRECTION.normalize() * distance)
                .looking_at(Vec3::ZERO, Vec3::Y);
        }
        // The new meshes reach the render world and their first frame is drawn before the
        // picture is taken (the very first frame of a renderer is still blank).
        for _ in 0..WARM_UP_UPDATES {
            self.update();
        }
        let image = self.target.as_image().cloned().unwrap_or_default();
        let file: PathBuf = path.into();
        self.apps
            .main
            .world_mut()
            .spawn(Screenshot::image(image))
            .observe(save_to_disk(file));
        for _ in 0..MAX_UPDATES_PER_PICTURE {
            self.update();
            if path.is_file() {
                return Ok(());
            }
        }
        Err(PictureError::NotWritten(path.display().to_string()))
    }
}

/// The meshes and materials every picture draws with, made once per renderer.
struct Look {
    cube: Handle<Mesh>,
    /// Axis rods along x, y and z.
    rods: [Handle<Mesh>; 3],
    noop: Handle<StandardMaterial>,
    hinge: Handle<StandardMaterial>,
    motor: Handle<StandardMaterial>,
    axis: Handle<StandardMaterial>,
}

impl Look {
    fn new(world: &mut World) -> Look {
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

/// Spawns the blocks centred on the origin; returns the radius of their bounding sphere.
fn spawn_blocks(world: &mut World, look: &Look, plan: &BodyPlan) -> f32 {
    let (lo, hi) = plan.bounding_box();
    let edge = BLOCK_EDGE_M as f32;
    let centre = (to_vec3(lo) + to_vec3(hi)) / 2.0 * edge;
    let radius = ((to_vec3(hi) - to_vec3(lo)) * edge / 2.0).length() + edge;
    for b in &plan.blocks {
        let at = to_vec3(b.pos) * edge - centre;
        let material = match b.kind {
            BlockKind::Noop => look.noop.clone(),
            BlockKind::Hinge => look.hinge.clone(),
            BlockKind::Motor => look.motor.clone(),
        };
        // Slightly smaller than the grid, so the seams between blocks show.
        let transform = Transform::from_translation(at).with_scale(Vec3::splat(0.96));
        world.spawn((
            Shown,
            Mesh3d(look.cube.clone()),
            MeshMaterial3d(material),
            transform,
        ));
        if let Some(a) = b.axis.and_then(|a| (0..3).find(|&k| a[k] != 0)) {
            let rod = (Mesh3d(look.rods[a].clone()), MeshMaterial3d(look.axis.clone()));
            world.spawn((Shown, rod, Transform::from_translation(at)));
        }
    }
    radius
}

/// Tiles the pictures into one sheet, `columns` wide, in the order given.
pub fn contact_sheet(pictures: &[PathBuf], columns: u32, path: &Path) -> Result<(), PictureError> {
    let fail = |reason: String| PictureError::Sheet {
        path: path.display().to_string(),
        reason,
    };
    let tiles: Vec<image::RgbaImage> = pictures
        .iter()
        .map(|p| {
            image::open(p)
                .map(|i| i.to_rgba8())
                .map_err(|e| fail(format!("{}: {e}", p.display())))
        })
        .collect::<Result<_, _>>()?;
    let (w, h) = tiles.first().map_or((1, 1), |t| t.dimensions());
    let columns = columns.max(1);
    let rows = (tiles.len() as u32).div_ceil(columns).max(1);
    let mut sheet = image::RgbaImage::from_pixel(w * columns, h * rows, image::Rgba([255, 255, 255, 255]));
    for (k, tile) in tiles.iter().enumerate() {
        let (x, y) = ((k as u32 % columns) * w, (k as u32 / columns) * h);
        image::imageops::overlay(&mut sheet, tile, i64::from(x), i64::from(y));
    }
    sheet.save(path).map_err(|e| fail(e.to_string()))
}

/// A PNG path in `dir` for each name, none of them an existing file or another's: `name.png`,
/// else `name-1.png`, `name-2.png`, ...
pub fn free_names(dir: &Path, names: &[String]) -> Vec<PathBuf> {
    let mut taken = std::collections::HashSet::new();
    names
        .iter()
        .map(|name| {
            let path = (0..)
                .map(|n| match n {
                    0 => dir.join(format!("{name}.png")),
                    _ => dir.join(format!("{name}-{n}.png")),
                })
                .find(|p| !p.exists() && !taken.contains(p))
                .unwrap_or_default();
            taken.insert(path.clone());
            path
        })
        .collect()
}
