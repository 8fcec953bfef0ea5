//! Reports of a solution: the `ocp` command's JSON summary, CSV, and SVG plots.
//!
//! The SVG writer is a few lines of hand-written markup (no fonts or other files are needed at
//! build or run time).

use std::fmt::Write as _;

use ocp_nlp::Status;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use crate::solution::{MeshInterval, MeshRound, OcpSolution, Timings, Trajectory};

/// The JSON summary of the `ocp` command: `{status, objective, tf, iterations, timings {build_s,
/// derivatives_s, solve_s, total_s}, verified, reason, max_defect_resimulated,
/// max_violation_knots, max_violation_dense, defect_resimulated, mesh [{t0, t1, degree}],
/// mesh_history [{intervals, points, max_error, objective, iterations, solve_time_s}], knots,
/// times, states {name: [..]}, controls {name: [..]}}`, states and controls in declaration
/// order (non-finite numbers as `null`; `reason` empty when verified).
pub fn summary_json(sol: &OcpSolution) -> Summary<'_> {
    let num = |v: f64| v.is_finite().then_some(v);
    Summary {
        status: sol.status,
        objective: num(sol.objective),
        tf: num(sol.tf),
        iterations: sol.iterations,
        timings: sol.timings,
        verified: sol.verification.verified,
        reason: &sol.verification.reason,
        max_defect_resimulated: num(sol.verification.max_defect_resimulated),
        max_violation_knots: num(sol.verification.max_violation_knots),
        max_violation_dense: num(sol.verification.max_violation_dense),
        defect_resimulated: num(sol.verification.defect_resimulated),
        mesh: sol.mesh_intervals(),
        mesh_history: &sol.mesh_history,
        knots: sol.times.len(),
        times: &sol.times,
        states: Named(&sol.states),
        controls: Named(&sol.controls),
    }
}

/// The JSON summary of a solution (see [`summary_json`]).
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    status: Status,
    objective: Option<f64>,
    tf: Option<f64>,
    iterations: usize,
    timings: Timings,
    verified: bool,
    reason: &'a str,
    max_defect_resimulated: Option<f64>,
    max_violation_knots: Option<f64>,
    max_violation_dense: Option<f64>,
    defect_resimulated: Option<f64>,
    mesh: Vec<MeshInterval>,
    mesh_history: &'a [MeshRound],
    knots: usize,
    times: &'a [f64],
    states: Named<'a>,
    controls: Named<'a>,
}

/// Trajectories as a JSON object `{name: values}` in their order.
#[derive(Debug)]
struct Named<'a>(&'a [Trajectory]);

impl Serialize for Named<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for t in self.0 {
            map.serialize_entry(&t.name, &t.values)?;
        }
        map.end()
    }
}

/// CSV of the knot values: `t, states..., controls..., derivatives...`.
pub fn csv(sol: &OcpSolution) -> String {
    let all: Vec<&Trajectory> = sol
        .states
        .iter()
        .chain(&sol.controls)
        .chain(&sol.derivatives)
        .collect();
    let mut s = String::from("t");
    for t in &all {
        s.push(',');
        s.push_str(&t.name);
    }
    s.push('\n');
    for (j, t) in sol.times.iter().enumerate() {
        let _ = write!(s, "{t}");
        for tr in &all {
            let _ = write!(s, ",{}", tr.values[j]);
        }
        s.push('\n');
    }
    s
}

/// An SVG plot of one variable: the interpolant (`samples` points) as a line, the knots as
/// dots, labelled axes.
pub fn svg_plot(sol: &OcpSolution, name: &str, samples: usize) -> Option<String> {
    let (ts, vs) = sol.sample(name, samples)?;
    let traj = sol
        .states
        .iter()
        .chain(&sol.controls)
        .chain(&sol.derivatives)
        .find(|t| t.name == name)?;
    let (w, h, m) = (640.0, 360.0, 56.0);
    let finite = |v: &f64| v.is_finite();
    let lo = vs
        .iter()
        .chain(&traj.values)
        .copied()
        .filter(finite)
        .fold(f64::INFINITY, f64::min);
    let hi = vs
        .iter()
        .chain(&traj.values)
        .copied()
        .filter(finite)
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if !lo.is_finite() || !hi.is_finite() {
        (-1.0, 1.0)
    } else if hi - lo < 1e-12 {
        (lo - 0.5, hi + 0.5)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    };
    let (t0, tf) = (sol.t0, sol.tf);
    let span = if tf > t0 { tf - t0 } else { 1.0 };
    let px = |t: f64| m + (w - 1.5 * m) * (t - t0) / span;
    let py = |v: f64| h - m - (h - 1.6 * m) * (v - lo) / (hi - lo);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" font-family="sans-serif" font-size="16" text-anchor="middle">{} — {} ({:?}, {} knots)</text>"#,
        w / 2.0,
        xml(name),
        xml(&sol.problem),
        sol.method,
        sol.times.len()
    );
    // Axes and ticks.
    let _ = writeln!(
        s,
        r#"<path d="M{m} {} H{} M{m} {} V{}" stroke="black" fill="none"/>"#,
        h - m,
        w - 0.5 * m,
        h - m,
        0.6 * m
    );
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let t = t0 + f * span;
        let v = lo + f * (hi - lo);
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="11" text-anchor="middle">{}</text>"#,
            px(t),
            h - m + 16.0,
            fmt_num(t)
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="11" text-anchor="end">{}</text>"#,
            m - 6.0,
            py(v) + 4.0,
            fmt_num(v)
        );
        let _ = writeln!(
            s,
            r##"<path d="M{m} {:.1} H{:.1}" stroke="#ddd" fill="none"/>"##,
            py(v),
            w - 0.5 * m
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="12" text-anchor="middle">t</text>"#,
        w / 2.0,
        h - 12.0
    );
    // Interpolant.
    let mut d = String::new();
    for (k, (t, v)) in ts.iter().zip(&vs).enumerate() {
        if v.is_finite() {
            let _ = write!(
                d,
                "{}{:.2} {:.2} ",
                if k == 0 { "M" } else { "L" },
                px(*t),
                py(*v)
            );
        }
    }
    let _ = writeln!(
        s,
        r##"<path d="{}" stroke="#1f77b4" stroke-width="1.5" fill="none"/>"##,
        d.trim_end()
    );
    // Knots.
    for (t, v) in sol.times.iter().zip(&traj.values) {
        if v.is_finite() {
            let _ = writeln!(
                s,
                r##"<circle cx="{:.2}" cy="{:.2}" r="3" fill="#d62728"/>"##,
                px(*t),
                py(*v)
            );
        }
    }
    s.push_str("</svg>\n");
    Some(s)
}

fn fmt_num(v: f64) -> String {
    if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e4) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s.is_empty() || s == "-" || s == "-0" {
            "0".into()
        } else {
            s.into()
        }
    } else {
        format!("{v:.2e}")
    }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
