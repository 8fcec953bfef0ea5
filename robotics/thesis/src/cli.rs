//! The command line: one subcommand per example, each a thin call into the run modules.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use robotics::sixaxis::SixAxisSettings;

use crate::ch6::{itee_methods_text, itee_options_tol, itee_plots, run_itee_with, run_shapers};
use crate::ch6::{ITEE_NLP_TOL, ROBUST_KNOTS};
use crate::error::Result;
use crate::files::{check_output, check_output_dir, write_json};
use crate::robot::{inspect_robot, robot_text};
use crate::sixaxis::{
    init_by_name, run_poses, run_sixaxis, six_summary, sixaxis_plots, solve_sixaxis,
};
use crate::table53::{run_table53, CellBudget, TABLE53_KNOTS, TABLE53_MU};
use crate::wafer::{run_wafer, summary_line, wafer_plots};

/// `thesis`: the examples of Zhao (2018), solved with ocp.
#[derive(Parser)]
#[command(
    name = "thesis",
    about = "The examples of Zhao (2018), solved with ocp"
)]
pub struct Cli {
    /// The example to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The examples.
#[derive(Subcommand)]
pub enum Command {
    /// The wafer-handling robot of Section 5.4 (5.33)-(5.36).
    Wafer {
        /// Test case: 1 (to the right port) or 2 (to the left port).
        #[arg(long, default_value_t = 1)]
        case: u8,
        /// Chebyshev–Gauss–Lobatto knots N + 1.
        #[arg(long, default_value_t = 20)]
        knots: usize,
        /// Tighten every limit to (1 - margin) of Table 5.1.
        #[arg(long, default_value_t = 0.0)]
        margin: f64,
        /// The raw knot setting of the thesis: no check points, no refinement.
        #[arg(long)]
        no_refine: bool,
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// The 6-axis robot of Section 5.4 (5.37)-(5.43).
    Sixaxis {
        /// Chebyshev–Gauss–Lobatto knots N + 1.
        #[arg(long, default_value_t = 12)]
        knots: usize,
        /// Jerk weight μ of (5.39).
        #[arg(long, default_value_t = 0.3)]
        mu: f64,
        /// Initialisation: naive (straight joint line) or intuitive (through q_mid).
        #[arg(long, default_value = "intuitive")]
        init: String,
        /// The raw knot setting: no check points, no refinement.
        #[arg(long)]
        no_refine: bool,
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Table 5.3: N + 1 x μ x init for the 6-axis robot, raw and verified, in parallel.
    Table53 {
        /// Write the JSON cells here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Most refinement rounds of a μ = 0 cell's verification.
        #[arg(long, default_value_t = CellBudget::default().mu0_rounds)]
        mu0_rounds: usize,
        /// Most NLP iterations per refinement round of a μ = 0 cell's verification.
        #[arg(long, default_value_t = CellBudget::default().mu0_round_iter)]
        mu0_round_iter: usize,
        /// Only these N + 1 (repeat the flag; default: Table 5.3's).
        #[arg(long = "knots")]
        knots: Vec<usize>,
        /// Only these μ (repeat the flag; default: 0, 0.3, 10).
        #[arg(long = "mu")]
        mus: Vec<f64>,
    },
    /// Several start/target pairs of the 6-axis robot (Fig. 5.20), N + 1 = 12, μ = 0.3.
    Poses {
        /// Write the JSON results here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// The input-shaping checks of Sections 3.4 and 4.4 and the sensitivity curves.
    Shapers {
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// The ITEE problem of Section 6.3 and its simulation beside the shapers.
    Itee {
        /// Pseudospectral points N + 1.
        #[arg(long, default_value_t = 15)]
        knots: usize,
        /// NLP tolerance of the nominal problem (on the cost scaled by 1000).
        #[arg(long, default_value_t = ITEE_NLP_TOL)]
        nlp_tol: f64,
        /// Pseudospectral points of the robust variant (five payload models).
        #[arg(long, default_value_t = ROBUST_KNOTS)]
        robust_knots: usize,
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots (Figs. 6.5-6.10 analogues) into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Chapters 2 and 3 on the flexible-joint 6-axis robot: tracking controllers
    /// (feedforward + PID, backstepping exact and nominal, neuroadaptive), identification and
    /// zero-time-delay shaping for smooth settling.
    Control {
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Loads and checks a URDF and prints its serial chain (joints, axes, limits, masses);
    /// exit code 2 for an unreadable or invalid file.
    Robot {
        /// The URDF file.
        file: PathBuf,
        /// Tip link of the chain (default: the leaf link with the most moving joints above it).
        #[arg(long)]
        tip: Option<String>,
        /// Write the chain as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Every example; writes OUT/index.md with tables and plots.
    All {
        /// Output directory.
        #[arg(long, default_value = "report")]
        out: PathBuf,
    },
}

/// Checks the output paths of `command` (JSON files, plot directories) before any solve, so a
/// typo costs no solve.
pub fn check_outputs(command: &Command) -> Result<()> {
    let (json, plot) = match command {
        Command::Wafer { json, plot, .. }
        | Command::Sixaxis { json, plot, .. }
        | Command::Poses { json, plot }
        | Command::Itee { json, plot, .. }
        | Command::Control { json, plot } => (json, plot),
        Command::Table53 { json, .. } | Command::Shapers { json } | Command::Robot { json, .. } => {
            (json, &None)
        }
        Command::All { .. } => (&None, &None),
    };
    check_output(json.as_deref())?;
    plot.as_deref().map_or(Ok(()), check_output_dir)
}

/// The plot directory of `command`, if it names one that does not exist yet.
fn new_plot_dir(command: &Command) -> Option<PathBuf> {
    match command {
        Command::Wafer { plot, .. }
        | Command::Sixaxis { plot, .. }
        | Command::Poses { plot, .. }
        | Command::Itee { plot, .. }
        | Command::Control { plot, .. } => plot.clone().filter(|p| !p.exists()),
        _ => None,
    }
}

/// Runs one subcommand, its output paths checked first ([`check_outputs`]). A plot directory
/// the run created is removed again when the run fails before writing into it.
pub fn run(command: Command) -> Result<()> {
    let created = new_plot_dir(&command);
    let result = check_outputs(&command).and_then(|()| run_checked(command));
    if let (Err(_), Some(dir)) = (&result, created) {
        // Only an empty directory is removed: a plot already written stays.
        let _ = std::fs::remove_dir(dir);
    }
    result
}

/// Runs one subcommand whose outputs were checked.
fn run_checked(command: Command) -> Result<()> {
    match command {
        Command::Wafer {
            case,
            knots,
            margin,
            no_refine,
            json,
            plot,
        } => {
            let run = run_wafer(case, knots, margin, !no_refine)?;
            println!("{}", summary_line(&run.result));
            if let Some(p) = json {
                write_json(&p, &run.result)?;
            }
            if let Some(dir) = plot {
                wafer_plots(&run, &dir)?;
            }
        }
        Command::Sixaxis {
            knots,
            mu,
            init,
            no_refine,
            json,
            plot,
        } => {
            let r = run_sixaxis(knots, mu, &init, !no_refine)?;
            println!("{}", six_summary(&r));
            if let Some(p) = json {
                write_json(&p, &r)?;
            }
            if let Some(dir) = plot {
                let s = SixAxisSettings {
                    mu,
                    init: init_by_name(&init)?,
                    ..Default::default()
                };
                let run = solve_sixaxis(&s, knots, !no_refine)?;
                for f in sixaxis_plots(&s, &run.sol, &dir, "sixaxis")? {
                    println!("wrote {}", dir.join(f).display());
                }
            }
        }
        Command::Shapers { json } => {
            let r = run_shapers()?;
            println!(
                "SI: A {:?} t {:?} max residual {:.5}; thesis SI: max residual {:.5}; ZVD delay {:.4} s, T {:.4} s, alpha {:.4}, alpha' {:.4}",
                r.si.amplitudes, r.si.times, r.si.max_residual_in_band, r.thesis_si.max_residual_in_band,
                r.ztd.delay_s, r.ztd.motion_length_s, r.ztd.alpha, r.ztd.alpha_prime
            );
            if let Some(p) = json {
                write_json(&p, &r)?;
            }
        }
        Command::Table53 {
            json,
            mu0_rounds,
            mu0_round_iter,
            knots,
            mus,
        } => run_table53(
            json.as_deref(),
            &CellBudget {
                mu0_rounds,
                mu0_round_iter,
            },
            if knots.is_empty() {
                &TABLE53_KNOTS
            } else {
                &knots
            },
            if mus.is_empty() { &TABLE53_MU } else { &mus },
        )?,
        Command::Poses { json, plot } => run_poses(json.as_deref(), plot.as_deref())?,
        Command::Itee {
            knots,
            nlp_tol,
            robust_knots,
            json,
            plot,
        } => {
            let run = run_itee_with(knots, robust_knots, &itee_options_tol(nlp_tol))?;
            let r = &run.report;
            println!(
                "ITEE N+1 = {knots}: {} J {:.4e}, {} iterations, solve {:.3} s, total {:.3} s, dense violation {:.2e}",
                r.status, r.objective, r.iterations, r.solve_time_s, r.total_time_s, r.max_violation_dense
            );
            let b = &r.robust;
            println!(
                "robust ITEE N+1 = {} (payloads {:?} x 2.55 Hz): {} J {:.4e}, {} iterations, solve {:.3} s, total {:.3} s, dense violation {:.2e}",
                r.robust_knots, r.robust_models, b.status, b.objective, b.iterations, b.solve_time_s, b.total_time_s, b.max_violation_dense
            );
            print!("{}", itee_methods_text(r));
            if let Some(p) = json {
                write_json(&p, r)?;
            }
            if let Some(dir) = plot {
                for f in itee_plots(&run, &dir)? {
                    println!("wrote {}", dir.join(f).display());
                }
            }
        }
        Command::Control { json, plot } => {
            let run = crate::control_cli::run_control()?;
            print!("{}", crate::control_cli::control_text(&run.report));
            if let Some(p) = json {
                write_json(&p, &run.report)?;
            }
            if let Some(dir) = plot {
                for f in crate::control_cli::control_plots(&run, &dir)? {
                    println!("wrote {}", dir.join(f).display());
                }
            }
        }
        Command::Robot { file, tip, json } => {
            let s = inspect_robot(&file, tip.as_deref())?;
            print!("{}", robot_text(&s));
            for w in &s.warnings {
                eprintln!("warning: {w}");
            }
            if let Some(p) = json {
                write_json(&p, &s)?;
            }
        }
        Command::All { out } => crate::report::write_report(&out)?,
    }
    Ok(())
}
