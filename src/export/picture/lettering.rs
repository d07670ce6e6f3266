//! Text drawn into pictures with ab_glyph, in the Hack typeface that egui already carries:
//! the contact sheet's labels and the figures' axes and legends.

use ab_glyph::{Font, FontRef, GlyphId, PxScaleFont, ScaleFont, point};
use image::RgbaImage;

/// The labels' dark grey.
pub const INK: [f32; 3] = [40.0, 44.0, 52.0];

pub type Text<'f> = PxScaleFont<&'f FontRef<'static>>;

/// How wide `words` are set in `text`, in pixels.
pub fn width(text: &Text, words: &str) -> f32 {
    let ids: Vec<GlyphId> = words.chars().map(|c| text.glyph_id(c)).collect();
    let kerning: f32 = ids.windows(2).map(|p| text.kern(p[0], p[1])).sum();
    ids.iter().map(|&id| text.h_advance(id)).sum::<f32>() + kerning
}

/// Draws `words` in `ink` with the top of their line at `at`.
pub fn draw_text(sheet: &mut RgbaImage, text: &Text, at: (f32, f32), words: &str, ink: [f32; 3]) {
    let baseline = at.1 + text.ascent();
    let mut x = at.0;
    let mut previous: Option<GlyphId> = None;
    for c in words.chars() {
        let id = text.glyph_id(c);
        x += previous.map_or(0.0, |p| text.kern(p, id));
        let glyph = id.with_scale_and_position(text.scale(), point(x, baseline));
        x += text.h_advance(id);
        previous = Some(id);
        let Some(outline) = text.font().outline_glyph(glyph) else {
            continue;
        };
        let corner = outline.px_bounds().min;
        outline.draw(|gx, gy, coverage| {
            let (px, py) = (corner.x as i64 + i64::from(gx), corner.y as i64 + i64::from(gy));
            blend(sheet, px, py, coverage, ink);
        });
    }
}

/// Mixes `ink` into the pixel at (`x`, `y`) by `coverage`; pixels off the sheet are left.
fn blend(sheet: &mut RgbaImage, x: i64, y: i64, coverage: f32, ink: [f32; 3]) {
    let (Ok(x), Ok(y)) = (u32::try_from(x), u32::try_from(y)) else {
        return;
    };
    let Some(pixel) = sheet.get_pixel_mut_checked(x, y) else {
        return;
    };
    let a = coverage.clamp(0.0, 1.0);
    for (c, ink) in pixel.0.iter_mut().zip(ink) {
        *c = (f32::from(*c) * (1.0 - a) + ink * a).round() as u8;
    }
}
