//! Figures for the command line: curves with their bands (as seeds/003's Figure 5), drawn by
//! plotters into a bitmap, with the axes' numbers, the labels and the legend lettered in
//! afterwards (plotters' own text needs system fonts).

use super::PictureError;
use super::lettering::{INK, Text, draw_text, width};
use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use image::{RgbImage, Rgba, RgbaImage};
use plotters::prelude::*;

/// One curve: its name, colour and (x, median, p25, p75) points, x increasing.
pub struct Band {
    pub name: String,
    pub colour: [u8; 3],
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// What the axes say.
pub struct Axes {
    pub title: String,
    pub x: String,
    pub y: String,
}

const SIZE: (u32, u32) = (900, 560);
const MARGIN: (u32, u32, u32, u32) = (80, 30, 50, 60); // left, right, top, bottom
const TICKS: usize = 5;

/// The bands' medians as lines over their interquartile areas.
pub fn bands(bands: &[Band], axes: &Axes) -> Result<RgbaImage, PictureError> {
    let font = FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).map_err(|_| PictureError::Font)?;
    let text = font.as_scaled(PxScale::from(15.0));
    let (x_max, y_min, y_max) = extent(bands);
    let mut buffer = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    let ticks = plot(&mut buffer, bands, (x_max, y_min, y_max)).map_err(PictureError::NotDrawn)?;
    let rgb = RgbImage::from_raw(SIZE.0, SIZE.1, buffer)
        .ok_or_else(|| PictureError::NotDrawn("the figure".into()))?;
    let mut picture: RgbaImage = image::DynamicImage::ImageRgb8(rgb).into_rgba8();
    letter(&mut picture, &text, bands, axes, &ticks);
    Ok(picture)
}

/// The largest x and the range of y over every band (y from 0 unless a value is below).
fn extent(bands: &[Band]) -> (f64, f64, f64) {
    let all = bands.iter().flat_map(|b| &b.points);
    let x_max = all.clone().map(|p| p.0).fold(1.0, f64::max);
    let y_max = all
        .clone()
        .map(|p| p.3.max(p.1))
        .fold(f64::MIN_POSITIVE, f64::max)
        * 1.05;
    let y_min = all.map(|p| p.2.min(p.1)).fold(0.0, f64::min);
    (x_max, y_min, y_max)
}

/// Where the tick numbers go: (pixel, value) on each axis.
struct Ticks {
    x: Vec<((i32, i32), f64)>,
    y: Vec<((i32, i32), f64)>,
}

fn plot(buffer: &mut [u8], bands: &[Band], (x_max, y_min, y_max): (f64, f64, f64)) -> Result<Ticks, String> {
    let root = BitMapBackend::with_buffer(buffer, SIZE).into_drawing_area();
    let (left, right, top, bottom) = MARGIN;
    let mut chart = ChartBuilder::on(&root)
        .margin_left(left)
        .margin_right(right)
        .margin_top(top)
        .margin_bottom(bottom)
        .build_cartesian_2d(0.0..x_max, y_min..y_max)
        .map_err(|e| e.to_string())?;
    let grid = RGBColor(225, 228, 232);
    let mut ticks = Ticks {
        x: Vec::new(),
        y: Vec::new(),
    };
    for k in 0..=TICKS {
        let (x, y) = (
            x_max * k as f64 / TICKS as f64,
            y_min + (y_max - y_min) * k as f64 / TICKS as f64,
        );
        let lines = [vec![(x, y_min), (x, y_max)], vec![(0.0, y), (x_max, y)]];
        chart
            .draw_series(lines.into_iter().map(|l| PathElement::new(l, grid)))
            .map_err(|e| e.to_string())?;
        ticks.x.push((chart.backend_coord(&(x, y_min)), x));
        ticks.y.push((chart.backend_coord(&(0.0, y)), y));
    }
    for band in bands {
        let [r, g, b] = band.colour;
        let colour = RGBColor(r, g, b);
        let outline: Vec<(f64, f64)> = band
            .points
            .iter()
            .map(|p| (p.0, p.3))
            .chain(band.points.iter().rev().map(|p| (p.0, p.2)))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.22).filled())))
            .map_err(|e| e.to_string())?;
        let median = band.points.iter().map(|p| (p.0, p.1));
        chart
            .draw_series(LineSeries::new(median, colour.stroke_width(3)))
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(ticks)
}

/// The title, the axes' names and numbers, and the legend.
fn letter(picture: &mut RgbaImage, text: &Text, bands: &[Band], axes: &Axes, ticks: &Ticks) {
    let (left, _, top, bottom) = MARGIN;
    let h = text.height();
    draw_text(picture, text, (left as f32, 4.0), &axes.title, INK);
    for &((px, py), x) in &ticks.x {
        let words = format!("{x:.0}");
        draw_text(
            picture,
            text,
            (px as f32 - width(text, &words) / 2.0, py as f32 + 6.0),
            &words,
            INK,
        );
    }
    for &((px, py), y) in &ticks.y {
        let words = format!("{y:.2}");
        draw_text(
            picture,
            text,
            (px as f32 - width(text, &words) - 8.0, py as f32 - h / 2.0),
            &words,
            INK,
        );
    }
    let x_label_at = (SIZE.0 as f32 - width(text, &axes.x)) / 2.0;
    draw_text(
        picture,
        text,
        (x_label_at, (SIZE.1 - bottom) as f32 + 1.6 * h),
        &axes.x,
        INK,
    );
    // Above the plot, under the title.
    draw_text(picture, text, (6.0, top as f32 - 1.3 * h), &axes.y, INK);
    for (k, band) in bands.iter().enumerate() {
        let (x, y) = (left + 20, top + 12 + k as u32 * (h as u32 + 8));
        let [r, g, b] = band.colour;
        for dx in 0..24 {
            for dy in 0..4 {
                picture.put_pixel(x + dx, y + h as u32 / 2 + dy - 2, Rgba([r, g, b, 255]));
            }
        }
        draw_text(picture, text, ((x + 32) as f32, y as f32), &band.name, INK);
    }
}
