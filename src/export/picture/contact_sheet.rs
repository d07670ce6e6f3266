//! The contact sheet: pictures tiled in rows, each over a label with its file name and the
//! body's size, drawn with ab_glyph in the Hack typeface that egui already carries.

use super::PictureError;
use super::lettering::{INK, Text, draw_text, width};
use crate::export::blueprint::size_mm;
use crate::model::BodyPlan;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};

const PAPER: Rgba<u8> = Rgba([255, 255, 255, 255]);
/// Space round and between the label's lines, in text heights.
const MARGIN: f32 = 0.3;
/// Paper between tiles and round the sheet, in pixels.
const GUTTER: u32 = 4;

/// One picture of a sheet and the two lines under it.
pub struct Tile {
    pub picture: RgbaImage,
    pub label: [String; 2],
}

/// A tile's label: its file's name, then the body's blocks and bounding box.
pub fn label(name: &str, plan: &BodyPlan) -> [String; 2] {
    let [x, y, z] = size_mm(plan);
    let blocks = plan.blocks.len();
    [
        name.to_string(),
        format!("{blocks} blocks, {x:.0} x {y:.0} x {z:.0} mm"),
    ]
}

/// The tiles, `columns` to a row in the order given, each picture over its label. Tiles
/// take the size of the largest picture.
pub fn contact_sheet(tiles: &[Tile], columns: u32) -> Result<RgbaImage, PictureError> {
    let font = FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).map_err(|_| PictureError::Font)?;
    let w = tiles.iter().map(|t| t.picture.width()).max().unwrap_or(1);
    let h = tiles.iter().map(|t| t.picture.height()).max().unwrap_or(1);
    let text = font.as_scaled(PxScale::from((w as f32 / 20.0).clamp(10.0, 18.0)));
    let line = text.height() * (1.0 + MARGIN);
    let strip = (line * (2.0 + MARGIN)).ceil() as u32;
    let columns = columns.max(1);
    let rows = (tiles.len() as u32).div_ceil(columns).max(1);
    let (cell_w, cell_h) = (w + GUTTER, h + strip + GUTTER);
    let mut sheet = RgbaImage::from_pixel(cell_w * columns + GUTTER, cell_h * rows + GUTTER, PAPER);
    for (k, tile) in tiles.iter().enumerate() {
        let (col, row) = (k as u32 % columns, k as u32 / columns);
        let (x, y) = (GUTTER + col * cell_w, GUTTER + row * cell_h);
        image::imageops::overlay(&mut sheet, &tile.picture, i64::from(x), i64::from(y));
        let left = x as f32 + text.height() * MARGIN;
        let room = w as f32 - 2.0 * text.height() * MARGIN;
        for (n, words) in tile.label.iter().enumerate() {
            let top = (y + h) as f32 + text.height() * MARGIN + n as f32 * line;
            draw_text(&mut sheet, &text, (left, top), &fit(&text, words, room), INK);
        }
    }
    Ok(sheet)
}

/// The tiles' sheet, about as many columns as rows, written as a PNG at `path` or at the
/// first free name after it; returns where.
pub fn write(tiles: &[Tile], path: &Path) -> Result<PathBuf, PictureError> {
    let columns = (tiles.len() as f64).sqrt().ceil() as u32;
    super::write_png(&contact_sheet(tiles, columns)?.into(), path)
}

/// `words` as they are when they fit in `room` pixels, else with their start cut off and an
/// ellipsis in its place (the end of a path is the file's own name).
fn fit(text: &Text, words: &str, room: f32) -> String {
    let mut kept: &str = words;
    let mut shown = kept.to_string();
    while width(text, &shown) > room && !kept.is_empty() {
        let mut chars = kept.chars();
        chars.next();
        kept = chars.as_str();
        shown = format!("…{kept}");
    }
    shown
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tile(colour: [u8; 3], name: &str) -> Tile {
        let [r, g, b] = colour;
        Tile {
            picture: RgbaImage::from_pixel(120, 90, Rgba([r, g, b, 255])),
            label: [name.to_string(), "3 blocks, 150 x 50 x 50 mm".to_string()],
        }
    }

    /// Columns holding ink in the label strip under the first row of pictures.
    fn inked_columns(sheet: &RgbaImage) -> Vec<u32> {
        let strip = GUTTER + 90..(sheet.height() - GUTTER).min(GUTTER + 90 + 20);
        (0..sheet.width())
            .filter(|&x| strip.clone().any(|y| sheet.get_pixel(x, y).0[0] < 128))
            .collect()
    }

    #[test]
    fn each_tile_gets_its_picture_and_a_label_under_it() {
        let tiles = [
            tile([200, 0, 0], "a.ron"),
            tile([0, 0, 200], "b.ron"),
            tile([0, 200, 0], "c.ron"),
        ];
        let sheet = contact_sheet(&tiles, 2).unwrap();
        assert_eq!(sheet.width(), 3 * GUTTER + 240);
        let cell = (sheet.height() - GUTTER) / 2;
        assert!(cell > 90 + 20, "room for two lines under each picture");
        assert_eq!(sheet.get_pixel(10, 10).0, [200, 0, 0, 255]);
        assert_eq!(sheet.get_pixel(140, 10).0, [0, 0, 200, 255]);
        assert_eq!(sheet.get_pixel(10, cell + 10).0, [0, 200, 0, 255]);
        assert_eq!(sheet.get_pixel(140, cell + 10).0, [255; 4], "no fourth tile");
        let inked = inked_columns(&sheet);
        assert!(inked.iter().any(|&x| x < 124) && inked.iter().any(|&x| x >= 128));
    }

    #[test]
    fn a_name_too_long_for_its_tile_is_cut_short_and_stays_in_its_tile() {
        let long = "a-genome-file-name-far-too-long-for-one-small-tile.ron";
        let sheet = contact_sheet(&[tile([0, 0, 0], long), tile([0, 0, 0], "b")], 2).unwrap();
        let first: Vec<u32> = inked_columns(&sheet).into_iter().filter(|&x| x < 128).collect();
        assert!(
            !first.is_empty() && first.iter().all(|&x| x < 124),
            "ink leaves its tile: {first:?}"
        );
        let font = FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).unwrap();
        let text = font.as_scaled(PxScale::from(10.0));
        let cut = fit(&text, long, 100.0);
        assert!(cut.starts_with('…') && cut.ends_with("tile.ron"), "{cut}");
        assert!(width(&text, &cut) <= 100.0, "{cut}");
        assert_eq!(fit(&text, "short", 100.0), "short");
    }
}
