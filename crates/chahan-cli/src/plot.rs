//! A small, dependency-light line-plot renderer writing RGB PNG files.
//!
//! Everything (axes, ticks, grid, legend, text) is rasterised here with a
//! built-in 5×8 bitmap font drawn at 2× scale; the only dependency is the
//! `png` crate for encoding.
//!
//! ```ignore
//! Plot::new("Convergence", "iterations", "residual")
//!     .line("CG", cg_points, PALETTE[0])
//!     .dashed("Jacobi", jac_points, PALETTE[1])
//!     .log_log()
//!     .write_png(Path::new("conv.png"))?;
//! ```

use std::io;
use std::path::Path;

/// Default series colours (the first six "tab10" colours).
pub const PALETTE: [[u8; 3]; 6] = [
    [31, 119, 180],  // blue
    [255, 127, 14],  // orange
    [44, 160, 44],   // green
    [214, 39, 40],   // red
    [148, 103, 189], // purple
    [140, 86, 75],   // brown
];

/// One data series of a [`Plot`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; series with an empty label are left out of the legend.
    pub label: String,
    /// Data points `(x, y)`. Non-finite points (and non-positive ones on a
    /// log axis) are skipped, leaving a gap in the line.
    pub points: Vec<(f64, f64)>,
    pub color: [u8; 3],
    /// Draw the line dashed.
    pub dashed: bool,
    /// Draw each point as a small square and no connecting line.
    pub markers: bool,
}

/// A 2-D line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    /// Image size in pixels (at least 120×90 is used).
    pub width: u32,
    pub height: u32,
    /// Fixed y-axis limits in data units; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
}

impl Plot {
    /// A new empty 900×560 plot.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Plot {
        Plot {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            log_x: false,
            log_y: false,
            series: Vec::new(),
            width: 900,
            height: 560,
            y_range: None,
        }
    }

    fn push(
        mut self,
        label: &str,
        points: Vec<(f64, f64)>,
        color: [u8; 3],
        dashed: bool,
        markers: bool,
    ) -> Plot {
        self.series.push(Series {
            label: label.to_string(),
            points,
            color,
            dashed,
            markers,
        });
        self
    }

    /// Adds a solid line series.
    pub fn line(self, label: &str, points: Vec<(f64, f64)>, color: [u8; 3]) -> Plot {
        self.push(label, points, color, false, false)
    }

    /// Adds a dashed line series.
    pub fn dashed(self, label: &str, points: Vec<(f64, f64)>, color: [u8; 3]) -> Plot {
        self.push(label, points, color, true, false)
    }

    /// Adds a series drawn as square markers without a connecting line.
    pub fn markers(self, label: &str, points: Vec<(f64, f64)>, color: [u8; 3]) -> Plot {
        self.push(label, points, color, false, true)
    }

    /// Makes both axes logarithmic.
    pub fn log_log(mut self) -> Plot {
        self.log_x = true;
        self.log_y = true;
        self
    }

    /// Renders the plot; returns `(width, height, rgb)` with 3 bytes per
    /// pixel, rows top to bottom.
    pub fn render_rgb(&self) -> (u32, u32, Vec<u8>) {
        let w = self.width.clamp(120, 16384) as i32;
        let h = self.height.clamp(90, 16384) as i32;
        let mut cv = Canvas::new(w, h);

        // ---- axes -------------------------------------------------------
        let valid = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| valid(p.0, self.log_x) && valid(p.1, self.log_y))
        };
        let xa = Axis::build(pts().map(|p| p.0), self.log_x, None);
        let ya = Axis::build(pts().map(|p| p.1), self.log_y, self.y_range);

        // ---- layout -----------------------------------------------------
        let top = if self.title.is_empty() {
            18
        } else {
            14 + FONT_H + 16
        };
        let ytick_w = ya.labels.iter().map(|l| text_width(l)).max().unwrap_or(0);
        let ylab_w = if self.y_label.is_empty() {
            0
        } else {
            FONT_H + 12
        };
        let left = 12 + ylab_w + ytick_w + 8 + TICK;
        let xlab_h = if self.x_label.is_empty() {
            0
        } else {
            FONT_H + 10
        };
        let bottom = TICK + 8 + FONT_H + xlab_h + 12;
        let last_x = xa.labels.last().map(|l| text_width(l) / 2).unwrap_or(0);
        let right = (last_x + 10).max(26);
        let x0 = left.min(w - 20);
        let x1 = (w - right).max(x0 + 10);
        let y0 = top.min(h - 20);
        let y1 = (h - bottom).max(y0 + 10);
        let px = |a: &Axis, v: f64| a.frac(v).map(|t| x0 as f64 + t * (x1 - x0) as f64);
        let py = |a: &Axis, v: f64| a.frac(v).map(|t| y1 as f64 - t * (y1 - y0) as f64);

        // ---- grid -------------------------------------------------------
        for (ticks, col) in [(&xa.minor, GRID_MINOR), (&xa.major, GRID)] {
            for &v in ticks {
                if let Some(x) = px(&xa, v) {
                    cv.vline(x.round() as i32, y0, y1, col);
                }
            }
        }
        for (ticks, col) in [(&ya.minor, GRID_MINOR), (&ya.major, GRID)] {
            for &v in ticks {
                if let Some(y) = py(&ya, v) {
                    cv.hline(x0, x1, y.round() as i32, col);
                }
            }
        }

        // ---- series -----------------------------------------------------
        cv.clip = Rect {
            x0: x0 + 1,
            y0: y0 + 1,
            x1: x1 - 1,
            y1: y1 - 1,
        };
        cv.track = true;
        for s in &self.series {
            let mapped: Vec<Option<(f64, f64)>> = s
                .points
                .iter()
                .map(|&(x, y)| {
                    if !valid(x, self.log_x) || !valid(y, self.log_y) {
                        return None;
                    }
                    Some((px(&xa, x)?, py(&ya, y)?))
                })
                .collect();
            if s.markers {
                for p in mapped.iter().flatten() {
                    cv.square(p.0.round() as i32, p.1.round() as i32, 3, s.color);
                }
                continue;
            }
            let mut dist = 0.0;
            for (i, p) in mapped.iter().enumerate() {
                let Some(p) = *p else { continue };
                let prev = i.checked_sub(1).and_then(|j| mapped[j]);
                let next = mapped.get(i + 1).copied().flatten();
                if let Some(q) = next {
                    cv.segment(p, q, &mut dist, s.dashed, s.color);
                } else if prev.is_none() {
                    // isolated point: make it visible
                    cv.square(p.0.round() as i32, p.1.round() as i32, 2, s.color);
                }
            }
        }
        cv.track = false;
        cv.clip = Rect {
            x0: 0,
            y0: 0,
            x1: w - 1,
            y1: h - 1,
        };

        // ---- frame, ticks, tick labels ----------------------------------
        cv.hline(x0, x1, y0, FRAME);
        cv.hline(x0, x1, y1, FRAME);
        cv.vline(x0, y0, y1, FRAME);
        cv.vline(x1, y0, y1, FRAME);
        for &v in &xa.minor {
            if let Some(x) = px(&xa, v) {
                cv.vline(x.round() as i32, y1, y1 + TICK / 2 + 1, FRAME);
            }
        }
        for &v in &ya.minor {
            if let Some(y) = py(&ya, v) {
                cv.hline(x0 - TICK / 2 - 1, x0, y.round() as i32, FRAME);
            }
        }
        // x labels: thin out when they would overlap
        let xpos: Vec<Option<i32>> = xa
            .major
            .iter()
            .map(|&v| px(&xa, v).map(|x| x.round() as i32))
            .collect();
        let widest = xa.labels.iter().map(|l| text_width(l)).max().unwrap_or(0);
        let spacing = xpos
            .windows(2)
            .filter_map(|p| Some((p[1]? - p[0]?).abs()))
            .min()
            .unwrap_or(i32::MAX);
        let every = ((widest + 12 + spacing - 1) / spacing.max(1)).max(1);
        for (i, (x, label)) in xpos.iter().zip(&xa.labels).enumerate() {
            let Some(x) = *x else { continue };
            cv.vline(x, y1, y1 + TICK, FRAME);
            if i % every as usize == 0 {
                cv.text(
                    x - text_width(label) / 2,
                    y1 + TICK + 8,
                    label,
                    TICK_TEXT,
                    false,
                );
            }
        }
        for (&v, label) in ya.major.iter().zip(&ya.labels) {
            let Some(y) = py(&ya, v) else { continue };
            let y = y.round() as i32;
            cv.hline(x0 - TICK, x0, y, FRAME);
            cv.text(
                x0 - TICK - 8 - text_width(label),
                y - CAP_H / 2,
                label,
                TICK_TEXT,
                false,
            );
        }

        // ---- title and axis labels --------------------------------------
        let cx = (x0 + x1) / 2;
        if !self.title.is_empty() {
            let tw = text_width(&self.title) + 1;
            cv.text(cx - tw / 2, 14, &self.title, TEXT, true);
        }
        if !self.x_label.is_empty() {
            let lw = text_width(&self.x_label);
            cv.text(
                cx - lw / 2,
                y1 + TICK + 8 + FONT_H + 10,
                &self.x_label,
                TEXT,
                false,
            );
        }
        if !self.y_label.is_empty() {
            let lw = text_width(&self.y_label);
            cv.text_up(12, (y0 + y1) / 2 + lw / 2, &self.y_label, TEXT);
        }

        // ---- legend -----------------------------------------------------
        let entries: Vec<&Series> = self.series.iter().filter(|s| !s.label.is_empty()).collect();
        if !entries.is_empty() {
            const PAD: i32 = 10;
            const ROW: i32 = 24;
            const SAMPLE: i32 = 32;
            let label_w = entries
                .iter()
                .map(|s| text_width(&s.label))
                .max()
                .unwrap_or(0);
            let lw = PAD + SAMPLE + 8 + label_w + PAD;
            let lh = 2 * PAD + entries.len() as i32 * ROW - (ROW - CAP_H);
            let inset = 10;
            let candidates = [
                (x1 - inset - lw, y0 + inset),
                (x0 + inset, y0 + inset),
                (x1 - inset - lw, y1 - inset - lh),
                (x0 + inset, y1 - inset - lh),
            ];
            let (lx, ly) = candidates
                .iter()
                .copied()
                .min_by_key(|&(lx, ly)| {
                    cv.ink_in(Rect {
                        x0: lx - 2,
                        y0: ly - 2,
                        x1: lx + lw + 2,
                        y1: ly + lh + 2,
                    })
                })
                .unwrap_or(candidates[0]);
            let lr = Rect {
                x0: lx,
                y0: ly,
                x1: lx + lw,
                y1: ly + lh,
            };
            cv.fill(lr, [255, 255, 255]);
            cv.hline(lr.x0, lr.x1, lr.y0, LEGEND_BORDER);
            cv.hline(lr.x0, lr.x1, lr.y1, LEGEND_BORDER);
            cv.vline(lr.x0, lr.y0, lr.y1, LEGEND_BORDER);
            cv.vline(lr.x1, lr.y0, lr.y1, LEGEND_BORDER);
            for (i, s) in entries.iter().enumerate() {
                let cy = ly + PAD + i as i32 * ROW + CAP_H / 2;
                let sx = lx + PAD;
                if s.markers {
                    cv.square(sx + SAMPLE / 2, cy, 3, s.color);
                } else {
                    let mut d = 0.0;
                    let a = (sx as f64 + 0.5, cy as f64 + 0.5);
                    let b = ((sx + SAMPLE) as f64 + 0.5, cy as f64 + 0.5);
                    cv.segment(a, b, &mut d, s.dashed, s.color);
                }
                cv.text(sx + SAMPLE + 8, cy - CAP_H / 2, &s.label, TEXT, false);
            }
        }

        (w as u32, h as u32, cv.buf)
    }

    /// Renders the plot and writes it as an 8-bit RGB PNG file.
    pub fn write_png(&self, path: &Path) -> io::Result<()> {
        let (w, h, data) = self.render_rgb();
        let file = std::fs::File::create(path)?;
        let mut enc = png::Encoder::new(io::BufWriter::new(file), w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(&data).map_err(png_err)?;
        writer.finish().map_err(png_err)
    }
}

fn png_err(e: png::EncodingError) -> io::Error {
    match e {
        png::EncodingError::IoError(e) => e,
        other => io::Error::other(other),
    }
}

// ---- styling ------------------------------------------------------------

const SCALE: i32 = 2;
/// Height of a text line in pixels (8 font rows incl. descender).
const FONT_H: i32 = 8 * SCALE;
/// Height of capital letters / digits in pixels.
const CAP_H: i32 = 7 * SCALE;
const TICK: i32 = 6;
const TEXT: [u8; 3] = [25, 25, 25];
const TICK_TEXT: [u8; 3] = [60, 60, 60];
const FRAME: [u8; 3] = [80, 80, 80];
const GRID: [u8; 3] = [222, 222, 222];
const GRID_MINOR: [u8; 3] = [240, 240, 240];
const LEGEND_BORDER: [u8; 3] = [175, 175, 175];
const DASH_ON: f64 = 10.0;
const DASH_PERIOD: f64 = 16.0;

// ---- axes and ticks -----------------------------------------------------

struct Axis {
    log: bool,
    /// Limits in transformed (log10 for log axes) units.
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
    labels: Vec<String>,
}

impl Axis {
    fn build(values: impl Iterator<Item = f64>, log: bool, forced: Option<(f64, f64)>) -> Axis {
        let tf = |v: f64| if log { v.log10() } else { v };
        let forced = forced
            .filter(|&(a, b)| a.is_finite() && b.is_finite() && a < b && (!log || a > 0.0))
            .map(|(a, b)| (tf(a), tf(b)));
        let (lo, hi) = match forced {
            Some(r) => r,
            None => {
                let (mut lo, mut hi) = values
                    .map(tf)
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                if lo > hi {
                    (lo, hi) = (0.0, 1.0);
                } else if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
                    let d = if log {
                        0.5
                    } else if lo == 0.0 {
                        1.0
                    } else {
                        0.1 * lo.abs()
                    };
                    (lo, hi) = (lo - d, hi + d);
                }
                let pad = 0.03 * (hi - lo);
                (lo - pad, hi + pad)
            }
        };
        let (major, minor, labels) = if log {
            let (major, minor) = log_ticks(10f64.powf(lo), 10f64.powf(hi));
            let labels = log_labels(&major);
            (major, minor, labels)
        } else {
            let (major, step) = nice_ticks(lo, hi);
            let labels = linear_labels(&major, step);
            (major, Vec::new(), labels)
        };
        Axis {
            log,
            lo,
            hi,
            major,
            minor,
            labels,
        }
    }

    /// Position of data value `v` as a fraction of the axis (0 = low end).
    fn frac(&self, v: f64) -> Option<f64> {
        let t = if self.log {
            if v <= 0.0 {
                return None;
            }
            v.log10()
        } else {
            v
        };
        let f = (t - self.lo) / (self.hi - self.lo);
        f.is_finite().then_some(f)
    }
}

const MAX_TICKS: f64 = 8.0;

/// "Nice" linear ticks inside `[lo, hi]` with a 1-2-5 step, at most 8 of
/// them. Returns the ticks and the step.
fn nice_ticks(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if span <= 0.0 || !span.is_finite() || !lo.is_finite() {
        return (if lo.is_finite() { vec![lo] } else { Vec::new() }, 1.0);
    }
    let ticks_for = |step: f64| -> (Vec<f64>, f64) {
        let i0 = (lo / step - 1e-9).ceil() as i64;
        let i1 = (hi / step + 1e-9).floor() as i64;
        (
            (i0..=i1)
                .map(|i| if i == 0 { 0.0 } else { i as f64 * step })
                .collect(),
            step,
        )
    };
    let count = |step: f64| (hi / step + 1e-9).floor() - (lo / step - 1e-9).ceil() + 1.0;
    let exp = (span / MAX_TICKS).log10().floor() as i32 - 1;
    let mut prev: Option<f64> = None;
    for k in 0..12 {
        let pow = 10f64.powi(exp + k);
        for m in [1.0, 2.0, 5.0] {
            let step = m * pow;
            let n = count(step);
            if n <= MAX_TICKS {
                // prefer up to two extra ticks over too few
                return match prev {
                    Some(p) if n < 4.0 && count(p) <= MAX_TICKS + 2.0 => ticks_for(p),
                    _ => ticks_for(step),
                };
            }
            prev = Some(step);
        }
    }
    (vec![lo, hi], span)
}

/// Ticks for a log axis over `[lo, hi]` (data units, `lo > 0`): whole
/// decades when the range covers three or more of them (thinned to at most
/// 8), otherwise 1-2-5 or 1..9 multiples. Returns `(major, minor)`.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let (a, b) = (lo.log10(), hi.log10());
    let k0 = (a - 1e-9).ceil() as i32;
    let k1 = (b + 1e-9).floor() as i32;
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let multiples = |ms: &[f64]| -> Vec<f64> {
        let mut out = Vec::new();
        for k in (a.floor() as i32)..=(b.floor() as i32) {
            for &m in ms {
                let v = m * 10f64.powi(k);
                if inside(&v) {
                    out.push(v);
                }
            }
        }
        out
    };
    let ndec = k1 - k0 + 1;
    if ndec < 3 {
        let one_two_five = multiples(&[1.0, 2.0, 5.0]);
        if one_two_five.len() >= 3 && one_two_five.len() as f64 <= MAX_TICKS {
            let minor = multiples(&[3.0, 4.0, 6.0, 7.0, 8.0, 9.0]);
            return (one_two_five, minor);
        }
        let all = multiples(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        if all.len() >= 3 && all.len() as f64 <= MAX_TICKS {
            return (all, Vec::new());
        }
        if all.len() < 3 {
            // less than a factor ~2: plain linear ticks
            let (t, _) = nice_ticks(lo, hi);
            return (t.into_iter().filter(|v| *v > 0.0).collect(), Vec::new());
        }
    }
    let stride = [1, 2, 3, 5, 10, 20, 25, 50, 100]
        .into_iter()
        .find(|&s| ((k1.div_euclid(s) - (k0 + s - 1).div_euclid(s) + 1) as f64) <= MAX_TICKS)
        .unwrap_or(100);
    let major: Vec<f64> = (k0..=k1)
        .filter(|k| k.rem_euclid(stride) == 0)
        .map(|k| 10f64.powi(k))
        .collect();
    let minor = if stride == 1 {
        if ndec <= 8 {
            multiples(&[2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
        } else {
            Vec::new()
        }
    } else if ndec <= 40 {
        (k0..=k1)
            .filter(|k| k.rem_euclid(stride) != 0)
            .map(|k| 10f64.powi(k))
            .collect()
    } else {
        Vec::new()
    };
    (major, minor)
}

/// Labels for linear ticks with a common number of decimals.
fn linear_labels(ticks: &[f64], step: f64) -> Vec<String> {
    let mag = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let step_exp = step.log10().floor() as i32;
    let sci = mag >= 1e6 || (mag > 0.0 && mag < 1e-3);
    ticks
        .iter()
        .map(|&v| {
            let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
            if v == 0.0 && sci {
                "0".to_string()
            } else if sci {
                let e = mag.log10().floor() as i32;
                let d = (e - step_exp).max(0) as usize;
                format!("{:.*}e{}", d, v / 10f64.powi(e), e)
            } else {
                let d = if step >= 1.0 {
                    0
                } else {
                    (-step.log10() - 1e-9).ceil() as usize
                };
                format!("{:.*}", d, v)
            }
        })
        .collect()
}

/// Labels for log-axis ticks; an axis of whole decades that needs any
/// `1e7`-style label gets them throughout, for a uniform column.
fn log_labels(ticks: &[f64]) -> Vec<String> {
    let decade = |v: &f64| (v.log10() - v.log10().round()).abs() < 1e-9;
    let plain = |v: &f64| (-4..5).contains(&(v.log10().floor() as i32));
    if ticks.len() > 1 && ticks.iter().all(decade) && !ticks.iter().all(plain) {
        ticks
            .iter()
            .map(|v| format!("1e{}", v.log10().round() as i32))
            .collect()
    } else {
        ticks.iter().map(|&v| fmt_log(v)).collect()
    }
}

/// Label for a log-axis tick: plain numbers between 1e-4 and 1e5, `1e7`-style
/// otherwise.
fn fmt_log(v: f64) -> String {
    let k = v.log10().floor() as i32;
    let m = v / 10f64.powi(k);
    let m = (m * 1e6).round() / 1e6;
    if (-4..5).contains(&k) {
        let r: f64 = format!("{:.6e}", v).parse().unwrap_or(v);
        format!("{}", r)
    } else if (m - 1.0).abs() < 1e-6 {
        format!("1e{}", k)
    } else {
        format!("{}e{}", m, k)
    }
}

// ---- raster canvas ------------------------------------------------------

#[derive(Clone, Copy)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

struct Canvas {
    w: i32,
    h: i32,
    buf: Vec<u8>,
    /// Pixels covered by series ink (used to place the legend).
    ink: Vec<bool>,
    /// Whether drawing currently records into `ink`.
    track: bool,
    /// Inclusive clip rectangle.
    clip: Rect,
}

impl Canvas {
    fn new(w: i32, h: i32) -> Canvas {
        Canvas {
            w,
            h,
            buf: vec![255; (w * h * 3) as usize],
            ink: vec![false; (w * h) as usize],
            track: false,
            clip: Rect {
                x0: 0,
                y0: 0,
                x1: w - 1,
                y1: h - 1,
            },
        }
    }

    fn set(&mut self, x: i32, y: i32, c: [u8; 3]) {
        let r = self.clip;
        if x < r.x0
            || y < r.y0
            || x > r.x1
            || y > r.y1
            || x < 0
            || y < 0
            || x >= self.w
            || y >= self.h
        {
            return;
        }
        let i = (y * self.w + x) as usize;
        self.buf[3 * i..3 * i + 3].copy_from_slice(&c);
        if self.track {
            self.ink[i] = true;
        }
    }

    fn fill(&mut self, r: Rect, c: [u8; 3]) {
        let (xa, xb) = (r.x0.max(0), r.x1.min(self.w - 1));
        let (ya, yb) = (r.y0.max(0), r.y1.min(self.h - 1));
        for y in ya..=yb {
            for x in xa..=xb {
                self.set(x, y, c);
            }
        }
    }

    fn hline(&mut self, x0: i32, x1: i32, y: i32, c: [u8; 3]) {
        self.fill(
            Rect {
                x0: x0.min(x1),
                y0: y,
                x1: x0.max(x1),
                y1: y,
            },
            c,
        );
    }

    fn vline(&mut self, x: i32, y0: i32, y1: i32, c: [u8; 3]) {
        self.fill(
            Rect {
                x0: x,
                y0: y0.min(y1),
                x1: x,
                y1: y0.max(y1),
            },
            c,
        );
    }

    /// Filled square of side `2 * half + 1` centred on `(x, y)`.
    fn square(&mut self, x: i32, y: i32, half: i32, c: [u8; 3]) {
        self.fill(
            Rect {
                x0: x - half,
                y0: y - half,
                x1: x + half,
                y1: y + half,
            },
            c,
        );
    }

    /// Number of ink pixels inside `r`.
    fn ink_in(&self, r: Rect) -> usize {
        let mut n = 0;
        for y in r.y0.max(0)..=r.y1.min(self.h - 1) {
            for x in r.x0.max(0)..=r.x1.min(self.w - 1) {
                n += self.ink[(y * self.w + x) as usize] as usize;
            }
        }
        n
    }

    /// 2 px thick line from `a` to `b` (float pixel coordinates). `dist`
    /// carries the dash phase from segment to segment.
    fn segment(&mut self, a: (f64, f64), b: (f64, f64), dist: &mut f64, dashed: bool, c: [u8; 3]) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt();
        let start = *dist;
        *dist += len;
        // Liang–Barsky clip against the clip rectangle (plus a margin).
        let r = self.clip;
        let (xmin, xmax) = (r.x0 as f64 - 2.0, r.x1 as f64 + 3.0);
        let (ymin, ymax) = (r.y0 as f64 - 2.0, r.y1 as f64 + 3.0);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, a.0 - xmin),
            (dx, xmax - a.0),
            (-dy, a.1 - ymin),
            (dy, ymax - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        if t0.is_nan() || t1.is_nan() || t0 > t1 {
            return;
        }
        let n = ((t1 - t0) * dx.abs().max(dy.abs())).ceil().max(1.0) as i64;
        for i in 0..=n {
            let t = t0 + (t1 - t0) * i as f64 / n as f64;
            if dashed && (start + t * len).rem_euclid(DASH_PERIOD) >= DASH_ON {
                continue;
            }
            let x = (a.0 + t * dx - 1.0).floor() as i32;
            let y = (a.1 + t * dy - 1.0).floor() as i32;
            self.fill(
                Rect {
                    x0: x,
                    y0: y,
                    x1: x + 1,
                    y1: y + 1,
                },
                c,
            );
        }
    }

    /// Draws `text` with its top-left corner at `(x, y)`.
    fn text(&mut self, x: i32, y: i32, text: &str, c: [u8; 3], bold: bool) {
        let mut cx = x;
        for ch in text.chars() {
            let g = glyph(ch);
            for (col, bits) in g.iter().enumerate() {
                for row in 0..8 {
                    if bits >> row & 1 == 1 {
                        let gx = cx + col as i32 * SCALE;
                        let gy = y + row * SCALE;
                        let extra = bold as i32;
                        self.fill(
                            Rect {
                                x0: gx,
                                y0: gy,
                                x1: gx + SCALE - 1 + extra,
                                y1: gy + SCALE - 1,
                            },
                            c,
                        );
                    }
                }
            }
            cx += 6 * SCALE;
        }
    }

    /// Draws `text` rotated 90° counter-clockwise (reading bottom to top);
    /// `(x, y)` is the left edge of the glyph tops and the baseline start.
    fn text_up(&mut self, x: i32, y: i32, text: &str, c: [u8; 3]) {
        let mut u = 0;
        for ch in text.chars() {
            let g = glyph(ch);
            for (col, bits) in g.iter().enumerate() {
                for row in 0..8 {
                    if bits >> row & 1 == 1 {
                        let sx = x + row * SCALE;
                        let sy = y - (u + col as i32 * SCALE) - SCALE;
                        self.fill(
                            Rect {
                                x0: sx,
                                y0: sy,
                                x1: sx + SCALE - 1,
                                y1: sy + SCALE - 1,
                            },
                            c,
                        );
                    }
                }
            }
            u += 6 * SCALE;
        }
    }
}

/// Width in pixels of `text` drawn at the default scale.
fn text_width(text: &str) -> i32 {
    let n = text.chars().count() as i32;
    if n == 0 {
        0
    } else {
        n * 6 * SCALE - SCALE
    }
}

// ---- 5×8 bitmap font ----------------------------------------------------

/// Column-major glyph for `ch`: 5 columns, bit 0 = top row, bit 7 = the
/// descender row. Unknown characters render as `?`.
fn glyph(ch: char) -> [u8; 5] {
    match ch {
        ' '..='~' => FONT[ch as usize - 0x20],
        '°' => [0x00, 0x06, 0x09, 0x09, 0x06],
        'µ' | 'μ' => [0xFC, 0x20, 0x20, 0x10, 0x3C],
        '±' => [0x44, 0x44, 0x5F, 0x44, 0x44],
        '×' => [0x22, 0x14, 0x08, 0x14, 0x22],
        '\u{2212}' | '–' | '—' => FONT[b'-' as usize - 0x20],
        _ => FONT[b'?' as usize - 0x20],
    }
}

#[rustfmt::skip]
const FONT: [[u8; 5]; 95] = [
    [0x00, 0x00, 0x00, 0x00, 0x00], // ' '
    [0x00, 0x00, 0x5F, 0x00, 0x00], // !
    [0x00, 0x07, 0x00, 0x07, 0x00], // "
    [0x14, 0x7F, 0x14, 0x7F, 0x14], // #
    [0x24, 0x2A, 0x7F, 0x2A, 0x12], // $
    [0x23, 0x13, 0x08, 0x64, 0x62], // %
    [0x36, 0x49, 0x55, 0x22, 0x50], // &
    [0x00, 0x00, 0x07, 0x00, 0x00], // '
    [0x00, 0x1C, 0x22, 0x41, 0x00], // (
    [0x00, 0x41, 0x22, 0x1C, 0x00], // )
    [0x14, 0x08, 0x3E, 0x08, 0x14], // *
    [0x08, 0x08, 0x3E, 0x08, 0x08], // +
    [0x00, 0xA0, 0x60, 0x00, 0x00], // ,
    [0x08, 0x08, 0x08, 0x08, 0x08], // -
    [0x00, 0x60, 0x60, 0x00, 0x00], // .
    [0x20, 0x10, 0x08, 0x04, 0x02], // /
    [0x3E, 0x51, 0x49, 0x45, 0x3E], // 0
    [0x00, 0x42, 0x7F, 0x40, 0x00], // 1
    [0x42, 0x61, 0x51, 0x49, 0x46], // 2
    [0x21, 0x41, 0x45, 0x4B, 0x31], // 3
    [0x18, 0x14, 0x12, 0x7F, 0x10], // 4
    [0x27, 0x45, 0x45, 0x45, 0x39], // 5
    [0x3C, 0x4A, 0x49, 0x49, 0x30], // 6
    [0x01, 0x71, 0x09, 0x05, 0x03], // 7
    [0x36, 0x49, 0x49, 0x49, 0x36], // 8
    [0x06, 0x49, 0x49, 0x29, 0x1E], // 9
    [0x00, 0x36, 0x36, 0x00, 0x00], // :
    [0x00, 0x56, 0x36, 0x00, 0x00], // ;
    [0x08, 0x14, 0x22, 0x41, 0x00], // <
    [0x14, 0x14, 0x14, 0x14, 0x14], // =
    [0x00, 0x41, 0x22, 0x14, 0x08], // >
    [0x02, 0x01, 0x51, 0x09, 0x06], // ?
    [0x32, 0x49, 0x79, 0x41, 0x3E], // @
    [0x7E, 0x11, 0x11, 0x11, 0x7E], // A
    [0x7F, 0x49, 0x49, 0x49, 0x36], // B
    [0x3E, 0x41, 0x41, 0x41, 0x22], // C
    [0x7F, 0x41, 0x41, 0x22, 0x1C], // D
    [0x7F, 0x49, 0x49, 0x49, 0x41], // E
    [0x7F, 0x09, 0x09, 0x09, 0x01], // F
    [0x3E, 0x41, 0x49, 0x49, 0x7A], // G
    [0x7F, 0x08, 0x08, 0x08, 0x7F], // H
    [0x00, 0x41, 0x7F, 0x41, 0x00], // I
    [0x20, 0x40, 0x41, 0x3F, 0x01], // J
    [0x7F, 0x08, 0x14, 0x22, 0x41], // K
    [0x7F, 0x40, 0x40, 0x40, 0x40], // L
    [0x7F, 0x02, 0x0C, 0x02, 0x7F], // M
    [0x7F, 0x04, 0x08, 0x10, 0x7F], // N
    [0x3E, 0x41, 0x41, 0x41, 0x3E], // O
    [0x7F, 0x09, 0x09, 0x09, 0x06], // P
    [0x3E, 0x41, 0x51, 0x21, 0x5E], // Q
    [0x7F, 0x09, 0x19, 0x29, 0x46], // R
    [0x46, 0x49, 0x49, 0x49, 0x31], // S
    [0x01, 0x01, 0x7F, 0x01, 0x01], // T
    [0x3F, 0x40, 0x40, 0x40, 0x3F], // U
    [0x1F, 0x20, 0x40, 0x20, 0x1F], // V
    [0x3F, 0x40, 0x38, 0x40, 0x3F], // W
    [0x63, 0x14, 0x08, 0x14, 0x63], // X
    [0x07, 0x08, 0x70, 0x08, 0x07], // Y
    [0x61, 0x51, 0x49, 0x45, 0x43], // Z
    [0x00, 0x7F, 0x41, 0x41, 0x00], // [
    [0x02, 0x04, 0x08, 0x10, 0x20], // backslash
    [0x00, 0x41, 0x41, 0x7F, 0x00], // ]
    [0x04, 0x02, 0x01, 0x02, 0x04], // ^
    [0x80, 0x80, 0x80, 0x80, 0x80], // _
    [0x00, 0x01, 0x02, 0x04, 0x00], // `
    [0x20, 0x54, 0x54, 0x54, 0x78], // a
    [0x7F, 0x48, 0x44, 0x44, 0x38], // b
    [0x38, 0x44, 0x44, 0x44, 0x20], // c
    [0x38, 0x44, 0x44, 0x48, 0x7F], // d
    [0x38, 0x54, 0x54, 0x54, 0x18], // e
    [0x08, 0x7E, 0x09, 0x01, 0x02], // f
    [0x18, 0xA4, 0xA4, 0xA4, 0x7C], // g
    [0x7F, 0x08, 0x04, 0x04, 0x78], // h
    [0x00, 0x44, 0x7D, 0x40, 0x00], // i
    [0x40, 0x80, 0x84, 0x7D, 0x00], // j
    [0x7F, 0x10, 0x28, 0x44, 0x00], // k
    [0x00, 0x41, 0x7F, 0x40, 0x00], // l
    [0x7C, 0x04, 0x18, 0x04, 0x78], // m
    [0x7C, 0x08, 0x04, 0x04, 0x78], // n
    [0x38, 0x44, 0x44, 0x44, 0x38], // o
    [0xFC, 0x24, 0x24, 0x24, 0x18], // p
    [0x18, 0x24, 0x24, 0x24, 0xFC], // q
    [0x7C, 0x08, 0x04, 0x04, 0x08], // r
    [0x48, 0x54, 0x54, 0x54, 0x24], // s
    [0x04, 0x3F, 0x44, 0x40, 0x20], // t
    [0x3C, 0x40, 0x40, 0x20, 0x7C], // u
    [0x1C, 0x20, 0x40, 0x20, 0x1C], // v
    [0x3C, 0x40, 0x30, 0x40, 0x3C], // w
    [0x44, 0x28, 0x10, 0x28, 0x44], // x
    [0x1C, 0xA0, 0xA0, 0xA0, 0x7C], // y
    [0x44, 0x64, 0x54, 0x4C, 0x44], // z
    [0x00, 0x08, 0x36, 0x41, 0x00], // {
    [0x00, 0x00, 0x7F, 0x00, 0x00], // |
    [0x00, 0x41, 0x36, 0x08, 0x00], // }
    [0x08, 0x04, 0x08, 0x10, 0x08], // ~
];

#[cfg(test)]
mod tests {
    use super::*;

    fn approx(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-9 * (1.0 + y.abs()))
    }

    #[test]
    fn nice_ticks_linear() {
        let (t, s) = nice_ticks(0.0, 10.0);
        assert!(approx(&t, &[0.0, 2.0, 4.0, 6.0, 8.0, 10.0]), "{t:?}");
        assert_eq!(s, 2.0);
        let (t, _) = nice_ticks(0.0, 1.0);
        assert!(approx(&t, &[0.0, 0.2, 0.4, 0.6, 0.8, 1.0]), "{t:?}");
        let (t, _) = nice_ticks(-3.7, 12.1);
        assert!(
            approx(&t, &[-2.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0]),
            "{t:?}"
        );
        let (t, _) = nice_ticks(0.0013, 0.0091);
        assert!(
            approx(
                &t,
                &[0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.008, 0.009]
            ),
            "{t:?}"
        );
        // too few on a 1-2-5 step within 8: take the finer step (9 ticks)
        let (t, _) = nice_ticks(-0.83, 0.84);
        assert!(
            approx(&t, &[-0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8]),
            "{t:?}"
        );
        let (t, _) = nice_ticks(-0.3, 10.3);
        assert!(approx(&t, &[0.0, 2.0, 4.0, 6.0, 8.0, 10.0]), "{t:?}");
        let (t, _) = nice_ticks(1e6, 3.2e6);
        assert!(approx(&t, &[1e6, 1.5e6, 2e6, 2.5e6, 3e6]), "{t:?}");
        // many spans: always 4..=8 ticks on a 1-2-5 step
        for (lo, hi) in [
            (0.0, 7.3),
            (-1.0, 1.0),
            (3.0, 3.001),
            (-250.0, 999.0),
            (1e-9, 5e-9),
            (0.0, 1e12),
        ] {
            let (t, s) = nice_ticks(lo, hi);
            assert!((4..=10).contains(&t.len()), "{lo}..{hi}: {t:?}");
            let m = s / 10f64.powf(s.log10().floor());
            assert!(
                [1.0, 2.0, 5.0].iter().any(|x| (x - m).abs() < 1e-9),
                "step {s}"
            );
            assert!(t.iter().all(|&v| v >= lo - 1e-9 * s && v <= hi + 1e-9 * s));
        }
        assert_eq!(linear_labels(&[0.0, 0.2, 0.4], 0.2), ["0.0", "0.2", "0.4"]);
        assert_eq!(linear_labels(&[-5.0, 0.0, 5.0], 5.0), ["-5", "0", "5"]);
        assert_eq!(
            linear_labels(&[1e6, 1.5e6, 2e6], 5e5),
            ["1.0e6", "1.5e6", "2.0e6"]
        );
        assert_eq!(linear_labels(&[0.0, 2e6, 4e6], 2e6), ["0", "2e6", "4e6"]);
        assert_eq!(
            linear_labels(&[-0.1, 1e-17, 0.1], 0.1),
            ["-0.1", "0.0", "0.1"]
        );
    }

    #[test]
    fn log_ticks_decades() {
        let (major, minor) = log_ticks(1.0, 1e6);
        assert!(
            approx(&major, &[1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6]),
            "{major:?}"
        );
        assert_eq!(minor.len(), 6 * 8);
        let (major, _) = log_ticks(0.9e-3, 1.1e12);
        assert!((4..=8).contains(&major.len()), "{major:?}");
        assert!(major
            .iter()
            .all(|v| (v.log10() - v.log10().round()).abs() < 1e-9));
        let (major, _) = log_ticks(0.15, 95.0);
        assert!(
            approx(&major, &[0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0]),
            "{major:?}"
        );
        let (major, _) = log_ticks(2.0, 8.0);
        assert!(
            approx(&major, &[2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]),
            "{major:?}"
        );
        let (major, _) = log_ticks(1.1, 1.6);
        assert!(major.len() >= 3, "{major:?}");
        assert!(log_ticks(-1.0, 10.0).0.is_empty());
        assert_eq!(fmt_log(1e-3), "0.001");
        assert_eq!(fmt_log(1e4), "10000");
        assert_eq!(fmt_log(1e6), "1e6");
        assert_eq!(fmt_log(1e-7), "1e-7");
        assert_eq!(fmt_log(20.0), "20");
        assert_eq!(log_labels(&[1e-2, 1.0, 1e2]), ["0.01", "1", "100"]);
        assert_eq!(log_labels(&[1e-8, 1e-4, 1.0]), ["1e-8", "1e-4", "1e0"]);
    }

    fn count_color(rgb: &[u8], c: [u8; 3]) -> usize {
        rgb.chunks_exact(3).filter(|p| *p == c).count()
    }

    #[test]
    fn renders_series_colors() {
        let a: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, (i as f64 * 0.2).sin()))
            .collect();
        let b: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, (i as f64 * 0.2).cos()))
            .collect();
        let c: Vec<(f64, f64)> = (0..50).step_by(5).map(|i| (i as f64, 0.5)).collect();
        let plot = Plot::new("Test", "x", "y")
            .line("sin", a, PALETTE[0])
            .dashed("cos", b, PALETTE[1])
            .markers("pts", c, PALETTE[2]);
        let (w, h, rgb) = plot.render_rgb();
        assert_eq!((w, h), (900, 560));
        assert_eq!(rgb.len(), (w * h * 3) as usize);
        for c in &PALETTE[..3] {
            assert!(count_color(&rgb, *c) > 100, "colour {c:?} missing");
        }
        assert!(count_color(&rgb, PALETTE[3]) == 0);
        assert!(count_color(&rgb, TEXT) > 100, "no text drawn");
    }

    #[test]
    fn degenerate_plots_do_not_panic() {
        let (w, h, rgb) = Plot::new("", "", "").render_rgb();
        assert_eq!(rgb.len(), (w * h * 3) as usize);
        Plot::new("empty", "x", "y")
            .line("none", vec![], PALETTE[0])
            .render_rgb();
        Plot::new("one", "x", "y")
            .line("p", vec![(1.0, 2.0)], PALETTE[0])
            .render_rgb();
        Plot::new("one", "x", "y")
            .markers("p", vec![(1.0, 2.0)], PALETTE[0])
            .log_log()
            .render_rgb();
        let nasty = vec![
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
            (-1.0, -2.0),
            (0.0, 0.0),
            (1e300, -1e300),
        ];
        Plot::new("nasty", "x", "y")
            .line("n", nasty.clone(), PALETTE[1])
            .render_rgb();
        Plot::new("nasty", "x", "y")
            .dashed("n", nasty, PALETTE[1])
            .log_log()
            .render_rgb();
        let mut p = Plot::new("tiny", "x", "y").line("a", vec![(0.0, 0.0), (1.0, 1.0)], PALETTE[0]);
        p.width = 1;
        p.height = 1;
        p.y_range = Some((0.25, 0.5)); // clips the line
        p.render_rgb();
        let mut p =
            Plot::new("bad range", "x", "y").line("a", vec![(0.0, 5.0), (1.0, 5.0)], PALETTE[0]);
        p.y_range = Some((2.0, f64::NAN));
        p.render_rgb();
    }

    #[test]
    fn write_png_roundtrip() {
        let path =
            std::env::temp_dir().join(format!("chahan-plot-test-{}.png", std::process::id()));
        let mut plot =
            Plot::new("PNG", "x", "y").line("a", vec![(0.0, 1.0), (1.0, 3.0)], PALETTE[4]);
        plot.width = 640;
        plot.height = 400;
        plot.write_png(&path).unwrap();
        let decoder = png::Decoder::new(std::fs::File::open(&path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (640, 400));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&buf[..info.buffer_size()], &plot.render_rgb().2[..]);
        let _ = std::fs::remove_file(&path);
    }
}
