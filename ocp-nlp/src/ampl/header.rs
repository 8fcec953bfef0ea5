//! The ten header lines of an `.nl` file (always text, also in binary files).

use super::error::NlError;
use super::lexer::{Ctx, Encoding, Lexer};

/// The counts of the `.nl` header (Gay 2005, section 3), by the names of the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NlHeader {
    /// Text or binary body.
    pub encoding: Option<Encoding>,
    /// The AMPL options of line 1 (echoed into the `.sol` file).
    pub options: Vec<i64>,
    /// `vbtol`, present when `options[1] == 3`.
    pub vbtol: Option<f64>,
    /// Variables.
    pub n_vars: usize,
    /// Algebraic constraints.
    pub n_cons: usize,
    /// Objectives.
    pub n_objs: usize,
    /// Range constraints (`l <= body <= u`, `l < u`).
    pub n_ranges: usize,
    /// Equality constraints.
    pub n_eqns: usize,
    /// Logical constraints.
    pub n_lcons: usize,
    /// Nonlinear constraints.
    pub nlc: usize,
    /// Nonlinear objectives.
    pub nlo: usize,
    /// Complementarity conditions.
    pub n_cc: usize,
    /// Nonlinear complementarity conditions.
    pub nlcc: usize,
    /// Network constraints: nonlinear, linear.
    pub nlnc: usize,
    /// Linear network constraints.
    pub lnc: usize,
    /// Variables appearing nonlinearly in constraints.
    pub nlvc: usize,
    /// Variables appearing nonlinearly in objectives.
    pub nlvo: usize,
    /// Variables appearing nonlinearly in both.
    pub nlvb: usize,
    /// Linear network variables.
    pub nwv: usize,
    /// Imported functions.
    pub nfunc: usize,
    /// Floating-point arithmetic of a binary file (1 little-endian IEEE, 2 big-endian IEEE).
    pub arith: i64,
    /// Flags (bit 0: the caller wants suffixes in the `.sol` file).
    pub flags: i64,
    /// Binary variables (linear).
    pub nbv: usize,
    /// Other integer variables (linear).
    pub niv: usize,
    /// Integer variables nonlinear in both constraints and objectives.
    pub nlvbi: usize,
    /// Integer variables nonlinear in constraints only.
    pub nlvci: usize,
    /// Integer variables nonlinear in objectives only.
    pub nlvoi: usize,
    /// Jacobian nonzeros.
    pub nzc: usize,
    /// Objective gradient nonzeros.
    pub nzo: usize,
    /// Longest constraint or objective name.
    pub max_row_name: usize,
    /// Longest variable name.
    pub max_col_name: usize,
    /// Common expressions (defined variables) used in both constraints and objectives.
    pub comb: usize,
    /// ... in constraints only.
    pub comc: usize,
    /// ... in objectives only.
    pub como: usize,
    /// ... in a single constraint only.
    pub comc1: usize,
    /// ... in a single objective only.
    pub como1: usize,
}

impl NlHeader {
    /// All defined variables (`V` segments).
    pub fn n_defined(&self) -> usize {
        self.comb + self.comc + self.como + self.comc1 + self.como1
    }

    /// All integer and binary variables.
    pub fn n_discrete(&self) -> usize {
        self.nbv + self.niv + self.nlvbi + self.nlvci + self.nlvoi
    }
}

/// Sanity bound on counts, so that a corrupted header cannot ask for absurd allocations.
const MAX_COUNT: i64 = 1 << 28;

fn get(v: &[i64], i: usize) -> i64 {
    v.get(i).copied().unwrap_or(0)
}

fn counts(lx: &Lexer, line: &'static str, v: &[i64], min: usize) -> Result<Vec<usize>, NlError> {
    if v.len() < min {
        return Err(lx.err(format!(
            "{line}: expected at least {min} integers, found {}",
            v.len()
        )));
    }
    v.iter()
        .map(|&k| {
            if (0..MAX_COUNT).contains(&k) {
                Ok(k as usize)
            } else {
                Err(lx.err(format!("{line}: count {k} out of range")))
            }
        })
        .collect()
}

/// Reads the header; leaves the lexer at the start of the body, in the body's encoding.
pub(crate) fn read_header(lx: &mut Lexer) -> Result<NlHeader, NlError> {
    let mut h = NlHeader::default();
    lx.ctx = Ctx::at("header line", 1);
    let binary = match lx.read_char()? {
        b'g' => false,
        b'b' => true,
        c => {
            return Err(lx.err(format!(
                "expected `g` (text) or `b` (binary), found byte 0x{c:02x}: not an .nl file"
            )))
        }
    };
    let n_opts = lx.read_uint()?;
    if n_opts > 9 {
        return Err(lx.err(format!("{n_opts} options, at most 9 allowed")));
    }
    for _ in 0..n_opts {
        h.options.push(lx.read_int()?);
    }
    if h.options.get(1) == Some(&3) {
        h.vbtol = Some(lx.header_double()?);
    }
    lx.end_line();

    lx.ctx = Ctx::at("header line", 2);
    let v = lx.header_ints()?;
    let c = counts(
        lx,
        "variables, constraints, objectives, ranges, equalities",
        &v,
        3,
    )?;
    (h.n_vars, h.n_cons, h.n_objs) = (c[0], c[1], c[2]);
    h.n_ranges = get(&v, 3).max(0) as usize;
    h.n_eqns = get(&v, 4).max(0) as usize;
    h.n_lcons = get(&v, 5).max(0) as usize;

    lx.ctx = Ctx::at("header line", 3);
    let v = lx.header_ints()?;
    let c = counts(lx, "nonlinear constraints, objectives", &v, 2)?;
    (h.nlc, h.nlo) = (c[0], c[1]);
    h.n_cc = c.get(2).copied().unwrap_or(0);
    h.nlcc = c.get(3).copied().unwrap_or(0);

    lx.ctx = Ctx::at("header line", 4);
    let v = lx.header_ints()?;
    let c = counts(lx, "network constraints", &v, 2)?;
    (h.nlnc, h.lnc) = (c[0], c[1]);

    lx.ctx = Ctx::at("header line", 5);
    let v = lx.header_ints()?;
    let c = counts(lx, "nonlinear variables", &v, 3)?;
    (h.nlvc, h.nlvo, h.nlvb) = (c[0], c[1], c[2]);

    lx.ctx = Ctx::at("header line", 6);
    let v = lx.header_ints()?;
    let c = counts(lx, "network variables, functions, arith, flags", &v, 2)?;
    (h.nwv, h.nfunc) = (c[0], c[1]);
    h.arith = get(&v, 2);
    h.flags = get(&v, 3);

    lx.ctx = Ctx::at("header line", 7);
    let v = lx.header_ints()?;
    let c = counts(lx, "discrete variables", &v, 5)?;
    (h.nbv, h.niv, h.nlvbi, h.nlvci, h.nlvoi) = (c[0], c[1], c[2], c[3], c[4]);

    lx.ctx = Ctx::at("header line", 8);
    let v = lx.header_ints()?;
    let c = counts(lx, "nonzeros in Jacobian, gradients", &v, 2)?;
    (h.nzc, h.nzo) = (c[0], c[1]);

    lx.ctx = Ctx::at("header line", 9);
    let v = lx.header_ints()?;
    let c = counts(lx, "name lengths", &v, 2)?;
    (h.max_row_name, h.max_col_name) = (c[0], c[1]);

    lx.ctx = Ctx::at("header line", 10);
    let v = lx.header_ints()?;
    let c = counts(lx, "common expressions", &v, 5)?;
    (h.comb, h.comc, h.como, h.comc1, h.como1) = (c[0], c[1], c[2], c[3], c[4]);

    let encoding = if binary {
        match h.arith {
            1 => Encoding::Binary { big_endian: false },
            2 => Encoding::Binary { big_endian: true },
            a => {
                return Err(lx.unsupported(
                    lx.token_offset(),
                    format!(
                        "binary file with floating-point arithmetic kind {a} (only IEEE: \
                         1 little-endian, 2 big-endian)"
                    ),
                ))
            }
        }
    } else {
        Encoding::Text
    };
    h.encoding = Some(encoding);
    lx.encoding = encoding;
    Ok(h)
}
