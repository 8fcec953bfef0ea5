//! Rendering a [`Figure`] with plotters' SVG backend: ranges, ticks, series, limits, regions,
//! notes, heatmaps and legends.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::{Axis, Corner, Figure, Heatmap, Mark, Panel, PlotError, Rgb, Shape, PALETTE};

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Ticked, Ticked>>;

/// A linear coordinate over `[lo, hi]` whose tick marks are the given points (bold: the
/// labelled ticks; light: minor grid lines).
#[derive(Clone, Debug)]
pub(super) struct Ticked {
    lo: f64,
    hi: f64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let u = (v - self.lo) / (self.hi - self.lo);
        let len = (limit.1 - limit.0) as f64;
        if !u.is_finite() {
            return limit.0 + (len / 2.0) as i32;
        }
        limit.0 + (len * u.clamp(-10.0, 11.0)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Limit-line colours and dash patterns (dash, gap in pixels), one per limit of a panel.
const LIMIT_STYLES: [(Rgb, u32, u32); 6] = [
    ((0, 0, 0), 10, 5),
    ((200, 0, 0), 4, 4),
    ((110, 40, 170), 14, 4),
    ((220, 120, 0), 2, 5),
    ((0, 130, 130), 8, 2),
    ((120, 120, 120), 6, 8),
];

/// Pixels of the figure title, the axis-label areas and the margins.
const TITLE_PX: u32 = 40;
const X_LABEL_PX: u32 = 46;
const Y_LABEL_PX: u32 = 72;
const MARGIN_PX: u32 = 12;
const COLORBAR_PX: u32 = 130;

/// Tick values on 1-2-5 steps covering `[lo, hi]`, about `target` of them.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    if hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / (target.max(2) - 1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let p = 10f64.powi(decimals(step) as i32);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| (k as f64 * step * p).round() / p)
        .collect()
}

/// Decimals that show a tick step exactly.
fn decimals(step: f64) -> usize {
    (-(step.log10() + 1e-9).floor()).max(0.0) as usize
}

/// The plotted coordinate of `v` on `axis`: log10 on a log axis (None if v ≤ 0).
fn tx(axis: &Axis, v: f64) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if axis.log {
        (v > 0.0).then(|| v.log10())
    } else {
        Some(v)
    }
}

/// `10ᵏ` in superscript digits.
fn decade_label(k: f64) -> String {
    let k = k.round() as i64;
    match k {
        0 => "1".into(),
        1 => "10".into(),
        _ => {
            let sup: String = k
                .to_string()
                .chars()
                .map(|c| match c {
                    '-' => '⁻',
                    '0' => '⁰',
                    '1' => '¹',
                    '2' => '²',
                    '3' => '³',
                    '4' => '⁴',
                    '5' => '⁵',
                    '6' => '⁶',
                    '7' => '⁷',
                    '8' => '⁸',
                    _ => '⁹',
                })
                .collect();
            format!("10{sup}")
        }
    }
}

/// An axis's range in plotted coordinates, its tick points and their labels.
struct Scale {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    minor: Vec<f64>,
    labels: Vec<(f64, String)>,
}

impl Scale {
    fn new(axis: &Axis, data: (f64, f64), pixels: u32) -> Scale {
        let pixels = pixels.max(1);
        let (mut lo, mut hi) = match axis.range {
            Some((a, b)) => (tx(axis, a).unwrap_or(data.0), tx(axis, b).unwrap_or(data.1)),
            None if !axis.categories.is_empty() => (-0.5, axis.categories.len() as f64 - 0.5),
            None => {
                let (a, b) = data;
                let pad = if b > a { 0.04 * (b - a) } else { 0.0 };
                (a - pad, b + pad)
            }
        };
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (0.0, 1.0);
        }
        if hi <= lo {
            let w = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            (lo, hi) = (lo - w, hi + w);
        }
        Scale::with_range(axis, lo, hi, pixels)
    }

    fn with_range(axis: &Axis, lo: f64, hi: f64, pixels: u32) -> Scale {
        let target = (pixels as usize / 45).clamp(4, 12);
        let (ticks, minor, labels): (Vec<f64>, Vec<f64>, Vec<(f64, String)>) =
            if !axis.categories.is_empty() {
                let t: Vec<f64> = (0..axis.categories.len()).map(|i| i as f64).collect();
                let l = t.iter().zip(&axis.categories).map(|(v, s)| (*v, s.clone()));
                (t.clone(), Vec::new(), l.collect())
            } else if axis.log {
                let mut t: Vec<f64> = ((lo.ceil() as i64)..=(hi.floor() as i64))
                    .map(|k| k as f64)
                    .collect();
                if t.len() > 10 {
                    let every = t.len().div_ceil(8) as i64;
                    t.retain(|k| (*k as i64).rem_euclid(every) == 0);
                }
                let mut minor = Vec::new();
                if hi - lo < 8.0 {
                    for k in (lo.floor() as i64)..=(hi.ceil() as i64) {
                        for m in 2..10 {
                            let v = k as f64 + (m as f64).log10();
                            if v > lo && v < hi {
                                minor.push(v);
                            }
                        }
                    }
                }
                let l = t.iter().map(|k| (*k, decade_label(*k))).collect();
                (t, minor, l)
            } else {
                let t = nice_ticks(lo, hi, target);
                let d = if t.len() >= 2 {
                    decimals(t[1] - t[0])
                } else {
                    2
                };
                let l = t
                    .iter()
                    .map(|v| {
                        let s = format!("{v:.d$}");
                        let zero = s
                            .trim_start_matches('-')
                            .chars()
                            .all(|c| c == '0' || c == '.');
                        (*v, if zero { "0".to_string() } else { s })
                    })
                    .collect();
                (t, Vec::new(), l)
            };
        Scale {
            lo,
            hi,
            ticks,
            minor,
            labels,
        }
    }

    fn label_of(&self, v: &f64) -> String {
        self.labels
            .iter()
            .find(|(t, _)| (t - v).abs() <= 1e-9 * (1.0 + t.abs()))
            .map(|(_, s)| s.clone())
            .unwrap_or_default()
    }

    fn coord(&self) -> Ticked {
        Ticked {
            lo: self.lo,
            hi: self.hi,
            bold: self.ticks.clone(),
            light: self.minor.clone(),
        }
    }

    fn contains(&self, v: f64) -> bool {
        let eps = 1e-9 * (self.hi - self.lo);
        v >= self.lo - eps && v <= self.hi + eps
    }
}

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Points of a circle of `n` segments.
fn circle_points(center: (f64, f64), radius: f64, n: usize) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            (center.0 + radius * a.cos(), center.1 + radius * a.sin())
        })
        .collect()
}

fn shape_points(s: &Shape) -> Vec<(f64, f64)> {
    match s {
        Shape::Circle { center, radius } => circle_points(*center, *radius, 96),
        Shape::Rect { lower, upper } => vec![
            (lower.0, lower.1),
            (upper.0, lower.1),
            (upper.0, upper.1),
            (lower.0, upper.1),
            (lower.0, lower.1),
        ],
        Shape::Polygon(p) => p.clone(),
    }
}

/// The data extent of a panel in plotted coordinates, x and y.
fn extent(p: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut ex = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ey = ex;
    let mut add = |x: Option<f64>, y: Option<f64>| {
        if let Some(x) = x {
            ex = (ex.0.min(x), ex.1.max(x));
        }
        if let Some(y) = y {
            ey = (ey.0.min(y), ey.1.max(y));
        }
    };
    for s in &p.series {
        for (x, y) in s.xs.iter().zip(&s.ys) {
            let (a, b) = (tx(&p.x, *x), tx(&p.y, *y));
            if a.is_some() && b.is_some() {
                add(a, b);
            }
        }
    }
    for l in &p.limits {
        for v in &l.values {
            if l.vertical {
                add(tx(&p.x, *v), None);
            } else {
                add(None, tx(&p.y, *v));
            }
        }
    }
    for r in &p.regions {
        for (x, y) in shape_points(&r.shape) {
            add(tx(&p.x, x), tx(&p.y, y));
        }
    }
    for n in &p.notes {
        add(tx(&p.x, n.at.0), tx(&p.y, n.at.1));
    }
    if let Some(h) = &p.heatmap {
        let (x0, x1) = cell_edges(&h.xs);
        let (y0, y1) = cell_edges(&h.ys);
        add(Some(x0), Some(y0));
        add(Some(x1), Some(y1));
    }
    (ex, ey)
}

/// The outer edges of cells centred on `c`.
fn cell_edges(c: &[f64]) -> (f64, f64) {
    match c {
        [] => (0.0, 1.0),
        [v] => (v - 0.5, v + 0.5),
        _ => (
            c[0] - 0.5 * (c[1] - c[0]),
            c[c.len() - 1] + 0.5 * (c[c.len() - 1] - c[c.len() - 2]),
        ),
    }
}

/// The boundaries between cells centred on `c` (one more than `c`).
fn cell_bounds(c: &[f64]) -> Vec<f64> {
    let (a, b) = cell_edges(c);
    let mut v = vec![a];
    v.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    v.push(b);
    v
}

/// A colour of the viridis-like map at `u` in [0, 1].
fn colormap(u: f64) -> RGBColor {
    const STOPS: [Rgb; 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = u * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn check(fig: &Figure) -> Result<(), PlotError> {
    if fig.panels.is_empty() {
        return Err(PlotError::NoPanels(fig.title.clone()));
    }
    for p in &fig.panels {
        for s in &p.series {
            if s.xs.len() != s.ys.len() {
                return Err(PlotError::LengthMismatch {
                    series: s.name.clone(),
                    xs: s.xs.len(),
                    ys: s.ys.len(),
                });
            }
        }
        if let Some(h) = &p.heatmap {
            if h.z.len() != h.ys.len() || h.z.iter().any(|r| r.len() != h.xs.len()) {
                return Err(PlotError::HeatmapShape {
                    label: h.label.clone(),
                    rows: h.ys.len(),
                    cols: h.xs.len(),
                });
            }
        }
    }
    Ok(())
}

/// Renders `fig` to an SVG document.
pub(super) fn render(fig: &Figure) -> Result<String, PlotError> {
    check(fig)?;
    let fail = |e: &dyn std::fmt::Display| PlotError::Draw {
        figure: fig.title.clone(),
        message: e.to_string(),
    };
    let cols = fig.columns.min(fig.panels.len()).max(1);
    let rows = fig.panels.len().div_ceil(cols);
    let (pw, ph) = fig.panel_size;
    let size = (pw * cols as u32, ph * rows as u32 + TITLE_PX);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let body = root
            .titled(&fig.title, ("sans-serif", 22).into_font().color(&BLACK))
            .map_err(|e| fail(&e))?;
        for (p, area) in fig.panels.iter().zip(body.split_evenly((rows, cols))) {
            draw_panel(p, &area).map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(buf)
}

type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn draw_panel(p: &Panel, area: &Area<'_>) -> DrawResult {
    let entries = entries(p);
    let outside = p.legend == Corner::Right && !entries.is_empty();
    let (area, strip) = if outside {
        let chars = entries
            .iter()
            .map(|e| e.name.chars().count())
            .max()
            .unwrap_or(0);
        let lw = (chars as u32 * 8 + 56).clamp(120, 330);
        let w = area.dim_in_pixel().0;
        let (a, b) = area.split_horizontally(w.saturating_sub(lw));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    let (w, h) = area.dim_in_pixel();
    let (main, bar) = if p.heatmap.is_some() {
        let (a, b) = area.split_horizontally(w.saturating_sub(COLORBAR_PX));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    let mw = main.dim_in_pixel().0;
    let caption_px = if p.title.is_empty() { 0 } else { 24 };
    let plot_w = mw.saturating_sub(Y_LABEL_PX + 2 * MARGIN_PX).max(40);
    let plot_h = h
        .saturating_sub(X_LABEL_PX + 2 * MARGIN_PX + caption_px)
        .max(40);
    let (ex, ey) = extent(p);
    let mut sx = Scale::new(&p.x, ex, plot_w);
    let mut sy = Scale::new(&p.y, ey, plot_h);
    if p.equal_aspect {
        let (ux, uy) = (
            (sx.hi - sx.lo) / plot_w as f64,
            (sy.hi - sy.lo) / plot_h as f64,
        );
        if ux > uy {
            let c = 0.5 * (sy.lo + sy.hi);
            let half = 0.5 * ux * plot_h as f64;
            sy = Scale::with_range(&p.y, c - half, c + half, plot_h);
        } else {
            let c = 0.5 * (sx.lo + sx.hi);
            let half = 0.5 * uy * plot_w as f64;
            sx = Scale::with_range(&p.x, c - half, c + half, plot_w);
        }
    }
    let mut builder = ChartBuilder::on(&main);
    builder
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABEL_PX)
        .y_label_area_size(Y_LABEL_PX);
    if !p.title.is_empty() {
        builder.caption(&p.title, ("sans-serif", 18));
    }
    let mut chart = builder.build_cartesian_2d(sx.coord(), sy.coord())?;
    let fx = |v: &f64| sx.label_of(v);
    let fy = |v: &f64| sy.label_of(v);
    chart
        .configure_mesh()
        .x_desc(p.x.label.as_str())
        .y_desc(p.y.label.as_str())
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(238, 238, 238))
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .draw()?;
    let mut legend = false;
    if let Some(hm) = &p.heatmap {
        draw_heatmap(&mut chart, hm, bar.as_ref(), plot_h)?;
    }
    for r in &p.regions {
        let pts: Vec<(f64, f64)> = shape_points(&r.shape)
            .into_iter()
            .filter_map(|(x, y)| Some((tx(&p.x, x)?, tx(&p.y, y)?)))
            .collect();
        let c = rgb(r.color);
        if r.opacity > 0.0 {
            let fill = c.mix(r.opacity).filled();
            let a = chart.draw_series(std::iter::once(Polygon::new(pts.clone(), fill)))?;
            if !r.name.is_empty() {
                legend = true;
                a.label(r.name.as_str())
                    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], fill));
            }
            chart.draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(1))))?;
        } else {
            let style = c.stroke_width(1);
            let a = chart.draw_series(std::iter::once(DashedPathElement::new(pts, 5, 3, style)))?;
            if !r.name.is_empty() {
                legend = true;
                a.label(r.name.as_str()).legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 20, y)], 5, 3, style)
                });
            }
        }
    }
    let px_per = (
        plot_w as f64 / (sx.hi - sx.lo),
        plot_h as f64 / (sy.hi - sy.lo),
    );
    let mut color_k = 0;
    for s in &p.series {
        let c = rgb(s.color.unwrap_or_else(|| {
            color_k += 1;
            PALETTE[(color_k - 1) % PALETTE.len()]
        }));
        let style = c.stroke_width(s.width);
        let mut pts: Vec<Option<(f64, f64)>> =
            s.xs.iter()
                .zip(&s.ys)
                .map(|(x, y)| {
                    let (a, b) = (tx(&p.x, *x)?, tx(&p.y, *y)?);
                    (sx.contains(a) && sy.contains(b)).then_some((a, b))
                })
                .collect();
        if s.mark == Mark::Step {
            let mut st = Vec::with_capacity(2 * pts.len());
            for (k, q) in pts.iter().enumerate() {
                st.push(*q);
                if let (Some((_, y)), Some(Some((xn, _)))) = (q, pts.get(k + 1)) {
                    st.push(Some((*xn, *y)));
                }
            }
            pts = st;
        }
        let runs: Vec<Vec<(f64, f64)>> = pts
            .split(Option::is_none)
            .map(|r| r.iter().flatten().copied().collect::<Vec<_>>())
            .filter(|r| !r.is_empty())
            .map(|r| {
                if s.mark == Mark::Scatter {
                    r
                } else {
                    thin(r, px_per)
                }
            })
            .collect();
        let named = !s.name.is_empty();
        let mut labelled = false;
        let width = s.width;
        for run in runs {
            let anno =
                match s.mark {
                    Mark::Line | Mark::Step => chart.draw_series(LineSeries::new(run, style))?,
                    Mark::Dashed => chart
                        .draw_series(std::iter::once(DashedPathElement::new(run, 8, 5, style)))?,
                    Mark::Scatter => chart
                        .draw_series(run.into_iter().map(|q| Circle::new(q, width, c.filled())))?,
                };
            if named && !labelled {
                labelled = true;
                legend = true;
                let mark = s.mark;
                anno.label(s.name.as_str()).legend(
                    move |(x, y)| -> DynElement<'static, SVGBackend, (i32, i32)> {
                        match mark {
                            Mark::Scatter => Circle::new((x + 10, y), width, c.filled()).into_dyn(),
                            Mark::Dashed => {
                                DashedPathElement::new(vec![(x, y), (x + 20, y)], 6, 3, style)
                                    .into_dyn()
                            }
                            _ => PathElement::new(vec![(x, y), (x + 20, y)], style).into_dyn(),
                        }
                    },
                );
            }
        }
    }
    for (k, l) in p.limits.iter().enumerate() {
        let (c, dash, gap) = LIMIT_STYLES[k % LIMIT_STYLES.len()];
        let style = rgb(c).stroke_width(2);
        let mut first = true;
        for v in &l.values {
            let line = if l.vertical {
                match tx(&p.x, *v) {
                    Some(x) if sx.contains(x) => vec![(x, sy.lo), (x, sy.hi)],
                    _ => continue,
                }
            } else {
                match tx(&p.y, *v) {
                    Some(y) if sy.contains(y) => vec![(sx.lo, y), (sx.hi, y)],
                    _ => continue,
                }
            };
            let a = chart.draw_series(std::iter::once(DashedPathElement::new(
                line, dash, gap, style,
            )))?;
            if first && !l.name.is_empty() {
                legend = true;
                a.label(l.name.as_str()).legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 20, y)], dash.min(6), gap, style)
                });
            }
            first = false;
        }
    }
    for n in &p.notes {
        if let (Some(x), Some(y)) = (tx(&p.x, n.at.0), tx(&p.y, n.at.1)) {
            let font = ("sans-serif", 16).into_font().color(&rgb(n.color)).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ),
            );
            chart.draw_series(std::iter::once(Text::new(n.text.clone(), (x, y), font)))?;
        }
    }
    if let Some(strip) = &strip {
        draw_strip(strip, &entries, MARGIN_PX + caption_px + 6)?;
    } else if legend {
        chart
            .configure_series_labels()
            .position(match p.legend {
                Corner::UpperRight => SeriesLabelPosition::UpperRight,
                Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
                Corner::LowerRight => SeriesLabelPosition::LowerRight,
                Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
                Corner::UpperMiddle => SeriesLabelPosition::UpperMiddle,
                Corner::LowerMiddle => SeriesLabelPosition::LowerMiddle,
                Corner::Right => SeriesLabelPosition::UpperRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.5))
            .label_font(("sans-serif", 15))
            .draw()?;
    }
    Ok(())
}

/// How a legend entry is drawn.
enum Sample {
    Line(ShapeStyle),
    Dashed(ShapeStyle, u32, u32),
    Dot(RGBColor, u32),
    Fill(ShapeStyle),
}

/// One legend entry.
struct Entry {
    name: String,
    sample: Sample,
}

/// The series colour of each series of `p`, in order (the palette for those without one).
fn series_colors(p: &Panel) -> Vec<RGBColor> {
    let mut k = 0;
    p.series
        .iter()
        .map(|s| {
            rgb(s.color.unwrap_or_else(|| {
                k += 1;
                PALETTE[(k - 1) % PALETTE.len()]
            }))
        })
        .collect()
}

/// The legend entries of `p`, in drawing order: named regions, series, limits.
fn entries(p: &Panel) -> Vec<Entry> {
    let mut out = Vec::new();
    for r in p.regions.iter().filter(|r| !r.name.is_empty()) {
        let c = rgb(r.color);
        let sample = if r.opacity > 0.0 {
            Sample::Fill(c.mix(r.opacity).filled())
        } else {
            Sample::Dashed(c.stroke_width(1), 5, 3)
        };
        out.push(Entry {
            name: r.name.clone(),
            sample,
        });
    }
    for (s, c) in p.series.iter().zip(series_colors(p)) {
        if s.name.is_empty() {
            continue;
        }
        let style = c.stroke_width(s.width);
        let sample = match s.mark {
            Mark::Line | Mark::Step => Sample::Line(style),
            Mark::Dashed => Sample::Dashed(style, 6, 3),
            Mark::Scatter => Sample::Dot(c, s.width),
        };
        out.push(Entry {
            name: s.name.clone(),
            sample,
        });
    }
    for (k, l) in p.limits.iter().enumerate() {
        if l.name.is_empty() {
            continue;
        }
        let (c, dash, gap) = LIMIT_STYLES[k % LIMIT_STYLES.len()];
        out.push(Entry {
            name: l.name.clone(),
            sample: Sample::Dashed(rgb(c).stroke_width(2), dash.min(6), gap),
        });
    }
    out
}

/// The legend beside the plot: one row per entry from pixel row `top`.
fn draw_strip(strip: &Area<'_>, entries: &[Entry], top: u32) -> DrawResult {
    let row = 22;
    let (w, _) = strip.dim_in_pixel();
    let bottom = top + row * entries.len() as u32 + 2;
    strip.draw(&Rectangle::new(
        [(0, top as i32 - 2), (w as i32 - 4, bottom as i32)],
        WHITE.mix(0.85).filled(),
    ))?;
    strip.draw(&Rectangle::new(
        [(0, top as i32 - 2), (w as i32 - 4, bottom as i32)],
        BLACK.mix(0.5),
    ))?;
    for (k, e) in entries.iter().enumerate() {
        let y = (top + 10 + row * k as u32) as i32;
        let (x0, x1) = (8, 34);
        match &e.sample {
            Sample::Line(st) => strip.draw(&PathElement::new(vec![(x0, y), (x1, y)], *st))?,
            Sample::Dashed(st, d, g) => {
                strip.draw(&DashedPathElement::new(vec![(x0, y), (x1, y)], *d, *g, *st))?
            }
            Sample::Dot(c, r) => strip.draw(&Circle::new((21, y), *r + 1, c.filled()))?,
            Sample::Fill(st) => strip.draw(&Rectangle::new([(x0, y - 6), (x1, y + 6)], *st))?,
        }
        let font = ("sans-serif", 15).into_font().color(&BLACK).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        strip.draw(&Text::new(e.name.clone(), (x1 + 8, y), font))?;
    }
    Ok(())
}

/// `run` without the points that lie within half a pixel of the last one kept (the first
/// and last always kept): the same picture, a much smaller file.
fn thin(run: Vec<(f64, f64)>, px_per: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(run.len());
    let n = run.len();
    for (k, q) in run.into_iter().enumerate() {
        match out.last() {
            Some(l)
                if k + 1 < n
                    && ((q.0 - l.0) * px_per.0).abs() < 0.5
                    && ((q.1 - l.1) * px_per.1).abs() < 0.5 => {}
            _ => out.push(q),
        }
    }
    out
}

/// The heatmap's cells (with their values when annotated) and its colour bar in `bar`.
fn draw_heatmap(
    chart: &mut Chart<'_, '_>,
    h: &Heatmap,
    bar: Option<&Area<'_>>,
    plot_h: u32,
) -> DrawResult {
    let finite = h.z.iter().flatten().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(*v), b.max(*v))
    });
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    };
    let u = |v: f64| (v - lo) / (hi - lo);
    let bx = cell_bounds(&h.xs);
    let by = cell_bounds(&h.ys);
    for (iy, row) in h.z.iter().enumerate() {
        for (ix, v) in row.iter().enumerate() {
            let fill = if v.is_finite() {
                colormap(u(*v))
            } else {
                RGBColor(190, 190, 190)
            };
            chart.draw_series(std::iter::once(Rectangle::new(
                [(bx[ix], by[iy]), (bx[ix + 1], by[iy + 1])],
                fill.filled(),
            )))?;
            if h.annotate {
                let text = if v.is_finite() {
                    format!("{v:.3}")
                } else {
                    "no result".to_string()
                };
                let ink = if v.is_finite() && u(*v) < 0.6 {
                    WHITE
                } else {
                    BLACK
                };
                let font = ("sans-serif", 16).into_font().color(&ink).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Center,
                    ),
                );
                chart.draw_series(std::iter::once(Text::new(text, (h.xs[ix], h.ys[iy]), font)))?;
            }
        }
    }
    let Some(bar) = bar else { return Ok(()) };
    let axis = Axis {
        label: h.label.clone(),
        ..Default::default()
    };
    let sz = Scale::with_range(&axis, lo, hi, plot_h);
    let xs = Scale {
        lo: 0.0,
        hi: 1.0,
        ticks: Vec::new(),
        minor: Vec::new(),
        labels: Vec::new(),
    };
    let mut c = ChartBuilder::on(bar)
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABEL_PX)
        .right_y_label_area_size(80)
        .build_cartesian_2d(xs.coord(), sz.coord())?;
    let fz = |v: &f64| sz.label_of(v);
    c.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .y_desc(h.label.as_str())
        .y_label_formatter(&fz)
        .axis_desc_style(("sans-serif", 17))
        .label_style(("sans-serif", 15))
        .draw()?;
    let n = 64;
    c.draw_series((0..n).map(|k| {
        let a = lo + (hi - lo) * k as f64 / n as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / n as f64;
        Rectangle::new([(0.0, a), (1.0, b)], colormap(u(0.5 * (a + b))).filled())
    }))?;
    Ok(())
}
