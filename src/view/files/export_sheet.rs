//! Export chosen's contact sheet. The window's own renderer draws each exported robot into
//! an image, framed as `watchmaker render` frames it, on a render layer of its own so the
//! arena and the other pictures stay out of it; the pictures are read back, labelled and
//! tiled into `sheet.png` in the export folder.

use super::SheetWanted;
use crate::export::palette::Palette;
use crate::export::picture::contact_sheet::{self as contact, Tile};
use crate::export::picture::{self, PictureError, framing};
use crate::model::GENERATION_SIZE;
use crate::view::ActionSet;
use crate::view::actions::Status;
use bevy::camera::RenderTarget;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use image::RgbaImage;
use std::path::PathBuf;

const PICTURE_SIZE: UVec2 = UVec2::new(320, 240);
/// Frames between asking for the pictures still missing (a picture taken before its meshes
/// and pipelines are ready shows only the background, and is asked for again).
const FRAMES_PER_TRY: u32 = 5;
/// Frames after which a sheet whose pictures did not all arrive is given up.
const MAX_FRAMES: u32 = 600;
/// Sheets whose layers may be in use at once (layer 0 is the arena's).
const LAYER_SETS: usize = 32;

/// One contact sheet being drawn; its pictures' cameras (in tile order), lights and blocks
/// are its children.
#[derive(Component)]
struct Sheet {
    folder: PathBuf,
    frames: u32,
}

/// The camera drawing one picture of its parent sheet, and the picture once read back.
#[derive(Component)]
struct SheetCamera {
    image: Handle<Image>,
    label: [String; 2],
    picture: Option<RgbaImage>,
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Palette>().add_systems(
        Update,
        (start, ask_for_pictures, finish)
            .chain()
            .after(ActionSet::CarryOut),
    );
}

fn start(
    mut wanted: MessageReader<SheetWanted>,
    mut commands: Commands,
    palette: Res<Palette>,
    mut images: ResMut<Assets<Image>>,
    mut sheets_started: Local<usize>,
) {
    for w in wanted.read() {
        let first_layer = 1 + (*sheets_started % LAYER_SETS) * GENERATION_SIZE;
        *sheets_started += 1;
        let sheet = Sheet {
            folder: w.folder.clone(),
            frames: 0,
        };
        let parent = (
            Name::new("Contact sheet"),
            sheet,
            Transform::default(),
            Visibility::Visible,
        );
        commands.spawn(parent).with_children(|c| {
            for (index, (name, plan)) in w.robots.iter().enumerate() {
                let layer = RenderLayers::layer(first_layer + index);
                let image = images.add(framing::target(PICTURE_SIZE));
                let (shapes, radius) = framing::body(&palette, plan);
                c.spawn((
                    Camera3d::default(),
                    Camera {
                        order: -1 - index as isize,
                        clear_color: ClearColorConfig::Custom(framing::BACKGROUND),
                        ..default()
                    },
                    RenderTarget::from(image.clone()),
                    framing::view(radius, PICTURE_SIZE),
                    layer.clone(),
                    SheetCamera {
                        image,
                        label: contact::label(name, plan),
                        picture: None,
                    },
                ));
                c.spawn((framing::light(), layer.clone()));
                for shape in shapes {
                    c.spawn((shape, layer.clone()));
                }
            }
        });
    }
}

/// Every few frames, a screenshot of each picture not yet read back.
fn ask_for_pictures(
    mut sheets: Query<(&mut Sheet, &Children)>,
    cameras: Query<(Entity, &SheetCamera)>,
    mut commands: Commands,
) {
    for (mut sheet, children) in &mut sheets {
        sheet.frames += 1;
        if sheet.frames % FRAMES_PER_TRY != 0 {
            continue;
        }
        for (camera, c) in cameras.iter_many(children) {
            if c.picture.is_some() {
                continue;
            }
            commands.spawn(Screenshot::image(c.image.clone())).observe(
                move |captured: On<ScreenshotCaptured>, mut cameras: Query<&mut SheetCamera>| {
                    // A late answer to an earlier request must not undo a good picture.
                    if let Ok(mut c) = cameras.get_mut(camera)
                        && c.picture.is_none()
                    {
                        c.picture = drawn(&captured.image);
                    }
                },
            );
        }
    }
}

/// The picture, unless it shows nothing but the background yet.
fn drawn(image: &Image) -> Option<RgbaImage> {
    let picture = picture::rgba(image)?;
    let corner = *picture.get_pixel(0, 0);
    picture.pixels().any(|p| *p != corner).then_some(picture)
}

/// Tiles a sheet once all its pictures are in (or gives it up), and removes its scene.
fn finish(
    sheets: Query<(Entity, &Sheet, &Children)>,
    cameras: Query<&SheetCamera>,
    mut commands: Commands,
    mut status: ResMut<Status>,
) {
    for (entity, sheet, children) in &sheets {
        let tiles: Option<Vec<Tile>> = cameras
            .iter_many(children)
            .map(|c| {
                c.picture.clone().map(|picture| Tile {
                    picture,
                    label: c.label.clone(),
                })
            })
            .collect();
        let written = match tiles {
            Some(tiles) => contact::write(&tiles, &sheet.path()),
            None if sheet.frames >= MAX_FRAMES => {
                Err(PictureError::NotDrawn(sheet.path().display().to_string()))
            }
            None => continue,
        };
        match written {
            Ok(path) => status.ok(format!("contact sheet written to {}", path.display())),
            Err(e) => status.fail(format!("Contact sheet failed: {e}")),
        }
        commands.entity(entity).despawn();
    }
}

impl Sheet {
    /// Where it goes (or the first free name after it).
    fn path(&self) -> PathBuf {
        self.folder.join("sheet.png")
    }
}
