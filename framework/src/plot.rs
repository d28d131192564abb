//! Small PNG plots for `labs bench`: points and lines on linear or log axes, with
//! a built-in 3×5 pixel font so that no font file is needed.

use image::{Rgb, RgbImage};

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

const SCALE: u32 = 2;
const MARGIN_L: u32 = 90;
const MARGIN_B: u32 = 50;
const MARGIN_T: u32 = 34;
const MARGIN_R: u32 = 20;

impl Plot {
    pub fn render(&self, width: u32, height: u32) -> RgbImage {
        let mut img = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
        let pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let tx = |x: f64| if self.log_x { x.max(1e-300).log10() } else { x };
        let (mut x0, mut x1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| {
            (a.min(tx(p.0)), b.max(tx(p.0)))
        });
        let ty = |y: f64| if self.log_y { y.max(1e-300).log10() } else { y };
        let start = if self.log_y { f64::MAX } else { 0.0 };
        let (mut y0, mut y1) = pts.iter().fold((start, f64::MIN), |(a, b), p| {
            (a.min(ty(p.1)), b.max(ty(p.1)))
        });
        if pts.is_empty() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if x1 - x0 < 1e-12 {
            (x0, x1) = (x0 - 0.5, x1 + 0.5);
        }
        if y1 - y0 < 1e-12 {
            y1 = y0 + 1.0;
        }
        let pad = (x1 - x0) * 0.05;
        let y_pad = (y1 - y0) * 0.08;
        (x0, x1, y1) = (x0 - pad, x1 + pad, y1 + y_pad);
        if self.log_y {
            y0 -= y_pad;
        }
        let (pw, ph) = (width - MARGIN_L - MARGIN_R, height - MARGIN_T - MARGIN_B);
        let px = |x: f64| MARGIN_L as f64 + (tx(x) - x0) / (x1 - x0) * pw as f64;
        let py = |y: f64| (MARGIN_T + ph) as f64 - (ty(y) - y0) / (y1 - y0) * ph as f64;
        let grey = Rgb([200, 200, 200]);
        let black = Rgb([0, 0, 0]);
        for i in 0..=5 {
            let f = i as f64 / 5.0;
            let (gx, gy) = (
                MARGIN_L as f64 + f * pw as f64,
                MARGIN_T as f64 + f * ph as f64,
            );
            line(
                &mut img,
                (gx, MARGIN_T as f64),
                (gx, (MARGIN_T + ph) as f64),
                grey,
            );
            line(
                &mut img,
                (MARGIN_L as f64, gy),
                ((MARGIN_L + pw) as f64, gy),
                grey,
            );
            let xv = x0 + f * (x1 - x0);
            let xv = if self.log_x { 10f64.powf(xv) } else { xv };
            let label = number(xv);
            text(
                &mut img,
                gx as i64 - text_width(&label) as i64 / 2,
                (MARGIN_T + ph + 8) as i64,
                &label,
                black,
            );
            let yv = y1 - f * (y1 - y0);
            let label = number(if self.log_y { 10f64.powf(yv) } else { yv });
            text(
                &mut img,
                MARGIN_L as i64 - 6 - text_width(&label) as i64,
                gy as i64 - 5,
                &label,
                black,
            );
        }
        line(
            &mut img,
            (MARGIN_L as f64, MARGIN_T as f64),
            (MARGIN_L as f64, (MARGIN_T + ph) as f64),
            black,
        );
        line(
            &mut img,
            (MARGIN_L as f64, (MARGIN_T + ph) as f64),
            ((MARGIN_L + pw) as f64, (MARGIN_T + ph) as f64),
            black,
        );
        text(&mut img, MARGIN_L as i64, 4, &self.title, black);
        let xl = if self.log_x {
            format!("{} (log)", self.x_label)
        } else {
            self.x_label.clone()
        };
        text(
            &mut img,
            (MARGIN_L + pw / 2) as i64 - text_width(&xl) as i64 / 2,
            (height - 18) as i64,
            &xl,
            black,
        );
        let yl = if self.log_y {
            format!("{} (log)", self.y_label)
        } else {
            self.y_label.clone()
        };
        text(&mut img, 4, (MARGIN_T - 12) as i64, &yl, black);
        for (k, s) in self.series.iter().enumerate() {
            let c = Rgb(s.color);
            let mut last = None;
            for &(x, y) in &s.points {
                let p = (px(x), py(y));
                if s.line {
                    if let Some(q) = last {
                        line(&mut img, q, p, c);
                    }
                }
                last = Some(p);
                for dy in -3..=3 {
                    for dx in -3..=3 {
                        if dx * dx + dy * dy <= 9 {
                            put(&mut img, p.0 as i64 + dx, p.1 as i64 + dy, c);
                        }
                    }
                }
            }
            let ly = (MARGIN_T + 8 + k as u32 * 14) as i64;
            let lx = (MARGIN_L + pw) as i64 - 12 - text_width(&s.name) as i64;
            for d in 0..8 {
                for e in 0..8 {
                    put(&mut img, lx - 14 + d, ly + e, c);
                }
            }
            text(&mut img, lx, ly - 1, &s.name, c);
        }
        img
    }
}

/// A tick label: 3 significant digits, no exponent noise.
fn number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 1000.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 0.1 {
        format!("{v:.2}")
    } else {
        format!("{v:.1e}").to_uppercase()
    }
}

fn put(img: &mut RgbImage, x: i64, y: i64, c: Rgb<u8>) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, c);
    }
}

fn line(img: &mut RgbImage, a: (f64, f64), b: (f64, f64), c: Rgb<u8>) {
    let n = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as i64;
    for i in 0..=n {
        let t = i as f64 / n as f64;
        put(
            img,
            (a.0 + t * (b.0 - a.0)).round() as i64,
            (a.1 + t * (b.1 - a.1)).round() as i64,
            c,
        );
    }
}

fn text_width(s: &str) -> u32 {
    s.chars().count() as u32 * 4 * SCALE
}

/// Draws `s` (upper-cased) with the 3×5 font at twice its size.
pub fn text(img: &mut RgbImage, x: i64, y: i64, s: &str, c: Rgb<u8>) {
    for (i, ch) in s.to_uppercase().chars().enumerate() {
        let rows = glyph(ch);
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..3 {
                if bits >> (2 - col) & 1 == 1 {
                    for dy in 0..SCALE {
                        for dx in 0..SCALE {
                            put(
                                img,
                                x + (i as u32 * 4 * SCALE + col * SCALE + dx) as i64,
                                y + (r as u32 * SCALE + dy) as i64,
                                c,
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Five rows of three bits, most significant bit on the left.
fn glyph(c: char) -> [u8; 5] {
    match c {
        'A' => [2, 5, 7, 5, 5],
        'B' => [6, 5, 6, 5, 6],
        'C' => [3, 4, 4, 4, 3],
        'D' => [6, 5, 5, 5, 6],
        'E' => [7, 4, 6, 4, 7],
        'F' => [7, 4, 6, 4, 4],
        'G' => [3, 4, 5, 5, 3],
        'H' => [5, 5, 7, 5, 5],
        'I' => [7, 2, 2, 2, 7],
        'J' => [1, 1, 1, 5, 2],
        'K' => [5, 5, 6, 5, 5],
        'L' => [4, 4, 4, 4, 7],
        'M' => [5, 7, 7, 5, 5],
        'N' => [6, 5, 5, 5, 5],
        'O' => [2, 5, 5, 5, 2],
        'P' => [6, 5, 6, 4, 4],
        'Q' => [2, 5, 5, 6, 3],
        'R' => [6, 5, 6, 5, 5],
        'S' => [3, 4, 2, 1, 6],
        'T' => [7, 2, 2, 2, 2],
        'U' => [5, 5, 5, 5, 7],
        'V' => [5, 5, 5, 5, 2],
        'W' => [5, 5, 7, 7, 5],
        'X' => [5, 5, 2, 5, 5],
        'Y' => [5, 5, 2, 2, 2],
        'Z' => [7, 1, 2, 4, 7],
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [6, 1, 2, 4, 7],
        '3' => [6, 1, 2, 1, 6],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 6, 1, 6],
        '6' => [3, 4, 7, 5, 7],
        '7' => [7, 1, 2, 2, 2],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 6],
        '.' => [0, 0, 0, 0, 2],
        ',' => [0, 0, 0, 2, 4],
        '-' => [0, 0, 7, 0, 0],
        '+' => [0, 2, 7, 2, 0],
        '=' => [0, 7, 0, 7, 0],
        '%' => [5, 1, 2, 4, 5],
        '(' => [1, 2, 2, 2, 1],
        ')' => [4, 2, 2, 2, 4],
        '/' => [1, 1, 2, 4, 4],
        ':' => [0, 2, 0, 2, 0],
        '_' => [0, 0, 0, 0, 7],
        '°' => [2, 5, 2, 0, 0],
        '×' => [0, 5, 2, 5, 0],
        _ => [0; 5],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_draws_its_series_in_their_colours() {
        let plot = Plot {
            title: "t".into(),
            x_label: "ms".into(),
            y_label: "deg".into(),
            log_x: true,
            log_y: false,
            series: vec![Series {
                name: "a".into(),
                color: PALETTE[1],
                points: vec![(1.0, 0.0), (10.0, 2.0), (100.0, 1.0)],
                line: true,
            }],
        };
        let img = plot.render(400, 300);
        let red = img.pixels().filter(|p| p.0 == PALETTE[1]).count();
        assert!(red > 100, "{red} pixels of the series colour");
        // On a log y axis, values four decades apart are all inside the plot:
        // the lowest point's marker lies near the bottom of the frame, not under it.
        let plot = Plot {
            log_y: true,
            series: vec![Series {
                points: vec![(1.0, 0.01), (10.0, 100.0)],
                line: false,
                ..plot.series.into_iter().next().unwrap()
            }],
            ..plot
        };
        let img = plot.render(400, 300);
        let rows: Vec<u32> = img
            .enumerate_pixels()
            .filter(|p| p.2 .0 == PALETTE[1])
            .map(|p| p.1)
            .collect();
        let (top, bottom) = (rows.iter().min().unwrap(), rows.iter().max().unwrap());
        assert!(
            *top < 60 && *bottom > 200 && *bottom < 300 - 40,
            "{top}..{bottom}"
        );
    }
}
