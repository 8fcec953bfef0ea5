//! The one plotting module of the thesis app: figures of one or more panels, drawn to SVG
//! with `plotters` (its SVG backend only: no system library, no font file).
//!
//! A figure is built by value and rendered with [`Figure::svg`]:
//!
//! ```
//! use thesis::plot::{Figure, Panel};
//! let t: Vec<f64> = (0..=50).map(|k| k as f64 * 0.02).collect();
//! let v: Vec<f64> = t.iter().map(|t| (3.0 * t).sin()).collect();
//! let svg = Figure::new("Fig. 5.10 analogue: joint velocity, test case 1")
//!     .caption("What the figure shows, and how it differs from the thesis's.")
//!     .panel(
//!         Panel::new("t [s]", "q̇₁ [rad/s]")
//!             .line("joint 1", &t, &v)
//!             .limit_pm("velocity limit ±0.9 rad/s", 0.9),
//!     )
//!     .svg()?;
//! assert!(svg.contains("q̇₁ [rad/s]") && svg.contains("velocity limit"));
//! # Ok::<(), thesis::plot::PlotError>(())
//! ```
//!
//! What every figure gets: axis labels (pass the unit in the label, `t [s]`), tick values
//! on 1-2-5 steps ([`nice_ticks`]), decades on log axes, a legend whenever a series, limit
//! or region has a name, limit lines each in its own colour and dash pattern, shaded
//! forbidden regions (circles, rectangles, bands), text notes (e.g. numbered robot poses)
//! and heatmaps with a colour bar.

mod draw;

pub use draw::nice_ticks;

/// A colour, `(r, g, b)`.
pub type Rgb = (u8, u8, u8);

/// Series colours, in order (the usual ten-colour palette).
pub const PALETTE: [Rgb; 10] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (148, 103, 189),
    (255, 127, 14),
    (140, 86, 75),
    (23, 190, 207),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
];

/// What went wrong drawing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A series whose x and y values differ in number.
    #[error("series `{series}` has {xs} x values but {ys} y values; give one y per x")]
    LengthMismatch {
        /// The series' name.
        series: String,
        /// Number of x values.
        xs: usize,
        /// Number of y values.
        ys: usize,
    },
    /// A heatmap whose value grid does not match its x and y centres.
    #[error("heatmap `{label}` needs {rows} rows of {cols} values; give z[y][x] for every centre")]
    HeatmapShape {
        /// The heatmap's colour-bar label.
        label: String,
        /// Number of y centres.
        rows: usize,
        /// Number of x centres.
        cols: usize,
    },
    /// A figure without panels.
    #[error("figure `{0}` has no panel; add one with Figure::panel")]
    NoPanels(String),
    /// The drawing backend failed.
    #[error("drawing figure `{figure}` failed: {message}")]
    Draw {
        /// The figure's title.
        figure: String,
        /// The backend's message.
        message: String,
    },
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A solid line through the points.
    Line,
    /// A dashed line through the points.
    Dashed,
    /// A filled circle at each point.
    Scatter,
    /// A staircase: each value held until the next x.
    Step,
}

/// One data series of a panel.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text; empty for no legend entry.
    pub name: String,
    /// x values.
    pub xs: Vec<f64>,
    /// y values (one per x; non-finite values break the line).
    pub ys: Vec<f64>,
    /// How it is drawn.
    pub mark: Mark,
    /// Its colour (default: the next palette colour).
    pub color: Option<Rgb>,
    /// Line width or marker radius in pixels.
    pub width: u32,
}

impl Series {
    /// A series of `mark` through `(xs[k], ys[k])`.
    pub fn new(name: &str, xs: &[f64], ys: &[f64], mark: Mark) -> Series {
        Series {
            name: name.to_string(),
            xs: xs.to_vec(),
            ys: ys.to_vec(),
            mark,
            color: None,
            width: if mark == Mark::Scatter { 3 } else { 2 },
        }
    }

    /// The same series in colour `c`.
    pub fn color(mut self, c: Rgb) -> Series {
        self.color = Some(c);
        self
    }

    /// The same series with line width (or marker radius) `w` pixels.
    pub fn width(mut self, w: u32) -> Series {
        self.width = w;
        self
    }
}

/// A limit line: a constant value drawn across the panel, each limit of a panel in its own
/// colour and dash pattern, with a legend entry.
#[derive(Clone, Debug)]
pub struct Limit {
    /// Legend text (say which limit and its value).
    pub name: String,
    /// The values drawn (one, or `+v` and `-v` for a symmetric limit).
    pub values: Vec<f64>,
    /// A vertical line at x = value instead of a horizontal one at y = value.
    pub vertical: bool,
}

/// A shape of a shaded region.
#[derive(Clone, Debug)]
pub enum Shape {
    /// A disc: centre `(x, y)` and radius, in data units.
    Circle {
        /// Centre.
        center: (f64, f64),
        /// Radius.
        radius: f64,
    },
    /// An axis-aligned rectangle from `lower` to `upper` corner.
    Rect {
        /// Lower-left corner.
        lower: (f64, f64),
        /// Upper-right corner.
        upper: (f64, f64),
    },
    /// A polygon through the points.
    Polygon(Vec<(f64, f64)>),
}

/// A region drawn under the series: forbidden space (filled) or a margin (outlined).
#[derive(Clone, Debug)]
pub struct Region {
    /// Legend text; empty for no entry (repeat a name only once per panel).
    pub name: String,
    /// Its shape.
    pub shape: Shape,
    /// Fill colour.
    pub color: Rgb,
    /// Fill opacity: 0 for an outline only (then drawn dashed).
    pub opacity: f64,
}

/// A text note at a data point (e.g. the number of a robot pose).
#[derive(Clone, Debug)]
pub struct Note {
    /// Position, data units.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Its colour.
    pub color: Rgb,
}

/// A heatmap: one coloured cell per `(x, y)` centre, with a colour bar.
#[derive(Clone, Debug)]
pub struct Heatmap {
    /// Cell centres along x (ascending).
    pub xs: Vec<f64>,
    /// Cell centres along y (ascending).
    pub ys: Vec<f64>,
    /// Values `z[iy][ix]`; a non-finite value is drawn grey (no result).
    pub z: Vec<Vec<f64>>,
    /// Colour-bar label, with the unit.
    pub label: String,
    /// Print each cell's value in it (for small grids).
    pub annotate: bool,
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Beside the plot, right of it (the default): never over the data.
    Right,
    /// Top right, inside the plot.
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
    /// Top centre.
    UpperMiddle,
    /// Bottom centre.
    LowerMiddle,
}

/// One axis of a panel.
#[derive(Clone, Debug, Default)]
pub struct Axis {
    /// Label, with the unit in brackets: `t [s]`.
    pub label: String,
    /// Logarithmic (decades; non-positive values are left out).
    pub log: bool,
    /// Fixed range (default: the data's, padded).
    pub range: Option<(f64, f64)>,
    /// Category names at 0, 1, 2, ... instead of numbers.
    pub categories: Vec<String>,
}

/// One panel: axes, series, limits, regions, notes and an optional heatmap.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Caption above the panel (may be empty).
    pub title: String,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// Data series, drawn in order.
    pub series: Vec<Series>,
    /// Limit lines.
    pub limits: Vec<Limit>,
    /// Shaded regions, drawn first.
    pub regions: Vec<Region>,
    /// Text notes, drawn last.
    pub notes: Vec<Note>,
    /// A heatmap under everything else.
    pub heatmap: Option<Heatmap>,
    /// Same scale on x and y (for paths in space).
    pub equal_aspect: bool,
    /// Where the legend goes.
    pub legend: Corner,
}

impl Panel {
    /// An empty panel with axis labels `x_label` and `y_label` (units in brackets).
    pub fn new(x_label: &str, y_label: &str) -> Panel {
        Panel {
            title: String::new(),
            x: Axis {
                label: x_label.to_string(),
                ..Default::default()
            },
            y: Axis {
                label: y_label.to_string(),
                ..Default::default()
            },
            series: Vec::new(),
            limits: Vec::new(),
            regions: Vec::new(),
            notes: Vec::new(),
            heatmap: None,
            equal_aspect: false,
            legend: Corner::Right,
        }
    }

    /// The panel with caption `t`.
    pub fn title(mut self, t: &str) -> Panel {
        self.title = t.to_string();
        self
    }

    /// Adds a series.
    pub fn series(mut self, s: Series) -> Panel {
        self.series.push(s);
        self
    }

    /// Adds a solid line.
    pub fn line(self, name: &str, xs: &[f64], ys: &[f64]) -> Panel {
        self.series(Series::new(name, xs, ys, Mark::Line))
    }

    /// Adds a dashed line.
    pub fn dashed(self, name: &str, xs: &[f64], ys: &[f64]) -> Panel {
        self.series(Series::new(name, xs, ys, Mark::Dashed))
    }

    /// Adds points.
    pub fn scatter(self, name: &str, xs: &[f64], ys: &[f64]) -> Panel {
        self.series(Series::new(name, xs, ys, Mark::Scatter))
    }

    /// Adds a staircase (each value held until the next x).
    pub fn step(self, name: &str, xs: &[f64], ys: &[f64]) -> Panel {
        self.series(Series::new(name, xs, ys, Mark::Step))
    }

    /// Adds the limit line y = `value`.
    pub fn limit(mut self, name: &str, value: f64) -> Panel {
        self.limits.push(Limit {
            name: name.to_string(),
            values: vec![value],
            vertical: false,
        });
        self
    }

    /// Adds the symmetric limit lines y = ±`value` (one legend entry).
    pub fn limit_pm(mut self, name: &str, value: f64) -> Panel {
        self.limits.push(Limit {
            name: name.to_string(),
            values: vec![value, -value],
            vertical: false,
        });
        self
    }

    /// Adds the vertical line x = `value` (e.g. the end of a motion).
    pub fn vline(mut self, name: &str, value: f64) -> Panel {
        self.limits.push(Limit {
            name: name.to_string(),
            values: vec![value],
            vertical: true,
        });
        self
    }

    /// Adds a forbidden region, filled grey-red.
    pub fn forbidden(mut self, name: &str, shape: Shape) -> Panel {
        self.regions.push(Region {
            name: name.to_string(),
            shape,
            color: (200, 80, 80),
            opacity: 0.35,
        });
        self
    }

    /// Adds a margin (e.g. an obstacle inflated by ε), outlined dashed.
    pub fn margin(mut self, name: &str, shape: Shape) -> Panel {
        self.regions.push(Region {
            name: name.to_string(),
            shape,
            color: (200, 80, 80),
            opacity: 0.0,
        });
        self
    }

    /// Adds a region of any colour and opacity.
    pub fn region(mut self, r: Region) -> Panel {
        self.regions.push(r);
        self
    }

    /// Adds the text `text` at `(x, y)`.
    pub fn note(mut self, x: f64, y: f64, text: &str) -> Panel {
        self.notes.push(Note {
            at: (x, y),
            text: text.to_string(),
            color: (0, 0, 0),
        });
        self
    }

    /// Sets the heatmap.
    pub fn heatmap(mut self, h: Heatmap) -> Panel {
        self.heatmap = Some(h);
        self
    }

    /// A logarithmic y axis.
    pub fn log_y(mut self) -> Panel {
        self.y.log = true;
        self
    }

    /// A logarithmic x axis.
    pub fn log_x(mut self) -> Panel {
        self.x.log = true;
        self
    }

    /// Fixes the x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Panel {
        self.x.range = Some((lo, hi));
        self
    }

    /// Fixes the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Panel {
        self.y.range = Some((lo, hi));
        self
    }

    /// Names the x values 0, 1, 2, ... by `names`.
    pub fn x_categories(mut self, names: &[String]) -> Panel {
        self.x.categories = names.to_vec();
        self
    }

    /// Names the y values 0, 1, 2, ... by `names`.
    pub fn y_categories(mut self, names: &[String]) -> Panel {
        self.y.categories = names.to_vec();
        self
    }

    /// The same data units per pixel on both axes.
    pub fn equal_aspect(mut self) -> Panel {
        self.equal_aspect = true;
        self
    }

    /// Places the legend.
    pub fn legend(mut self, c: Corner) -> Panel {
        self.legend = c;
        self
    }
}

/// A figure: a title naming the thesis figure it mirrors, a caption for the report, and
/// panels laid out in rows of [`Figure::columns`].
#[derive(Clone, Debug)]
pub struct Figure {
    /// Title, drawn on top: name the thesis figure (`Fig. 5.10 analogue: ...`).
    pub title: String,
    /// The report's caption: what it shows, which thesis figure, how ours differs.
    pub caption: String,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

impl Figure {
    /// An empty figure titled `title` (name the thesis figure in it).
    pub fn new(title: &str) -> Figure {
        Figure {
            title: title.to_string(),
            caption: String::new(),
            panels: Vec::new(),
            columns: 1,
            panel_size: (900, 380),
        }
    }

    /// The figure with the report caption `c`.
    pub fn caption(mut self, c: &str) -> Figure {
        self.caption = c.to_string();
        self
    }

    /// Adds a panel.
    pub fn panel(mut self, p: Panel) -> Figure {
        self.panels.push(p);
        self
    }

    /// Lays the panels out `n` a row.
    pub fn columns(mut self, n: usize) -> Figure {
        self.columns = n.max(1);
        self
    }

    /// Sets the size of each panel in pixels.
    pub fn panel_size(mut self, w: u32, h: u32) -> Figure {
        self.panel_size = (w.max(120), h.max(100));
        self
    }

    /// The thesis figure named in the title (`"5.10"` of `"Fig. 5.10 analogue"`), if any.
    pub fn thesis_number(&self) -> Option<String> {
        thesis_number(&self.title)
    }

    /// The figure as an SVG document.
    pub fn svg(&self) -> Result<String, PlotError> {
        draw::render(self)
    }
}

/// The first `N.M` after `Fig.` or `Figs.` in `text`.
pub fn thesis_number(text: &str) -> Option<String> {
    let i = text.find("Fig")?;
    let rest = &text[i..];
    let start = rest.find(|c: char| c.is_ascii_digit())?;
    let num: String = rest[start..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let num = num.trim_end_matches('.').to_string();
    num.contains('.').then_some(num)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(svg: &str) -> roxmltree::Document<'_> {
        roxmltree::Document::parse(svg).expect("well-formed SVG")
    }

    fn texts(svg: &str) -> Vec<String> {
        parse(svg)
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_string())
            .collect()
    }

    #[test]
    fn a_figure_names_its_axes_limits_and_legend_in_well_formed_svg() {
        let t: Vec<f64> = (0..=20).map(|k| k as f64 * 0.05).collect();
        let a: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
        let b: Vec<f64> = t.iter().map(|t| -t).collect();
        let svg = Figure::new("Fig. 5.10 analogue: a & b < c")
            .panel(
                Panel::new("t [s]", "q̇ [rad/s]")
                    .line("joint 1", &t, &a)
                    .step("joint 2", &t, &b)
                    .limit_pm("limit ±1.5 rad/s", 1.5)
                    .limit("other limit 1.8 rad/s", 1.8),
            )
            .svg()
            .unwrap();
        let tx = texts(&svg);
        for want in [
            "Fig. 5.10 analogue: a & b < c",
            "t [s]",
            "q̇ [rad/s]",
            "joint 1",
            "joint 2",
            "limit ±1.5 rad/s",
            "other limit 1.8 rad/s",
        ] {
            assert!(tx.iter().any(|s| s == want), "{want} missing in {tx:?}");
        }
        // Nice ticks: 0, 0.2, ..., 1 on the time axis.
        assert!(tx.iter().any(|s| s == "0.4"), "{tx:?}");
        // The two limits differ in dash pattern or colour.
        let doc = parse(&svg);
        let dashes: std::collections::BTreeSet<String> = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .filter_map(|n| n.attribute("stroke").map(str::to_string))
            .collect();
        assert!(
            dashes.len() >= 4,
            "series and limits in distinct colours: {dashes:?}"
        );
    }

    #[test]
    fn nice_ticks_fall_on_one_two_five_steps() {
        assert_eq!(nice_ticks(0.0, 1.0, 6), vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        let t = nice_ticks(-15.007, 1.65, 6);
        assert!(t.contains(&-15.0) && t.contains(&0.0), "{t:?}");
        for w in t.windows(2) {
            assert!((w[1] - w[0] - 5.0).abs() < 1e-9, "{t:?}");
        }
    }

    #[test]
    fn log_axes_show_decades_and_drop_non_positive_values() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 1e-2, 1e-4, 0.0];
        let svg = Figure::new("Fig. 6.10 analogue")
            .panel(
                Panel::new("t [s]", "|a| [m/s²]")
                    .log_y()
                    .line("tip", &t, &y),
            )
            .svg()
            .unwrap();
        let tx = texts(&svg);
        assert!(tx.iter().any(|s| s == "10⁻⁴"), "{tx:?}");
        assert!(tx.iter().any(|s| s == "1"), "{tx:?}");
    }

    #[test]
    fn bad_input_is_an_error_naming_the_problem() {
        let e = Figure::new("Fig. 1.1")
            .panel(Panel::new("x [m]", "y [m]").line("s", &[0.0, 1.0], &[0.0]))
            .svg()
            .unwrap_err();
        assert!(
            e.to_string().contains("series `s` has 2 x values but 1 y"),
            "{e}"
        );
        let e = Figure::new("Fig. 1.2").svg().unwrap_err();
        assert!(e.to_string().contains("no panel"), "{e}");
        assert_eq!(
            thesis_number("Figs. 6.9-6.10 analogue").as_deref(),
            Some("6.9")
        );
        assert_eq!(thesis_number("no figure"), None);
    }

    #[test]
    fn regions_heatmaps_and_notes_render() {
        let svg = Figure::new("Fig. 5.19 analogue")
            .columns(2)
            .panel(
                Panel::new("x [m]", "y [m]")
                    .equal_aspect()
                    .forbidden(
                        "obstacle",
                        Shape::Circle {
                            center: (0.0, 0.0),
                            radius: 0.1,
                        },
                    )
                    .margin(
                        "obstacle + ε",
                        Shape::Circle {
                            center: (0.0, 0.0),
                            radius: 0.12,
                        },
                    )
                    .note(0.2, 0.2, "1"),
            )
            .panel(
                Panel::new("N + 1 [-]", "μ [-]")
                    .x_categories(&["8".into(), "12".into()])
                    .y_categories(&["0".into(), "0.3".into()])
                    .heatmap(Heatmap {
                        xs: vec![0.0, 1.0],
                        ys: vec![0.0, 1.0],
                        z: vec![vec![1.0, 1.1], vec![1.2, f64::NAN]],
                        label: "t_f [s]".into(),
                        annotate: true,
                    }),
            )
            .svg()
            .unwrap();
        let tx = texts(&svg);
        for want in [
            "obstacle",
            "obstacle + ε",
            "1",
            "12",
            "0.3",
            "t_f [s]",
            "1.100",
        ] {
            assert!(tx.iter().any(|s| s == want), "{want} missing in {tx:?}");
        }
    }
}
