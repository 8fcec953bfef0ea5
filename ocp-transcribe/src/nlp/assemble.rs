//! The sparse patterns of the NLP Jacobian and Hessian and the maps that scatter each knot
//! function instance's small sparse derivatives into them, by the chain rule through its
//! affine inputs (`J_f M`, `M' H_f M`).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use super::knots::KnotFn;
use super::layout::Affine;

/// A fast hasher for the integer keys of the pattern maps (the default SipHash dominated
/// the build of NLPs with many check points, whose interpolation rows give dense blocks).
#[derive(Default)]
struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// Map from a `(row, col)` pattern entry to its index.
type PairMap = HashMap<(usize, usize), usize, BuildHasherDefault<PairHasher>>;

/// Per output of an instance, where it goes and with which coefficient.
pub(super) type Targets = Vec<Vec<(Target, f64)>>;

/// Where an output of an instance goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Target {
    Row(usize),
    Objective,
}

/// Where a knot function is evaluated (its affine inputs) and where its outputs go.
pub(super) struct Site {
    pub func: usize,
    pub inputs: Vec<Affine>,
    pub outputs: Targets,
}

impl Site {
    pub fn new(func: usize, inputs: Vec<Affine>, outputs: Targets) -> Site {
        Site {
            func,
            inputs,
            outputs,
        }
    }
}

/// An entry `h` of a knot function's Hessian at inputs `(k1, k2)` in one instance: it adds
/// `a_ta b_tb h` at NLP Hessian index `idx` for each `(ta, tb, idx)` of its scatter, with `a`,
/// `b` the terms of inputs `k1`, `k2`. A scatter (the pairs of terms that land in the lower
/// triangle, with their indices) serves every instance whose two inputs have the same
/// columns: all check points on a pseudospectral grid share them, whose interpolation rows
/// span every knot (a map per instance would stream `(N + 1)^2` entries per Hessian entry).
pub(super) struct HessEntry {
    pub e: usize,
    pub k1: usize,
    pub k2: usize,
    pub scatter: std::ops::Range<usize>,
}

/// One evaluation site of a knot function.
pub(super) struct Instance {
    pub func: usize,
    pub inputs: Vec<Affine>,
    pub outputs: Targets,
    /// (small Jacobian entry, NLP Jacobian index, coefficient)
    pub jac_map: Vec<(usize, usize, f64)>,
    /// (small Jacobian entry, gradient column, coefficient)
    pub grad_map: Vec<(usize, usize, f64)>,
    /// The small Hessian entries and their scatters.
    pub hess_map: Vec<HessEntry>,
    /// Offsets of this instance's values in the caches.
    pub val_at: usize,
    pub jac_at: usize,
}
/// The assembled patterns: the instances with their scatter maps, the Jacobian index of each
/// linear entry, the Jacobian and Hessian (lower triangle) patterns and the Hessian scatters.
pub(super) struct Patterns {
    pub instances: Vec<Instance>,
    pub linear_jac: Vec<usize>,
    pub jac_pattern: Vec<(usize, usize)>,
    pub hess_pattern: Vec<(usize, usize)>,
    /// The scatters of [`HessEntry`], one after the other: `(ta, tb, NLP Hessian index)`.
    pub hess_scatter: Vec<(usize, usize, usize)>,
    /// Sizes of the value and Jacobian caches.
    pub n_vals: usize,
    pub n_jac: usize,
}

/// The patterns of the linear entries `linear` and of the knot functions `funcs` at `sites`.
pub(super) fn patterns(
    funcs: &[KnotFn],
    linear: &[(usize, usize, f64)],
    sites: Vec<Site>,
) -> Patterns {
    let mut jac_index = PairMap::default();
    let mut jac_pattern = Vec::new();
    let mut jac_idx = |r: usize, c: usize, pat: &mut Vec<(usize, usize)>| -> usize {
        *jac_index.entry((r, c)).or_insert_with(|| {
            pat.push((r, c));
            pat.len() - 1
        })
    };
    let linear_jac: Vec<usize> = linear
        .iter()
        .map(|&(r, c, _)| jac_idx(r, c, &mut jac_pattern))
        .collect();
    let mut hess_index = PairMap::default();
    let mut hess_pattern = Vec::new();
    let mut hess_scatter = Vec::new();
    // Scatters by (columns of the first input, of the second, same input), the column
    // lists numbered.
    let mut col_lists: HashMap<Vec<usize>, usize, BuildHasherDefault<PairHasher>> =
        HashMap::default();
    let mut scatter_of: HashMap<_, _, BuildHasherDefault<PairHasher>> = HashMap::default();
    let mut cols = Vec::new();
    let mut built = Vec::with_capacity(sites.len());
    let (mut val_at, mut jac_at) = (0, 0);
    for Site {
        func,
        inputs,
        outputs,
    } in sites
    {
        let kf = &funcs[func];
        let mut jac_map = Vec::new();
        let mut grad_map = Vec::new();
        for (e, (&r, &k)) in kf
            .jac
            .pattern
            .rows
            .iter()
            .zip(&kf.jac.pattern.cols)
            .enumerate()
        {
            for &(target, co) in &outputs[r] {
                for &(col, ci) in &inputs[k].terms {
                    match target {
                        Target::Row(row) => {
                            jac_map.push((e, jac_idx(row, col, &mut jac_pattern), co * ci))
                        }
                        Target::Objective => grad_map.push((e, col, co * ci)),
                    }
                }
            }
        }
        let mut hess_map = Vec::new();
        let used: Vec<bool> = outputs.iter().map(|o| !o.is_empty()).collect();
        // Inputs that some used output depends on: Hessian entries outside them are zero
        // for this instance (e.g. a check point that imposes one path constraint of many).
        let mut deps = vec![false; kf.n_in];
        for (&r, &k) in kf.jac.pattern.rows.iter().zip(&kf.jac.pattern.cols) {
            deps[k] |= used[r];
        }
        if used.iter().any(|&u| u) {
            let mut hidx = |p: usize, q: usize| -> usize {
                *hess_index.entry((p, q)).or_insert_with(|| {
                    hess_pattern.push((p, q));
                    hess_pattern.len() - 1
                })
            };
            // An input's columns: its one column, or the number of its list of several
            // (interpolation rows, the inputs worth sharing a scatter).
            let list: Vec<(bool, usize)> = inputs
                .iter()
                .map(|a| match a.terms.as_slice() {
                    [] => (false, usize::MAX),
                    [(c, _)] => (false, *c),
                    terms => {
                        cols.clear();
                        cols.extend(terms.iter().map(|t| t.0));
                        let id = match col_lists.get(cols.as_slice()) {
                            Some(&i) => i,
                            None => {
                                let i = col_lists.len();
                                col_lists.insert(cols.clone(), i);
                                i
                            }
                        };
                        (true, id)
                    }
                })
                .collect();
            for (e, (&k1, &k2)) in kf
                .hess
                .pattern
                .rows
                .iter()
                .zip(&kf.hess.pattern.cols)
                .enumerate()
            {
                if !(deps[k1] && deps[k2]) {
                    continue;
                }
                let mut push_scatter = |out: &mut Vec<(usize, usize, usize)>| {
                    let from = out.len();
                    for (ta, &(ca, _)) in inputs[k1].terms.iter().enumerate() {
                        for (tb, &(cb, _)) in inputs[k2].terms.iter().enumerate() {
                            if ca >= cb {
                                out.push((ta, tb, hidx(ca, cb)));
                            }
                            if k1 != k2 && cb >= ca {
                                out.push((ta, tb, hidx(cb, ca)));
                            }
                        }
                    }
                    from..out.len()
                };
                let (c1, c2) = (list[k1], list[k2]);
                let scatter = if c1.0 || c2.0 {
                    scatter_of
                        .entry((c1, c2, k1 == k2))
                        .or_insert_with(|| push_scatter(&mut hess_scatter))
                        .clone()
                } else {
                    push_scatter(&mut hess_scatter)
                };
                hess_map.push(HessEntry { e, k1, k2, scatter });
            }
        }
        let inst = Instance {
            func,
            inputs,
            outputs,
            jac_map,
            grad_map,
            hess_map,
            val_at,
            jac_at,
        };
        val_at += kf.n_out;
        jac_at += kf.jac.pattern.rows.len();
        built.push(inst);
    }
    Patterns {
        instances: built,
        linear_jac,
        jac_pattern,
        hess_pattern,
        hess_scatter,
        n_vals: val_at,
        n_jac: jac_at,
    }
}
