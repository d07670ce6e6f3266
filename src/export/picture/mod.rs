//! `watchmaker render`: pictures of body plans without simulating them. Bevy renders
//! offscreen into an image (no window), in the palette's look, from a fixed three-quarter
//! view, and each picture is read back and saved as PNG; `--sheet` tiles them into one
//! labelled contact sheet.

pub mod contact_sheet;
pub mod figure;
pub mod framing;
pub mod lettering;

use super::palette::Palette;
use crate::files::FileError;
use crate::model::BodyPlan;
use bevy::app::SubApps;
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::RenderPlugin;
use bevy::render::render_resource::PollType;
use bevy::render::renderer::RenderDevice;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::window::ExitCondition;
use bevy::winit::WinitPlugin;
use image::buffer::ConvertBuffer;
use image::{DynamicImage, RgbaImage};
use std::path::{Path, PathBuf};

/// Updates to wait for one picture to be read back and written before giving up.
const MAX_UPDATES_PER_PICTURE: usize = 120;
/// Frames drawn before each picture is read back.
const WARM_UP_UPDATES: usize = 3;

#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error(
        "no graphics adapter was found (a GPU, or software Vulkan such as Mesa's llvmpipe under xvfb-run)"
    )]
    NoAdapter,
    #[error("{0}: the picture was not drawn")]
    NotDrawn(String),
    #[error("the label typeface does not load")]
    Font,
    #[error("{path}: cannot encode the picture: {source}")]
    Encode { path: String, source: image::ImageError },
    #[error("{0}")]
    Sheet(#[from] FileError),
}

/// The body plan's blocks, to be spawned.
#[derive(Component)]
struct Shown;

/// The picture a screenshot read back.
#[derive(Resource)]
struct Captured(Image);

/// An offscreen renderer whose update loop is pumped by hand.
pub struct Renderer {
    apps: SubApps,
    target: RenderTarget,
    size: UVec2,
    palette: Palette,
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
        let world = app.world_mut();
        let target: RenderTarget = world
            .resource_mut::<Assets<Image>>()
            .add(framing::target(size))
            .into();
        world.insert_resource(ClearColor(framing::BACKGROUND));
        world.insert_resource(GlobalAmbientLight {
            brightness: 400.0,
            ..default()
        });
        world.spawn((Camera3d::default(), target.clone(), Transform::IDENTITY));
        world.spawn(framing::light());
        let palette = Palette::from_world(world);
        Renderer {
            apps: std::mem::take(app.sub_apps_mut()),
            target,
            size,
            palette,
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

    /// Renders `plan` and reads the picture back; `name` says which in an error.
    pub fn picture(&mut self, plan: &BodyPlan, name: &str) -> Result<RgbaImage, PictureError> {
        let world = self.apps.main.world_mut();
        let old: Vec<Entity> = world
            .query_filtered::<Entity, With<Shown>>()
            .iter(world)
            .collect();
        for e in old {
            world.despawn(e);
        }
        let (shapes, radius) = framing::body(&self.palette, plan);
        world.spawn_batch(shapes.into_iter().map(|shape| (Shown, shape)));
        let view = framing::view(radius, self.size);
        let mut cameras = world.query_filtered::<&mut Transform, With<Camera3d>>();
        for mut t in cameras.iter_mut(world) {
            *t = view;
        }
        // The new meshes reach the render world and their first frame is drawn before the
        // picture is taken (the very first frame of a renderer is still blank).
        for _ in 0..WARM_UP_UPDATES {
            self.update();
        }
        let image = self.target.as_image().cloned().unwrap_or_default();
        self.apps
            .main
            .world_mut()
            .spawn(Screenshot::image(image))
            .observe(|captured: On<ScreenshotCaptured>, mut commands: Commands| {
                commands.insert_resource(Captured(captured.image.clone()));
            });
        for _ in 0..MAX_UPDATES_PER_PICTURE {
            self.update();
            if let Some(Captured(image)) = self.apps.main.world_mut().remove_resource() {
                return rgba(&image).ok_or_else(|| PictureError::NotDrawn(name.to_string()));
            }
        }
        Err(PictureError::NotDrawn(name.to_string()))
    }
}

/// A read-back picture as an image of 8-bit RGBA.
pub fn rgba(image: &Image) -> Option<RgbaImage> {
    Some(image.clone().try_into_dynamic().ok()?.to_rgba8())
}

/// Writes `image` as a PNG at `path`, or at the first free name after it (`-1`, `-2`, ...);
/// returns where.
pub fn write_png(image: &DynamicImage, path: &Path) -> Result<PathBuf, PictureError> {
    let mut png = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(|source| PictureError::Encode {
            path: path.display().to_string(),
            source,
        })?;
    Ok(crate::files::write_new(path, png.get_ref())?)
}

/// A body plan to draw, and the genome file it grew from.
pub struct DrawnBody {
    pub file: PathBuf,
    pub plan: BodyPlan,
}

/// `watchmaker render`: a PNG of each subject in `dir`, named after its file (`-1`, `-2`, ...
/// when taken), and with `sheet` their contact sheet; returns the paths written, in order.
pub fn render(
    subjects: &[DrawnBody],
    dir: &Path,
    size: UVec2,
    sheet: bool,
) -> Result<Vec<PathBuf>, PictureError> {
    let mut renderer = Renderer::new(size)?;
    let (mut paths, mut tiles) = (Vec::new(), Vec::new());
    for s in subjects {
        // As given: files of different folders often share a name.
        let name = s.file.display().to_string();
        let picture = renderer.picture(&s.plan, &name)?;
        let stem = s.file.file_stem().and_then(|n| n.to_str()).unwrap_or("robot");
        // RGB, as Bevy's own screenshots are saved.
        let rgb: image::RgbImage = picture.convert();
        paths.push(write_png(&rgb.into(), &dir.join(format!("{stem}.png")))?);
        if sheet {
            tiles.push(contact_sheet::Tile {
                picture,
                label: contact_sheet::label(&name, &s.plan),
            });
        }
    }
    if sheet {
        paths.push(contact_sheet::write(&tiles, &dir.join("sheet.png"))?);
    }
    Ok(paths)
}
