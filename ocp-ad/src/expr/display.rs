//! Printing: infix text for `Display`, cut short for `Debug`.

use std::fmt;

use super::{BinOp, Expr, Kind, UnOp};

const PREC_ADD: u8 = 1;
const PREC_MUL: u8 = 2;
const PREC_NEG: u8 = 3;
const PREC_ATOM: u8 = 4;

fn prec(e: &Expr) -> u8 {
    match e.kind() {
        Kind::Const(v) if *v < 0.0 || (*v == 0.0 && v.is_sign_negative()) => PREC_NEG,
        Kind::Binary(BinOp::Add | BinOp::Sub, _, _) => PREC_ADD,
        Kind::Binary(BinOp::Mul | BinOp::Div, _, _) => PREC_MUL,
        Kind::Unary(UnOp::Neg, _) => PREC_NEG,
        _ => PREC_ATOM,
    }
}

fn write_prec(e: &Expr, min: u8, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if prec(e) < min {
        write!(f, "(")?;
        write_expr(e, f)?;
        write!(f, ")")
    } else {
        write_expr(e, f)
    }
}

fn write_const(v: f64, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if v.is_nan() {
        write!(f, "nan")
    } else if v.is_infinite() {
        write!(f, "{}inf", if v < 0.0 { "-" } else { "" })
    } else {
        // `{:?}` is the shortest representation that round-trips; drop a trailing ".0".
        let s = format!("{v:?}");
        write!(f, "{}", s.strip_suffix(".0").unwrap_or(&s))
    }
}

fn write_expr(e: &Expr, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match e.kind() {
        Kind::Const(v) => write_const(*v, f),
        Kind::Symbol(n) => write!(f, "{n}"),
        Kind::Dead => write!(f, "<dead>"),
        Kind::Unary(UnOp::Neg, a) => {
            write!(f, "-")?;
            write_prec(a, PREC_NEG + 1, f)
        }
        Kind::Unary(op, a) => {
            write!(f, "{}(", op.name())?;
            write_expr(a, f)?;
            write!(f, ")")
        }
        Kind::Binary(op, a, b) => {
            let infix = match op {
                BinOp::Add => Some((" + ", PREC_ADD, PREC_ADD)),
                BinOp::Sub => Some((" - ", PREC_ADD, PREC_ADD + 1)),
                BinOp::Mul => Some((" * ", PREC_MUL, PREC_MUL)),
                BinOp::Div => Some((" / ", PREC_MUL, PREC_MUL + 1)),
                _ => None,
            };
            if let Some((s, pl, pr)) = infix {
                write_prec(a, pl, f)?;
                write!(f, "{s}")?;
                // A negated right operand needs parentheses: `a - -b` is legal but obscure.
                write_prec(
                    b,
                    pr.max(if prec(b) == PREC_NEG { PREC_ATOM } else { 0 }),
                    f,
                )
            } else {
                let name = match op {
                    BinOp::Pow => "pow",
                    BinOp::Atan2 => "atan2",
                    BinOp::Min => "min",
                    _ => "max",
                };
                write!(f, "{name}(")?;
                write_expr(a, f)?;
                write!(f, ", ")?;
                write_expr(b, f)?;
                write!(f, ")")
            }
        }
        Kind::Powi(a, n) => {
            write!(f, "pow(")?;
            write_expr(a, f)?;
            write!(f, ", {n})")
        }
        Kind::Select(c, a, b) => {
            write!(f, "select(")?;
            write_expr(c, f)?;
            write!(f, ", ")?;
            write_expr(a, f)?;
            write!(f, ", ")?;
            write_expr(b, f)?;
            write!(f, ")")
        }
    }
}

impl fmt::Display for Expr {
    /// Infix text such as `sin(x) * y + 2`; shared sub-expressions are printed in full, so the
    /// text of a DAG with heavy sharing can be exponentially long (`Debug` is truncated).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self, f)
    }
}

/// A writer that accepts at most `room` bytes, then fails (which stops the printing).
struct Limited {
    s: String,
    room: usize,
}

impl fmt::Write for Limited {
    fn write_str(&mut self, x: &str) -> fmt::Result {
        if x.len() > self.room {
            let mut cut = self.room;
            while !x.is_char_boundary(cut) {
                cut -= 1;
            }
            self.s.push_str(&x[..cut]);
            self.room = 0;
            return Err(fmt::Error);
        }
        self.s.push_str(x);
        self.room -= x.len();
        Ok(())
    }
}

impl fmt::Debug for Expr {
    /// The infix text, cut after 400 bytes (printing a DAG with heavy sharing as a tree can be
    /// exponentially long, and `Debug` ends up in assertion messages).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use fmt::Write;
        let mut w = Limited {
            s: String::new(),
            room: 400,
        };
        let complete = write!(w, "{self}").is_ok();
        write!(f, "Expr({}{})", w.s, if complete { "" } else { " ..." })
    }
}
