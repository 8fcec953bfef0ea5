//! The body of an `.nl` file: segments and expression trees, built into ocp-ad expressions.

use ocp_ad::Expr;

use super::error::NlError;
use super::header::{read_header, NlHeader};
use super::lexer::{Ctx, Lexer};
use super::model::{NlModel, NlObjective, ObjectiveSense};
use crate::memory::{default_max_memory, try_filled, try_with_capacity};

/// Choices of the reader.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    /// Read integer and binary variables as continuous ones (their bounds are kept) instead of
    /// refusing the file.
    pub relax_integrality: bool,
    /// Refuse a file whose model is estimated ([`estimate_read_bytes`]) to need more bytes
    /// than this, before allocating it. Default: [`default_max_memory`].
    pub max_memory: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            relax_integrality: false,
            max_memory: default_max_memory(),
        }
    }
}

/// Bytes per variable of the model: its symbol in the expression graph, its name, bounds,
/// start, and its column count.
const BYTES_PER_VARIABLE: u128 = 160;
/// Bytes per constraint or objective: bounds, dual start, its expression slots and the
/// vector of its linear part.
const BYTES_PER_ROW: u128 = 160;
/// Bytes per linear nonzero (`J` and `G` entries, each `(index, coefficient)` and the
/// expression node it becomes).
const BYTES_PER_LINEAR: u128 = 96;
/// Bytes of expression graph per byte of the file: a node is at least two bytes of text
/// (an opcode and a line end) and costs a few dozen bytes in the graph.
const BYTES_PER_FILE_BYTE: u128 = 32;

/// The peak memory [`read_nl`] is estimated to need for a file of `len` bytes with header
/// `h`, in bytes: the model's per-variable, per-row and per-nonzero buffers and its
/// expression graph. Measured peaks of real files are below it (see the reader's tests).
pub fn estimate_read_bytes(h: &NlHeader, len: usize) -> u128 {
    let rows = (h.n_cons as u128).saturating_add(h.n_objs as u128);
    let nonzeros = (h.nzc as u128).saturating_add(h.nzo as u128);
    (h.n_vars as u128)
        .saturating_add(h.n_defined() as u128)
        .saturating_mul(BYTES_PER_VARIABLE)
        .saturating_add(rows.saturating_mul(BYTES_PER_ROW))
        .saturating_add(nonzeros.saturating_mul(BYTES_PER_LINEAR))
        .saturating_add((len as u128).saturating_mul(BYTES_PER_FILE_BYTE))
}

type Res<T> = Result<T, NlError>;

/// Deepest expression nesting accepted (the parser recurses; this bounds its stack use).
const MAX_DEPTH: usize = 2000;

/// A logical condition (of an `if-then-else`), compiled into nested `select`s.
enum Cond {
    Const(bool),
    /// `a > b` is `Gt(a - b)`; the other relations are rewritten onto this and `Not`.
    Positive(Expr),
    Not(Box<Cond>),
    And(Box<Cond>, Box<Cond>),
    Or(Box<Cond>, Box<Cond>),
}

impl Cond {
    /// `if self then t else e`.
    fn branch(&self, t: &Expr, e: &Expr) -> Expr {
        match self {
            Cond::Const(true) => t.clone(),
            Cond::Const(false) => e.clone(),
            Cond::Positive(d) => Expr::select(d, t, e),
            Cond::Not(c) => c.branch(e, t),
            Cond::And(a, b) => a.branch(&b.branch(t, e), e),
            Cond::Or(a, b) => a.branch(t, &b.branch(t, e)),
        }
    }
}

struct Parser<'a> {
    lx: Lexer<'a>,
    h: NlHeader,
    x: Vec<Expr>,
    /// Defined variables (`V` segments), by index minus `n_vars`.
    defined: Vec<Option<Expr>>,
    depth: usize,
}

/// The name of an opcode AMPL defines but this reader refuses, and why.
fn unsupported_opcode(op: usize) -> Option<&'static str> {
    Some(match op {
        4 => "mod (opcode 4): not differentiable",
        13 => "floor (opcode 13): not differentiable",
        14 => "ceil (opcode 14): not differentiable",
        55 => "integer division (opcode 55): not differentiable",
        56 => "precision (opcode 56): not differentiable",
        57 => "round (opcode 57): not differentiable",
        58 => "trunc (opcode 58): not differentiable",
        59 => "count (opcode 59): a logical operator",
        60 | 61 => "numberof (opcodes 60, 61): a logical operator",
        62 | 63 | 66..=69 => "atleast/atmost/exactly (opcodes 62-69): logical operators",
        64 => "piecewise-linear term (opcode 64)",
        65 => "symbolic if (opcode 65): string-valued expressions",
        72 | 73 => "implication / iff (opcodes 72, 73): logical operators",
        74 | 75 => "alldiff / somesame (opcodes 74, 75): logical operators",
        79 => "function call (opcode 79): imported functions",
        80..=82 => "internal ASL opcode (80-82)",
        _ => return None,
    })
}

impl<'a> Parser<'a> {
    fn num_constant(&mut self, key: u8) -> Res<f64> {
        match key {
            b'n' => self.lx.read_double(),
            b's' => self.lx.read_short(),
            // `l` constants are 4-byte integers in binary files, as ASL writes them.
            b'l' => Ok(self.lx.read_int()? as f64),
            _ => Err(self.lx.err("expected a constant")),
        }
    }

    /// A reference `v i` to a variable or a defined variable.
    fn reference(&mut self) -> Res<Expr> {
        let n = self.h.n_vars;
        let i = self.lx.read_index(n + self.defined.len(), "variable")?;
        self.lx.end_line();
        if i < n {
            return Ok(self.x[i].clone());
        }
        match &self.defined[i - n] {
            Some(e) => Ok(e.clone()),
            None => Err(self
                .lx
                .err(format!("defined variable {i} used before its V segment"))),
        }
    }

    fn expr(&mut self) -> Res<Expr> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self
                .lx
                .err(format!("expression nested deeper than {MAX_DEPTH} levels")));
        }
        let key = self.lx.read_char()?;
        let r = self.expr_after(key);
        self.depth -= 1;
        r
    }

    fn expr_after(&mut self, key: u8) -> Res<Expr> {
        match key {
            b'n' | b's' | b'l' => {
                let c = self.num_constant(key)?;
                self.lx.end_line();
                Ok(Expr::constant(c))
            }
            b'v' => self.reference(),
            b'o' => {
                let at = self.lx.token_offset();
                let op = self.lx.read_uint()?;
                self.lx.end_line();
                self.operation(op, at)
            }
            b'f' => Err(self.lx.unsupported(
                self.lx.token_offset(),
                "imported function call (`f`): external functions are not supported",
            )),
            b'h' => Err(self.lx.unsupported(
                self.lx.token_offset(),
                "string literal (`h`): string-valued expressions are not supported",
            )),
            c => Err(self.lx.err(format!(
                "expected an expression (`o`, `n`, `v`, ...), found {}",
                show(c)
            ))),
        }
    }

    /// The argument count of an n-ary operator.
    fn count(&mut self, min: usize) -> Res<usize> {
        let k = self.lx.read_uint()?;
        self.lx.end_line();
        if k < min {
            return Err(self.lx.err(format!("{k} arguments, at least {min} needed")));
        }
        Ok(k)
    }

    fn operation(&mut self, op: usize, at: usize) -> Res<Expr> {
        let e = match op {
            0 => self.expr()? + self.expr()?,
            1 => self.expr()? - self.expr()?,
            2 => self.expr()? * self.expr()?,
            3 => self.expr()? / self.expr()?,
            5 => {
                let a = self.expr()?;
                let b = self.expr()?;
                power(&a, &b)
            }
            // less(a, b) = max(a - b, 0)
            6 => (self.expr()? - self.expr()?).max(&Expr::constant(0.0)),
            11 | 12 => {
                let k = self.count(1)?;
                let mut acc = self.expr()?;
                for _ in 1..k {
                    let b = self.expr()?;
                    acc = if op == 11 { acc.min(&b) } else { acc.max(&b) };
                }
                acc
            }
            15 => self.expr()?.abs(),
            16 => -self.expr()?,
            35 => {
                let c = self.cond()?;
                let t = self.expr()?;
                let e = self.expr()?;
                c.branch(&t, &e)
            }
            37 => self.expr()?.tanh(),
            38 => self.expr()?.tan(),
            39 => self.expr()?.sqrt(),
            40 => self.expr()?.sinh(),
            41 => self.expr()?.sin(),
            42 => self.expr()?.ln() / std::f64::consts::LN_10,
            43 => self.expr()?.ln(),
            44 => self.expr()?.exp(),
            45 => self.expr()?.cosh(),
            46 => self.expr()?.cos(),
            // atanh x = ln((1 + x) / (1 - x)) / 2
            47 => {
                let a = self.expr()?;
                ((1.0 + &a) / (1.0 - &a)).ln() * 0.5
            }
            48 => {
                let y = self.expr()?;
                let x = self.expr()?;
                y.atan2(&x)
            }
            49 => self.expr()?.atan(),
            // asinh x = ln(x + sqrt(x^2 + 1))
            50 => {
                let a = self.expr()?;
                (&a + (a.square() + 1.0).sqrt()).ln()
            }
            51 => self.expr()?.asin(),
            // acosh x = ln(x + sqrt(x^2 - 1))
            52 => {
                let a = self.expr()?;
                (&a + (a.square() - 1.0).sqrt()).ln()
            }
            53 => self.expr()?.acos(),
            54 => {
                let k = self.count(1)?;
                let mut terms = Vec::with_capacity(k.min(1024));
                for _ in 0..k {
                    terms.push(self.expr()?);
                }
                balanced_sum(terms)
            }
            76 => {
                let a = self.expr()?;
                let b = self.expr()?;
                if b.as_constant().is_none() {
                    return Err(self.lx.err("opcode 76 (x^c) with a non-constant exponent"));
                }
                power(&a, &b)
            }
            77 => self.expr()?.square(),
            78 => {
                let a = self.expr()?;
                let b = self.expr()?;
                power(&a, &b)
            }
            20..=34 | 70 | 71 => {
                return Err(self.lx.unsupported(
                    at,
                    format!(
                        "logical operator (opcode {op}) in a numeric expression: logical \
                         operators are supported only as conditions of if-then-else"
                    ),
                ))
            }
            _ => {
                return Err(match unsupported_opcode(op) {
                    Some(what) => self.lx.unsupported(at, format!("operator {what}")),
                    None => NlError::Syntax {
                        offset: at,
                        construct: "expression".into(),
                        message: format!("unknown opcode {op}"),
                    },
                })
            }
        };
        Ok(e)
    }

    /// A logical expression (the condition of `o35`).
    fn cond(&mut self) -> Res<Cond> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self
                .lx
                .err(format!("expression nested deeper than {MAX_DEPTH} levels")));
        }
        let r = self.cond_inner();
        self.depth -= 1;
        r
    }

    fn cond_inner(&mut self) -> Res<Cond> {
        let key = self.lx.read_char()?;
        if matches!(key, b'n' | b's' | b'l') {
            let c = self.num_constant(key)?;
            self.lx.end_line();
            return Ok(Cond::Const(c != 0.0));
        }
        if key != b'o' {
            return Err(self.lx.err(format!(
                "expected a logical expression, found {}",
                show(key)
            )));
        }
        let at = self.lx.token_offset();
        let op = self.lx.read_uint()?;
        self.lx.end_line();
        let not = |c: Cond| Cond::Not(Box::new(c));
        Ok(match op {
            20 | 21 => {
                let a = Box::new(self.cond()?);
                let b = Box::new(self.cond()?);
                if op == 20 {
                    Cond::Or(a, b)
                } else {
                    Cond::And(a, b)
                }
            }
            70 | 71 => {
                let k = self.count(1)?;
                let mut acc = self.cond()?;
                for _ in 1..k {
                    let b = Box::new(self.cond()?);
                    acc = if op == 70 {
                        Cond::And(Box::new(acc), b)
                    } else {
                        Cond::Or(Box::new(acc), b)
                    };
                }
                acc
            }
            34 => not(self.cond()?),
            22..=24 | 28..=30 => {
                let a = self.expr()?;
                let b = self.expr()?;
                let gt = Cond::Positive(&a - &b); // a > b
                let lt = Cond::Positive(&b - &a); // a < b
                match op {
                    22 => lt,
                    23 => not(gt),
                    24 => Cond::And(Box::new(not(lt)), Box::new(not(gt))),
                    28 => not(lt),
                    29 => gt,
                    _ => Cond::Or(Box::new(lt), Box::new(gt)),
                }
            }
            _ => {
                return Err(match unsupported_opcode(op) {
                    Some(what) => self.lx.unsupported(at, format!("operator {what}")),
                    None => NlError::Syntax {
                        offset: at,
                        construct: "logical expression".into(),
                        message: format!("unknown or non-logical opcode {op}"),
                    },
                })
            }
        })
    }

    /// `k` linear terms `j coef`, as (variable, coefficient).
    fn linear_terms(&mut self, k: usize) -> Res<Vec<(usize, f64)>> {
        let mut terms = Vec::with_capacity(k.min(self.h.n_vars));
        for _ in 0..k {
            let j = self.lx.read_index(self.h.n_vars, "variable")?;
            let c = self.lx.read_double()?;
            self.lx.end_line();
            terms.push((j, c));
        }
        Ok(terms)
    }

    /// A `b` or `r` segment: `count` bound lines.
    fn bounds(&mut self, count: usize, lo: &mut [f64], hi: &mut [f64]) -> Res<()> {
        self.lx.end_line();
        let inf = f64::INFINITY;
        for i in 0..count {
            let t = self.lx.read_char()?;
            let (l, u) = match t {
                b'0' => (self.lx.read_double()?, self.lx.read_double()?),
                b'1' => (-inf, self.lx.read_double()?),
                b'2' => (self.lx.read_double()?, inf),
                b'3' => (-inf, inf),
                b'4' => {
                    let c = self.lx.read_double()?;
                    (c, c)
                }
                b'5' => {
                    return Err(self.lx.unsupported(
                        self.lx.token_offset(),
                        format!("complementarity condition on row {i}"),
                    ))
                }
                c => {
                    return Err(self.lx.err(format!(
                        "row {i}: expected a bound type 0-4, found {}",
                        show(c)
                    )))
                }
            };
            if l.is_nan() || u.is_nan() {
                return Err(self.lx.err(format!("row {i}: NaN bound")));
            }
            self.lx.end_line();
            lo[i] = l;
            hi[i] = u;
        }
        Ok(())
    }

    /// An `x` or `d` segment: initial values.
    fn initial_values(&mut self, n: usize, what: &str, into: &mut [f64]) -> Res<()> {
        let k = self.lx.read_uint()?;
        if k > n {
            return Err(self.lx.err(format!("{k} initial values for {n} {what}s")));
        }
        self.lx.end_line();
        for _ in 0..k {
            let i = self.lx.read_index(n, what)?;
            into[i] = self.lx.read_double()?;
            self.lx.end_line();
        }
        Ok(())
    }
}

fn show(c: u8) -> String {
    if c.is_ascii_graphic() {
        format!("`{}`", c as char)
    } else {
        format!("byte 0x{c:02x}")
    }
}

/// `a ^ b`, as `powi`/`powf` for a constant exponent (so that negative bases work with
/// integer exponents) and the general power otherwise.
fn power(a: &Expr, b: &Expr) -> Expr {
    match b.as_constant() {
        Some(p) if p == p.trunc() && p.abs() <= f64::from(i32::MAX) => a.powi(p as i32),
        Some(p) => a.powf(p),
        None => a.pow(b),
    }
}

/// Reads an `.nl` file (text or binary) from its bytes: the header, then the segments in
/// any order, then the cross-checks of the segments against the header.
pub fn read_nl(data: &[u8], opts: &ReadOptions) -> Result<NlModel, NlError> {
    let mut lx = Lexer::new(data);
    let h = read_header(&mut lx)?;
    check_supported(&lx, &h, opts)?;
    if !lx.is_binary() {
        check_complete_text(data)?;
    }
    check_counts(&h, data.len(), lx.is_binary())?;
    check_memory(&h, data.len(), opts)?;
    let mut x = try_with_capacity(h.n_vars, "the variables")?;
    x.extend((0..h.n_vars).map(|i| Expr::symbol(&format!("x{i}"))));
    let defined = try_filled(h.n_defined(), None, "the defined variables")?;
    let mut seg = Segments::new(&h)?;
    let mut p = Parser {
        lx,
        defined,
        h,
        x,
        depth: 0,
    };
    while !p.lx.at_end() {
        p.segment(&mut seg)?;
    }
    seg.into_model(p, data.len())
}

/// A text file ends with a newline (AMPL and Pyomo write one): otherwise its last record may
/// have been cut, and a number cut inside its digits would read as another number.
fn check_complete_text(data: &[u8]) -> Result<(), NlError> {
    if data.ends_with(b"\n") {
        return Ok(());
    }
    let offset = data.iter().rposition(|&c| c == b'\n').map_or(0, |i| i + 1);
    let line = data.iter().filter(|&&c| c == b'\n').count() + 1;
    Err(NlError::Truncated { line, offset })
}

/// Refuses what this reader does not solve (complementarity, logical constraints, imported
/// functions, and integers unless relaxed).
fn check_supported(lx: &Lexer<'_>, h: &NlHeader, opts: &ReadOptions) -> Result<(), NlError> {
    if h.n_cc > 0 {
        return Err(lx.unsupported(
            0,
            format!("{} complementarity conditions (header line 3)", h.n_cc),
        ));
    }
    if h.n_lcons > 0 {
        return Err(lx.unsupported(
            0,
            format!("{} logical constraints (header line 2)", h.n_lcons),
        ));
    }
    if h.nfunc > 0 {
        return Err(lx.unsupported(0, format!("{} imported functions (header line 6)", h.nfunc)));
    }
    if h.n_discrete() > 0 && !opts.relax_integrality {
        return Err(lx.unsupported(
            0,
            format!(
                "{} integer or binary variables (header line 7): this is a continuous solver; \
                 set relax_integrality=yes to solve the continuous relaxation",
                h.n_discrete()
            ),
        ));
    }
    Ok(())
}

/// The header's counts fit in a file of `len` bytes (they size the allocations): besides
/// the coarse bound on every count, the b and r segments hold one entry per variable and per
/// constraint, each at least 2 bytes in a text file (a bound type and a line end) and 1 byte
/// in a binary one; a header declaring more is refused before anything is allocated.
fn check_counts(h: &NlHeader, len: usize, binary: bool) -> Result<(), NlError> {
    let (n, m) = (h.n_vars, h.n_cons);
    if n > len || m > len || h.n_objs > len || h.n_defined() > len {
        return Err(NlError::Syntax {
            offset: 0,
            construct: "header".into(),
            message: format!(
                "counts ({n} variables, {m} constraints, {} objectives) larger than the file",
                h.n_objs
            ),
        });
    }
    let per_entry = if binary { 1 } else { 2 };
    let need = n.saturating_add(m).saturating_mul(per_entry);
    if need > len {
        return Err(NlError::Syntax {
            offset: 0,
            construct: "header".into(),
            message: format!(
                "{n} variables and {m} constraints need at least {need} bytes of bounds \
                 (b and r segments), the file has {len}: a wrong header or a truncated file"
            ),
        });
    }
    Ok(())
}

/// Refuses a file whose model would need more than `opts.max_memory`.
fn check_memory(h: &NlHeader, len: usize, opts: &ReadOptions) -> Result<(), NlError> {
    let estimate = estimate_read_bytes(h, len);
    if estimate <= u128::from(opts.max_memory) {
        return Ok(());
    }
    Err(NlError::TooLarge {
        n_vars: h.n_vars,
        n_cons: h.n_cons,
        estimate: u64::try_from(estimate).unwrap_or(u64::MAX),
        limit: opts.max_memory,
    })
}

/// What the segments have given so far.
struct Segments {
    model: NlModel,
    con_nl: Vec<Option<Expr>>,
    con_lin: Vec<Vec<(usize, f64)>>,
    obj_nl: Vec<Option<(ObjectiveSense, Expr)>>,
    obj_lin: Vec<Vec<(usize, f64)>>,
    col_counts: Option<Vec<usize>>,
    seen_b: bool,
    seen_r: bool,
}

impl Segments {
    fn new(h: &NlHeader) -> Result<Self, NlError> {
        let (n, m) = (h.n_vars, h.n_cons);
        let inf = f64::INFINITY;
        Ok(Segments {
            model: NlModel {
                x_lower: try_filled(n, -inf, "the variable bounds")?,
                x_upper: try_filled(n, inf, "the variable bounds")?,
                g_lower: try_filled(m, -inf, "the constraint bounds")?,
                g_upper: try_filled(m, inf, "the constraint bounds")?,
                x0: try_filled(n, 0.0, "the starting point")?,
                lambda0: try_filled(m, 0.0, "the dual starting point")?,
                duals_given: false,
                objectives: Vec::new(),
                constraints: Vec::new(),
                defined: Vec::new(),
                x: Vec::new(),
                header: NlHeader::default(),
            },
            con_nl: try_filled(m, None, "the constraints")?,
            con_lin: try_filled(m, Vec::new(), "the constraints' linear parts")?,
            obj_nl: try_filled(h.n_objs, None, "the objectives")?,
            obj_lin: try_filled(h.n_objs, Vec::new(), "the objectives' linear parts")?,
            col_counts: None,
            seen_b: false,
            seen_r: false,
        })
    }

    /// Checks the segments against each other and the header (`end`: the file length, the
    /// offset of these errors) and assembles the model.
    fn into_model(self, p: Parser<'_>, end: usize) -> Result<NlModel, NlError> {
        let (n, m) = (p.h.n_vars, p.h.n_cons);
        let Segments {
            mut model,
            con_nl,
            con_lin,
            obj_nl,
            obj_lin,
            col_counts,
            seen_b,
            seen_r,
        } = self;
        let missing = |what: String| NlError::Syntax {
            offset: end,
            construct: "end of file".into(),
            message: format!("{what} (truncated file?)"),
        };
        if n > 0 && !seen_b {
            return Err(missing("no b segment (variable bounds)".into()));
        }
        if m > 0 && !seen_r {
            return Err(missing("no r segment (constraint bounds)".into()));
        }
        // Cross-check the linear parts against the header counts and the `k` column counts.
        let nz_j: usize = con_lin.iter().map(Vec::len).sum();
        if nz_j != p.h.nzc {
            return Err(missing(format!(
                "J segments hold {nz_j} Jacobian nonzeros, the header says {}",
                p.h.nzc
            )));
        }
        if let Some(counts) = &col_counts {
            let mut per_col = vec![0usize; n];
            for &(j, _) in con_lin.iter().flatten() {
                per_col[j] += 1;
            }
            if let Some(j) = (0..n).find(|&j| per_col[j] != counts[j]) {
                return Err(missing(format!(
                    "column {j} has {} Jacobian nonzeros in J segments, the k segment says {}",
                    per_col[j], counts[j]
                )));
            }
        }
        let nz_g: usize = obj_lin.iter().map(Vec::len).sum();
        if nz_g != p.h.nzo {
            return Err(missing(format!(
                "G segments hold {nz_g} gradient nonzeros, the header says {}",
                p.h.nzo
            )));
        }

        let mut constraints = Vec::with_capacity(m);
        for (i, (nl, lin)) in con_nl.into_iter().zip(con_lin).enumerate() {
            let nl = nl.ok_or_else(|| missing(format!("no C segment for constraint {i}")))?;
            constraints.push(add_linear(nl, &lin, &p.x));
        }
        let mut objectives = Vec::with_capacity(p.h.n_objs);
        for (i, (nl, lin)) in obj_nl.into_iter().zip(obj_lin).enumerate() {
            let (sense, nl) =
                nl.ok_or_else(|| missing(format!("no O segment for objective {i}")))?;
            objectives.push(NlObjective {
                sense,
                expr: add_linear(nl, &lin, &p.x),
            });
        }
        model.constraints = constraints;
        model.objectives = objectives;
        model.defined = p.defined.into_iter().flatten().collect();
        model.x = p.x;
        model.header = p.h;
        Ok(model)
    }
}

impl Parser<'_> {
    /// Reads one segment into `seg`.
    fn segment(&mut self, seg: &mut Segments) -> Result<(), NlError> {
        let p = self;
        let (n, m) = (p.h.n_vars, p.h.n_cons);
        p.lx.ctx = Ctx::new("segment");
        let at = p.lx.pos();
        let key = p.lx.read_char()?;
        match key {
            b'C' => {
                p.lx.ctx = Ctx::new("segment C (constraint)");
                let i = p.lx.read_index(m, "constraint")?;
                p.lx.ctx = Ctx::at("segment C, constraint", i);
                p.lx.end_line();
                if seg.con_nl[i].is_some() {
                    return Err(p.lx.err("second C segment for this constraint"));
                }
                seg.con_nl[i] = Some(p.expr()?);
            }
            b'O' => {
                p.lx.ctx = Ctx::new("segment O (objective)");
                let i = p.lx.read_index(p.h.n_objs, "objective")?;
                p.lx.ctx = Ctx::at("segment O, objective", i);
                let sense = match p.lx.read_uint()? {
                    0 => ObjectiveSense::Minimize,
                    1 => ObjectiveSense::Maximize,
                    s => return Err(p.lx.err(format!("objective sense {s} (0 or 1 expected)"))),
                };
                p.lx.end_line();
                if seg.obj_nl[i].is_some() {
                    return Err(p.lx.err("second O segment for this objective"));
                }
                seg.obj_nl[i] = Some((sense, p.expr()?));
            }
            b'V' => p.defined_variable()?,
            b'J' | b'G' => p.linear_part(key == b'J', seg)?,
            b'b' => {
                p.lx.ctx = Ctx::new("segment b (variable bounds)");
                if seg.seen_b {
                    return Err(p.lx.err("second b segment"));
                }
                seg.seen_b = true;
                p.bounds(n, &mut seg.model.x_lower, &mut seg.model.x_upper)?;
            }
            b'r' => {
                p.lx.ctx = Ctx::new("segment r (constraint bounds)");
                if seg.seen_r {
                    return Err(p.lx.err("second r segment"));
                }
                seg.seen_r = true;
                p.bounds(m, &mut seg.model.g_lower, &mut seg.model.g_upper)?;
            }
            b'k' | b'K' => seg.col_counts = Some(p.column_counts(key == b'k')?),
            b'x' => {
                p.lx.ctx = Ctx::new("segment x (initial primal values)");
                p.initial_values(n, "variable", &mut seg.model.x0)?;
            }
            b'd' => {
                p.lx.ctx = Ctx::new("segment d (initial dual values)");
                p.initial_values(m, "constraint", &mut seg.model.lambda0)?;
                seg.model.duals_given = true;
            }
            b'S' => p.suffix()?,
            b'F' => {
                return Err(p.lx.unsupported(at, "imported function (segment F)"));
            }
            b'L' => {
                return Err(p.lx.unsupported(at, "logical constraint (segment L)"));
            }
            c => {
                return Err(NlError::Syntax {
                    offset: at,
                    construct: "segment".into(),
                    message: format!("unknown segment key {}", show(c)),
                })
            }
        }
        Ok(())
    }

    /// A `V` segment: a defined variable, its linear terms and its expression.
    fn defined_variable(&mut self) -> Result<(), NlError> {
        let p = self;
        let n = p.h.n_vars;
        p.lx.ctx = Ctx::new("segment V (defined variable)");
        let n_def = p.defined.len();
        let i = p.lx.read_index(n + n_def, "defined variable")?;
        p.lx.ctx = Ctx::at("segment V, defined variable", i);
        if i < n {
            return Err(p
                .lx
                .err(format!("index {i} is an ordinary variable (< {n})")));
        }
        let k = p.lx.read_uint()?;
        if k > n {
            return Err(p.lx.err(format!("{k} linear terms for {n} variables")));
        }
        let _position = p.lx.read_uint()?;
        p.lx.end_line();
        let terms = p.linear_terms(k)?;
        let nl = p.expr()?;
        let e = add_linear(nl, &terms, &p.x);
        if p.defined[i - n].is_some() {
            return Err(p.lx.err("defined twice"));
        }
        p.defined[i - n] = Some(e);
        Ok(())
    }

    /// A `J` (`is_j`, constraint) or `G` (objective) segment: the linear part of a row.
    fn linear_part(&mut self, is_j: bool, seg: &mut Segments) -> Result<(), NlError> {
        let p = self;
        let (n, m) = (p.h.n_vars, p.h.n_cons);
        p.lx.ctx = Ctx::new(if is_j {
            "segment J (constraint linear part)"
        } else {
            "segment G (objective linear part)"
        });
        let bound = if is_j { m } else { p.h.n_objs };
        let i =
            p.lx.read_index(bound, if is_j { "constraint" } else { "objective" })?;
        p.lx.ctx = Ctx::at(
            if is_j {
                "segment J, constraint"
            } else {
                "segment G, objective"
            },
            i,
        );
        let k = p.lx.read_uint()?;
        if k == 0 || k > n {
            return Err(p.lx.err(format!("{k} linear terms (1 to {n} allowed)")));
        }
        p.lx.end_line();
        let terms = p.linear_terms(k)?;
        let dst = if is_j {
            &mut seg.con_lin[i]
        } else {
            &mut seg.obj_lin[i]
        };
        if !dst.is_empty() {
            return Err(p.lx.err("second segment for this row"));
        }
        *dst = terms;
        Ok(())
    }

    /// A `k` (cumulative, `cumulative`) or `K` segment: the Jacobian's column counts.
    fn column_counts(&mut self, cumulative: bool) -> Result<Vec<usize>, NlError> {
        let p = self;
        let n = p.h.n_vars;
        p.lx.ctx = Ctx::new("segment k (Jacobian column counts)");
        let k = p.lx.read_uint()?;
        if k + 1 != n.max(1) {
            return Err(p.lx.err(format!("{k} column counts for {n} variables")));
        }
        p.lx.end_line();
        let mut counts = Vec::with_capacity(n);
        let mut prev = 0;
        for _ in 0..k {
            let c = p.lx.read_uint()?;
            p.lx.end_line();
            let per_col = if cumulative {
                if c < prev {
                    return Err(p.lx.err("cumulative column counts decrease"));
                }
                let d = c - prev;
                prev = c;
                d
            } else {
                prev += c;
                c
            };
            counts.push(per_col);
        }
        if prev > p.h.nzc {
            return Err(p.lx.err(format!(
                "{prev} Jacobian nonzeros in the first columns, header says {}",
                p.h.nzc
            )));
        }
        if n > 0 {
            counts.push(p.h.nzc - prev);
        }
        Ok(counts)
    }

    /// An `S` segment: a suffix, read and ignored.
    fn suffix(&mut self) -> Result<(), NlError> {
        let p = self;
        let (n, m) = (p.h.n_vars, p.h.n_cons);
        p.lx.ctx = Ctx::new("segment S (suffix)");
        let kind = p.lx.read_uint()?;
        let items = match kind & 3 {
            0 => n,
            1 => m,
            2 => p.h.n_objs,
            _ => 1,
        };
        let k = p.lx.read_uint()?;
        if k > items {
            return Err(p.lx.err(format!("{k} values for {items} items")));
        }
        let _name = p.lx.read_name()?;
        p.lx.end_line();
        for _ in 0..k {
            p.lx.read_index(items, "item")?;
            if kind & 4 != 0 {
                p.lx.read_double()?;
            } else {
                p.lx.read_int()?;
            }
            p.lx.end_line();
        }
        Ok(())
    }
}

/// `nl + sum_j c_j x_j`, the linear part summed as a balanced tree.
fn add_linear(nl: Expr, lin: &[(usize, f64)], x: &[Expr]) -> Expr {
    let terms: Vec<Expr> = lin
        .iter()
        .filter(|(_, c)| *c != 0.0)
        .map(|&(j, c)| if c == 1.0 { x[j].clone() } else { c * &x[j] })
        .collect();
    if terms.is_empty() {
        return nl;
    }
    nl + balanced_sum(terms)
}

/// The sum of `terms` as a balanced tree (depth log2 of the count, not the count).
fn balanced_sum(mut terms: Vec<Expr>) -> Expr {
    while terms.len() > 1 {
        let mut next = Vec::with_capacity(terms.len().div_ceil(2));
        let mut it = terms.into_iter();
        while let Some(a) = it.next() {
            next.push(match it.next() {
                Some(b) => a + b,
                None => a,
            });
        }
        terms = next;
    }
    terms.pop().unwrap_or_default()
}
