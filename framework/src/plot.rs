//! Plots for `labs bench`, drawn by the `plotters` crate: points and curves on
//! linear or log axes, with readable tick labels, a legend and markers, written as
//! PNG and SVG. The text is egui's bundled Ubuntu Light (no system font needed).

use crate::{err, Result};
use image::{Rgb, RgbImage};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub struct Series {
    pub name: String,
    pub color: [u8; 3],
    pub points: Vec<(f64, f64)>,
    /// Join the points in order (a curve), or only mark them.
    pub line: bool,
}

pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    /// A log y axis (its lower bound the smallest value, not 0).
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// Distinct colours for series, in order.
pub const PALETTE: [[u8; 3]; 11] = [
    [31, 119, 180],
    [214, 39, 40],
    [44, 160, 44],
    [255, 127, 14],
    [148, 103, 189],
    [23, 190, 207],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [0, 0, 0],
];

/// The family every text of a plot is set in, registered once.
const FONT: &str = "sans-serif";

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // egui's default text face, which the workspace already ships.
        let _ = plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

fn rgb([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

/// The range of the finite values of `v` (of the positive ones on a log axis),
/// widened by 5 % (a factor on a log axis) so that no marker sits on the frame.
fn range(v: impl Iterator<Item = f64>, log: bool, from_zero: bool) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite() && (!log || *x > 0.0))
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let (lo, hi) = if lo > hi { (1.0, 10.0) } else { (lo, hi) };
    if log {
        let (lo, hi) = if lo == hi {
            (lo / 2.0, hi * 2.0)
        } else {
            (lo, hi)
        };
        (lo / 1.2, hi * 1.2)
    } else {
        let lo = if from_zero { lo.min(0.0) } else { lo };
        let pad = ((hi - lo) * 0.05).max(1e-12);
        (
            if from_zero && lo == 0.0 {
                0.0
            } else {
                lo - pad
            },
            hi + pad,
        )
    }
}

impl Plot {
    /// The plot as a `width × height` picture.
    pub fn render(&self, width: u32, height: u32) -> Result<RgbImage> {
        let mut buf = vec![255u8; (width * height * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(|e| err!("plot: {e}"))?;
        }
        RgbImage::from_raw(width, height, buf).ok_or_else(|| err!("plot: buffer size"))
    }

    /// Writes the plot as `path` (PNG) and beside it as SVG.
    pub fn write(&self, path: &Path, (width, height): (u32, u32)) -> Result<()> {
        self.render(width, height)?
            .save(path)
            .map_err(|e| err!("{}: {e}", path.display()))?;
        let svg = path.with_extension("svg");
        let root = SVGBackend::new(&svg, (width, height)).into_drawing_area();
        self.draw(&root)?;
        root.present().map_err(|e| err!("{}: {e}", svg.display()))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        register_font();
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| err!("plot: {e}");
        root.fill(&WHITE).map_err(e)?;
        let all = || self.series.iter().flat_map(|s| s.points.iter().copied());
        let (x0, x1) = range(all().map(|p| p.0), self.log_x, false);
        let (y0, y1) = range(all().map(|p| p.1), self.log_y, !self.log_y);
        let mut chart = ChartBuilder::on(root);
        chart
            .caption(&self.title, (FONT, 17))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64);
        // The four axis kinds are four coordinate types: one generic body.
        macro_rules! body {
            ($x:expr, $y:expr) => {{
                let mut c = chart.build_cartesian_2d($x, $y).map_err(e)?;
                c.configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .label_style((FONT, 13))
                    .axis_desc_style((FONT, 14))
                    .light_line_style(RGBColor(235, 235, 235))
                    .draw()
                    .map_err(e)?;
                for s in &self.series {
                    let color = rgb(s.color);
                    let pts: Vec<(f64, f64)> = s
                        .points
                        .iter()
                        .copied()
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .collect();
                    if s.line {
                        c.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                            .map_err(e)?;
                    }
                    c.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())))
                        .map_err(e)?
                        .label(&s.name)
                        .legend(move |(x, y)| Circle::new((x + 6, y), 4, color.filled()));
                }
                c.configure_series_labels()
                    .label_font((FONT, 13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(190, 190, 190))
                    .position(SeriesLabelPosition::UpperRight)
                    .draw()
                    .map_err(e)?;
            }};
        }
        match (self.log_x, self.log_y) {
            (false, false) => body!(x0..x1, y0..y1),
            (true, false) => body!((x0..x1).log_scale(), y0..y1),
            (false, true) => body!(x0..x1, (y0..y1).log_scale()),
            (true, true) => body!((x0..x1).log_scale(), (y0..y1).log_scale()),
        }
        Ok(())
    }
}

/// Writes `s` onto `img` with its top left corner at `(x, y)`, in the plots' face
/// (labels on pictures: the panels of a montage).
pub fn text(img: &mut RgbImage, x: i32, y: i32, s: &str, color: Rgb<u8>) -> Result<()> {
    register_font();
    let (w, h) = img.dimensions();
    let root = BitMapBackend::with_buffer(img.as_mut(), (w, h)).into_drawing_area();
    let style = (FONT, 18).into_font().color(&rgb(color.0));
    root.draw_text(s, &style, (x, y))
        .map_err(|e| err!("text: {e}"))?;
    root.present().map_err(|e| err!("text: {e}"))
}
