//! PNG line plots — a run's gauge and melt curves (`png/curves.png`) and the validation
//! documents' figures — on `plotters` with a bundled font (DejaVu Sans, the crate's
//! `assets/fonts/`) so that text renders on a machine without system fonts. The text is
//! drawn with `ab_glyph` by `Canvas`, a wrapper of plotters' bitmap backend.

use ab_glyph::{Font, FontRef, OutlinedGlyph, ScaleFont, point};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};
use std::ops::Range;
use std::path::Path;

/// Pixels of one panel (width, height).
const PANEL: (u32, u32) = (760, 540);

/// Colours of the series (Okabe–Ito, distinguishable with colour-blindness), by style index.
const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// The bundled font's file.
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// One curve: its legend name, its `(x, y)` points in order, and its style index, which picks
/// the colour and the marker shape (circle, triangle, square, diamond; wrapping).
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points, joined by a line in this order and marked each.
    pub points: Vec<(f64, f64)>,
    /// Style index: the same index gives the same colour and marker in every panel.
    pub style: usize,
}

/// One chart: title, axis labels, axis scales and its curves. On a logarithmic axis the
/// points with a coordinate `≤ 0` are left out.
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Logarithmic horizontal axis.
    pub log_x: bool,
    /// Logarithmic vertical axis.
    pub log_y: bool,
    /// The curves.
    pub series: Vec<Series>,
}

/// Draws `panels` in a grid `columns` wide (row by row) and writes the PNG to `path`
/// atomically (temporary file, then rename), like `write_csv`.
pub fn line_plot(path: &Path, columns: usize, panels: &[Panel]) -> Result<(), String> {
    let font = FontRef::try_from_slice(FONT).map_err(|e| format!("bundled font: {e}"))?;
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let (width, height) = (PANEL.0 * columns as u32, PANEL.1 * rows as u32);
    let mut pixels = vec![0u8; 3 * width as usize * height as usize];
    {
        let inner = BitMapBackend::with_buffer(&mut pixels, (width, height));
        let root = Canvas { inner, font }.into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, panel) in root.split_evenly((rows, columns)).iter().zip(panels) {
            draw(area, panel)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    let tmp = path.with_extension("png.tmp");
    let file =
        std::fs::File::create(&tmp).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut w| w.write_image_data(&pixels).and_then(|()| w.finish()))
        .map_err(|e| format!("cannot encode {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot rename to {}: {e}", path.display()))
}

/// Plotters' bitmap backend with text drawn by `ab_glyph` from one font (plotters' own
/// `ab_glyph` text ignores the glyphs' side bearings and misplaces small glyphs such as `.`).
struct Canvas<'a> {
    /// Everything but text goes here.
    inner: BitMapBackend<'a>,
    /// The font of all text.
    font: FontRef<'static>,
}

/// The bitmap backend's error.
type BitmapError = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

impl Canvas<'_> {
    /// The outlines of `text` at `size` pixels, laid out on one line from the origin with the
    /// top of the line at `y = 0`, and the line's size (width, height).
    fn layout(&self, text: &str, size: f64) -> (Vec<OutlinedGlyph>, (f32, f32)) {
        let font = self.font.as_scaled(size as f32);
        let (mut x, mut previous) = (0.0f32, None);
        let mut glyphs = Vec::new();
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = previous {
                x += font.kern(p, id);
            }
            let glyph = id.with_scale_and_position(font.scale(), point(x, font.ascent()));
            glyphs.extend(self.font.outline_glyph(glyph));
            x += font.h_advance(id);
            previous = Some(id);
        }
        (glyphs, (x, font.height()))
    }
}

impl DrawingBackend for Canvas<'_> {
    type ErrorType = BitmapError;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        at: BackendCoord,
        colour: BackendColor,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.draw_pixel(at, colour)
    }

    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.draw_path(path, style)
    }

    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vertices: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        self.inner.fill_polygon(vertices, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        at: BackendCoord,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        let colour = style.color();
        let (glyphs, (width, height)) = self.layout(text, style.size());
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let transform = style.transform();
        let mut coverage = Vec::new();
        for glyph in &glyphs {
            let corner = glyph.px_bounds().min;
            glyph.draw(|x, y, c| {
                let x = (corner.x + x as f32 + dx).round() as i32;
                let y = (corner.y + y as f32 + dy).round() as i32;
                coverage.push((transform.transform(x, y), c));
            });
        }
        for ((x, y), c) in coverage {
            let alpha = colour.alpha * f64::from(c.min(1.0));
            let pixel = BackendColor {
                alpha,
                rgb: colour.rgb,
            };
            self.inner.draw_pixel((at.0 + x, at.1 + y), pixel)?;
        }
        Ok(())
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<BitmapError>> {
        let (_, (width, height)) = self.layout(text, style.size());
        Ok((width.ceil() as u32, height.ceil() as u32))
    }
}

/// Whether `v` can be drawn on an axis (finite, and positive on a logarithmic one).
fn drawable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// One axis: its range and scale, with ticks at 1, 2 or 5 × 10ⁿ on a linear axis and at
/// mantissas 1–9, 1/2/5 or 1 per decade on a logarithmic one, the densest that fits.
#[derive(Clone)]
struct Axis {
    range: Range<f64>,
    log: bool,
}

impl Axis {
    /// The axis of one coordinate of the drawable points of `panel`, padded: by 5% of the
    /// span on a linear axis, by a factor 1.5 on a logarithmic one.
    fn of(panel: &Panel, coord: fn(&(f64, f64)) -> f64, log: bool) -> Axis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in panel.series.iter().flat_map(|s| &s.points) {
            if drawable(p.0, panel.log_x) && drawable(p.1, panel.log_y) {
                lo = lo.min(coord(p));
                hi = hi.max(coord(p));
            }
        }
        let range = if lo > hi {
            1.0..10.0
        } else if log {
            lo / 1.5..hi * 1.5
        } else {
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                0.1 * lo.abs().max(1.0)
            };
            lo - pad..hi + pad
        };
        Axis { range, log }
    }

    /// Position of `v` along the axis, 0 at the start and 1 at the end.
    fn fraction(&self, v: f64) -> f64 {
        let Range { start, end } = self.range;
        if self.log {
            (v / start).ln() / (end / start).ln()
        } else {
            (v - start) / (end - start)
        }
    }

    /// The smallest step 1, 2 or 5 × 10ⁿ with at most `max` multiples within the range.
    fn step(&self, max: usize) -> f64 {
        let span = self.range.end - self.range.start;
        let mut decade = 10f64.powf((span / max as f64).log10().floor());
        loop {
            for m in [1.0, 2.0, 5.0] {
                if self.multiples(m * decade).len() <= max {
                    return m * decade;
                }
            }
            decade *= 10.0;
        }
    }

    /// The multiples of `step` within the range.
    fn multiples(&self, step: f64) -> Vec<f64> {
        let first = (self.range.start / step).ceil() as i64;
        let last = (self.range.end / step).floor() as i64;
        (first..=last).map(|k| k as f64 * step).collect()
    }

    /// The values `m × 10ⁿ` (`m` in `mantissas`, every `every`-th decade) within the range.
    fn decades(&self, mantissas: &[f64], every: i32) -> Vec<f64> {
        let first = self.range.start.log10().floor() as i32;
        let last = self.range.end.log10().ceil() as i32;
        (first..=last)
            .filter(|e| e.rem_euclid(every) == 0)
            .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| self.range.contains(v))
            .collect()
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        limit.0 + (self.fraction(*value) * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let max = hint.max_num_points().max(1);
        let fits = |v: &Vec<f64>| v.len() <= max;
        if self.log {
            const SETS: [&[f64]; 3] = [
                &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
                &[1.0, 2.0, 5.0],
                &[1.0],
            ];
            let candidates = SETS.iter().map(|m| self.decades(m, 1));
            let sparse = [2, 5, 10, 20, 50]
                .into_iter()
                .map(|every| self.decades(&[1.0], every));
            candidates.chain(sparse).find(fits).unwrap_or_default()
        } else {
            let bold = self.step(hint.bold_points().max(1));
            let light = [5.0, 2.0].map(|d| self.multiples(bold / d));
            let light = light
                .into_iter()
                .filter(|_| hint.weight().allow_light_points());
            light
                .chain([self.multiples(bold)])
                .find(fits)
                .unwrap_or_default()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// A tick label: plain decimals between 0.01 and 10⁴, powers of ten otherwise.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let s = format!("{v:.1e}");
        s.replace(".0e", "e")
    }
}

/// Draws one panel into `area`.
fn draw(area: &DrawingArea<Canvas<'_>, Shift>, panel: &Panel) -> Result<(), String> {
    let x = Axis::of(panel, |p| p.0, panel.log_x);
    let y = Axis::of(panel, |p| p.1, panel.log_y);
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(x.clone(), y.clone())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
        .max_light_lines(3)
        .draw()
        .map_err(err)?;
    for s in &panel.series {
        let colour = COLOURS[s.style % COLOURS.len()];
        let line = colour.stroke_width(2);
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| drawable(p.0, panel.log_x) && drawable(p.1, panel.log_y))
            .collect();
        chart
            .draw_series(LineSeries::new(points.iter().copied(), line))
            .map_err(err)?;
        let (outline, legend) = (marker(s.style % 4, 0), marker(s.style % 4, 14));
        let fill = colour.filled();
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&p| EmptyElement::at(p) + Polygon::new(outline.clone(), fill)),
            )
            .map_err(err)?
            .label(&s.name)
            .legend(move |(px, py)| {
                EmptyElement::at((px, py))
                    + PathElement::new(vec![(0, 0), (28, 0)], line)
                    + Polygon::new(legend.clone(), fill)
            });
    }
    chart
        .configure_series_labels()
        .position(legend_corner(panel, &x, &y))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font(("sans-serif", legend_font(panel)))
        .legend_area_size(40)
        .draw()
        .map_err(err)
}

/// The legend's font size: 15, or 11 where a name is longer than 60 characters (a panel of
/// long case names would push its legend out of the chart).
fn legend_font(panel: &Panel) -> u32 {
    let longest = panel
        .series
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    if longest > 60 { 11 } else { 15 }
}

/// The corner of the panel for the legend: the one with the least drawn in the 40% × 40%
/// of the chart next to it (upper right on a tie), counting a point 4 and each of the 7 samples
/// inside each line segment between points 1.
fn legend_corner(panel: &Panel, x: &Axis, y: &Axis) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let mut marks = Vec::new();
    for s in &panel.series {
        let drawn: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|p| drawable(p.0, panel.log_x) && drawable(p.1, panel.log_y))
            .map(|p| (x.fraction(p.0), y.fraction(p.1)))
            .collect();
        marks.extend(drawn.iter().map(|&p| (p, 4)));
        for w in drawn.windows(2) {
            let along = |t: f64| {
                (
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                )
            };
            marks.extend((1..8).map(|k| (along(f64::from(k) / 8.0), 1)));
        }
    }
    let near = |f: f64, high: bool| if high { f > 0.6 } else { f < 0.4 };
    let count = |right: bool, upper: bool| -> usize {
        marks
            .iter()
            .filter(|((fx, fy), _)| near(*fx, right) && near(*fy, upper))
            .map(|(_, weight)| weight)
            .sum()
    };
    let best = corners
        .into_iter()
        .min_by_key(|&(_, right, upper)| count(right, upper));
    best.map_or(SeriesLabelPosition::UpperRight, |c| c.0)
}

/// The outline of marker shape `shape` (0 circle, 1 triangle, 2 square, 3 diamond) in
/// pixels about its point, shifted right by `dx` pixels.
fn marker(shape: usize, dx: i32) -> Vec<(i32, i32)> {
    let polar = |n: usize, r: f64, turn: f64| -> Vec<(i32, i32)> {
        (0..n)
            .map(|k| {
                let a = turn + std::f64::consts::TAU * k as f64 / n as f64;
                ((r * a.cos()).round() as i32, (r * a.sin()).round() as i32)
            })
            .collect()
    };
    let outline = match shape {
        0 => polar(16, 5.0, 0.0),
        1 => polar(3, 6.5, -std::f64::consts::FRAC_PI_2),
        2 => vec![(-5, -5), (5, -5), (5, 5), (-5, 5)],
        _ => polar(4, 6.5, 0.0),
    };
    outline.into_iter().map(|(x, y)| (x + dx, y)).collect()
}
