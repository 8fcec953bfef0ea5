//! SVG figures written by hand (no plotting dependency): a line plot of time series with
//! limit lines and knot markers, and the document opening the other figures share.

use std::fmt::Write as _;

/// Series colours, in order.
pub const COLORS: [&str; 7] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf",
];

/// A plotted series: name, times, values.
pub type Series = (String, Vec<f64>, Vec<f64>);

/// A line plot of several series with optional ± limits and knot markers.
pub fn line_plot(
    title: &str,
    ylabel: &str,
    series: &[Series],
    limits: &[f64],
    knots: &[f64],
) -> String {
    let (w, h, m) = (720.0, 360.0, 60.0);
    let t_max = series
        .iter()
        .flat_map(|s| s.1.iter())
        .fold(0.0f64, |a, &b| a.max(b))
        .max(1e-9);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in series {
        for &v in &s.2 {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    for &l in limits {
        lo = lo.min(-l);
        hi = hi.max(l);
    }
    if hi.is_nan() || lo.is_nan() || hi <= lo {
        lo -= 1.0;
        hi += 1.0;
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let px = |t: f64| m + (w - 1.4 * m) * t / t_max;
    let py = |v: f64| h - m - (h - 1.7 * m) * (v - lo) / (hi - lo);
    let mut s = svg_open(w, h, title, 20.0);
    let _ = writeln!(
        s,
        r#"<line x1="{m}" y1="{}" x2="{}" y2="{}" stroke="black"/>"#,
        h - m,
        w - 0.4 * m,
        h - m
    );
    let _ = writeln!(
        s,
        r#"<line x1="{m}" y1="{}" x2="{m}" y2="{}" stroke="black"/>"#,
        h - m,
        0.7 * m
    );
    for k in 0..=4 {
        let v = lo + (hi - lo) * k as f64 / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{v:.3}</text>"#,
            m - 4.0,
            py(v) + 4.0
        );
        let t = t_max * k as f64 / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{t:.2}</text>"#,
            px(t),
            h - m + 16.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">t (s)</text>"#,
        w / 2.0,
        h - 18.0
    );
    let _ = writeln!(
        s,
        r#"<text x="14" y="{}" transform="rotate(-90 14 {})" text-anchor="middle">{ylabel}</text>"#,
        h / 2.0,
        h / 2.0
    );
    for &l in limits {
        for v in [l, -l] {
            let _ = writeln!(
                s,
                r#"<line x1="{m}" y1="{y}" x2="{}" y2="{y}" stroke="gray" stroke-dasharray="5,4"/>"#,
                w - 0.4 * m,
                y = py(v)
            );
        }
    }
    for (k, (name, ts, vs)) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let pts: Vec<String> = ts
            .iter()
            .zip(vs)
            .map(|(t, v)| format!("{:.2},{:.2}", px(*t), py(*v)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{c}" stroke-width="1.5" points="{}"/>"#,
            pts.join(" ")
        );
        // Legend: three entries a row.
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" fill="{c}">{name}</text>"#,
            m + 10.0 + 200.0 * (k % 3) as f64,
            0.7 * m - 6.0 + 14.0 * (k / 3) as f64
        );
        // Knot markers on the interpolant.
        for &tk in knots {
            let j = ts
                .partition_point(|&t| t < tk)
                .min(ts.len().saturating_sub(1));
            if let Some(v) = vs.get(j) {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="2.5" fill="{c}"/>"#,
                    px(tk),
                    py(*v)
                );
            }
        }
    }
    s.push_str("</svg>\n");
    s
}

/// The opening of an SVG document: the root element, a white background and a centred title
/// at height `title_y`.
pub fn svg_open(w: f64, h: f64, title: &str, title_y: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{title_y}" text-anchor="middle" font-size="14">{title}</text>"#,
        w / 2.0
    );
    s
}
