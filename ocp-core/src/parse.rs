//! A small expression parser: infix text into [`ocp_ad::Expr`].
//!
//! Grammar (usual precedence, `^` binds tightest and is right-associative, unary minus binds
//! looser than `^`, so `-x^2 = -(x^2)` and `2^-1` is allowed):
//!
//! ```text
//! expr    = term   (("+" | "-") term)*
//! term    = unary  (("*" | "/") unary)*
//! unary   = ("-" | "+") unary | power
//! power   = primary ("^" unary)?
//! primary = number | name | name "(" expr ("," expr)* ")" | "(" expr ")"
//! ```
//!
//! Functions have the names of ocp-ad's methods: `sin cos tan asin acos atan sinh cosh tanh exp
//! ln sqrt abs sign square` (one argument), `powi(x, n)` (integer `n`), `powf(x, c)`, `pow(x, y)`,
//! `atan2(y, x)`, `min(a, b)`, `max(a, b)`, `select(c, a, b)` (`c > 0 ? a : b`). The constant `pi`
//! is predefined. Names are resolved by a [`Scope`], which may also provide special functions such
//! as `der(...)` (the time derivative), `initial(x)` and `final(x)`.

use ocp_ad::Expr;
use thiserror::Error;

/// A parse or name-resolution error, with the 1-based line and column in the parsed text.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{line}:{column}: {message}")]
pub struct ParseError {
    /// 1-based line of the offending token.
    pub line: usize,
    /// 1-based column (in characters) of the offending token.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// Resolves names while parsing.
pub trait Scope {
    /// The expression a name stands for, if any.
    fn symbol(&self, name: &str) -> Option<Expr>;
    /// A special function such as `der`: `None` if `name` is not special here, otherwise the
    /// result of applying it to the parsed arguments (or a message saying why it cannot be).
    fn special(&mut self, name: &str, args: &[Expr]) -> Option<Result<Expr, String>> {
        let _ = (name, args);
        None
    }
}

/// A scope made of a list of named expressions and no special functions.
impl Scope for [(String, Expr)] {
    fn symbol(&self, name: &str) -> Option<Expr> {
        self.iter().find(|(n, _)| n == name).map(|(_, e)| e.clone())
    }
}

impl Scope for Vec<(String, Expr)> {
    fn symbol(&self, name: &str) -> Option<Expr> {
        self.as_slice().symbol(name)
    }
}

/// Parses `text` into an expression, resolving names with `scope`.
pub fn parse(text: &str, scope: &mut dyn Scope) -> Result<Expr, ParseError> {
    let tokens = lex(text)?;
    let mut p = Parser {
        tokens,
        pos: 0,
        depth: 0,
        scope,
    };
    let e = p.expr()?;
    match p.peek() {
        Tok::End => Ok(e),
        _ => Err(p.error_here("unexpected token after the end of the expression")),
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
    End,
}

#[derive(Debug, Clone)]
struct Token {
    tok: Tok,
    line: usize,
    column: usize,
}

fn lex(text: &str) -> Result<Vec<Token>, ParseError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut line, mut col) = (1usize, 1usize);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let (l0, c0) = (line, col);
        if c == '\n' {
            line += 1;
            col = 1;
            i += 1;
            continue;
        }
        if c.is_whitespace() {
            i += 1;
            col += 1;
            continue;
        }
        if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v: f64 = match s.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                Ok(_) => {
                    return Err(ParseError {
                        line: l0,
                        column: c0,
                        message: format!(
                            "the number `{s}` is out of range (|x| < 1.8e308); write `inf` for an \
                             infinite value"
                        ),
                    })
                }
                Err(_) => {
                    return Err(ParseError {
                        line: l0,
                        column: c0,
                        message: format!("invalid number `{s}`"),
                    })
                }
            };
            col += i - start;
            out.push(Token {
                tok: Tok::Num(v),
                line: l0,
                column: c0,
            });
            continue;
        }
        if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            col += i - start;
            out.push(Token {
                tok: Tok::Name(chars[start..i].iter().collect()),
                line: l0,
                column: c0,
            });
            continue;
        }
        if "+-*/^(),".contains(c) {
            out.push(Token {
                tok: Tok::Op(c),
                line: l0,
                column: c0,
            });
            i += 1;
            col += 1;
            continue;
        }
        return Err(ParseError {
            line: l0,
            column: c0,
            message: format!("unexpected character `{c}`"),
        });
    }
    out.push(Token {
        tok: Tok::End,
        line,
        column: col,
    });
    Ok(out)
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("number `{v}`"),
        Tok::Name(n) => format!("name `{n}`"),
        Tok::Op(c) => format!("`{c}`"),
        Tok::End => "end of input".to_string(),
    }
}

/// The deepest nesting of parentheses, calls, unary signs and exponents an expression may have:
/// far beyond any written by hand, and well inside the stack of a test thread (2 MiB) for this
/// recursive-descent parser.
pub const MAX_NESTING: usize = 500;

struct Parser<'a> {
    tokens: Vec<Token>,
    pos: usize,
    /// Current nesting (see [`MAX_NESTING`]).
    depth: usize,
    scope: &'a mut dyn Scope,
}

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.tokens[self.pos].tok
    }

    fn next(&mut self) -> Token {
        let t = self.tokens[self.pos].clone();
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }

    fn error_at(&self, t: &Token, message: impl Into<String>) -> ParseError {
        ParseError {
            line: t.line,
            column: t.column,
            message: message.into(),
        }
    }

    fn error_here(&self, message: &str) -> ParseError {
        let t = &self.tokens[self.pos];
        self.error_at(t, format!("{message} (found {})", describe(&t.tok)))
    }

    fn expect(&mut self, c: char) -> Result<(), ParseError> {
        if *self.peek() == Tok::Op(c) {
            self.next();
            Ok(())
        } else {
            Err(self.error_here(&format!("expected `{c}`")))
        }
    }

    /// `parse` one level deeper, refusing to nest beyond [`MAX_NESTING`].
    fn nested<T>(
        &mut self,
        parse: impl FnOnce(&mut Self) -> Result<T, ParseError>,
    ) -> Result<T, ParseError> {
        if self.depth >= MAX_NESTING {
            return Err(self.error_here(&format!(
                "the expression nests deeper than {MAX_NESTING} levels; split it with `[[define]]` entries"
            )));
        }
        self.depth += 1;
        let result = parse(self);
        self.depth -= 1;
        result
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut e = self.term()?;
        loop {
            match self.peek() {
                Tok::Op('+') => {
                    self.next();
                    e = &e + &self.term()?;
                }
                Tok::Op('-') => {
                    self.next();
                    e = &e - &self.term()?;
                }
                _ => return Ok(e),
            }
        }
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut e = self.unary()?;
        loop {
            match self.peek() {
                Tok::Op('*') => {
                    self.next();
                    e = &e * &self.unary()?;
                }
                Tok::Op('/') => {
                    self.next();
                    e = &e / &self.unary()?;
                }
                _ => return Ok(e),
            }
        }
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Tok::Op('-') => {
                self.next();
                Ok(-&self.nested(Self::unary)?)
            }
            Tok::Op('+') => {
                self.next();
                self.nested(Self::unary)
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.primary()?;
        if *self.peek() == Tok::Op('^') {
            self.next();
            let exponent = self.nested(Self::unary)?;
            // Integer and constant exponents get the cheaper, better-conditioned forms.
            return Ok(match exponent.as_constant() {
                Some(p) if p.fract() == 0.0 && p.abs() <= 64.0 => base.powi(p as i32),
                Some(p) => base.powf(p),
                None => base.pow(&exponent),
            });
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Expr, ParseError> {
        let t = self.next();
        match &t.tok {
            Tok::Num(v) => Ok(Expr::constant(*v)),
            Tok::Op('(') => {
                let e = self.nested(Self::expr)?;
                self.expect(')')?;
                Ok(e)
            }
            Tok::Name(name) => {
                if *self.peek() == Tok::Op('(') {
                    self.next();
                    let mut args = vec![self.nested(Self::expr)?];
                    while *self.peek() == Tok::Op(',') {
                        self.next();
                        args.push(self.nested(Self::expr)?);
                    }
                    self.expect(')')?;
                    self.call(&t, name, &args)
                } else if let Some(e) = self.scope.symbol(name) {
                    Ok(e)
                } else if name == "pi" {
                    Ok(Expr::constant(std::f64::consts::PI))
                } else if name == "inf" {
                    Ok(Expr::constant(f64::INFINITY))
                } else {
                    Err(self.error_at(&t, format!("unknown name `{name}`")))
                }
            }
            other => Err(self.error_at(
                &t,
                format!(
                    "expected a number, a name or `(` (found {})",
                    describe(other)
                ),
            )),
        }
    }

    fn call(&mut self, t: &Token, name: &str, args: &[Expr]) -> Result<Expr, ParseError> {
        if let Some(r) = self.scope.special(name, args) {
            return r.map_err(|m| self.error_at(t, m));
        }
        let arity = |n: usize| -> Result<(), ParseError> {
            if args.len() == n {
                Ok(())
            } else {
                Err(self.error_at(
                    t,
                    format!(
                        "`{name}` takes {n} argument{}, got {}",
                        if n == 1 { "" } else { "s" },
                        args.len()
                    ),
                ))
            }
        };
        let a = &args[0];
        let unary: Option<fn(&Expr) -> Expr> = match name {
            "sin" => Some(Expr::sin),
            "cos" => Some(Expr::cos),
            "tan" => Some(Expr::tan),
            "asin" => Some(Expr::asin),
            "acos" => Some(Expr::acos),
            "atan" => Some(Expr::atan),
            "sinh" => Some(Expr::sinh),
            "cosh" => Some(Expr::cosh),
            "tanh" => Some(Expr::tanh),
            "exp" => Some(Expr::exp),
            "ln" => Some(Expr::ln),
            "sqrt" => Some(Expr::sqrt),
            "abs" => Some(Expr::abs),
            "sign" => Some(Expr::sign),
            "square" => Some(Expr::square),
            _ => None,
        };
        if let Some(f) = unary {
            arity(1)?;
            return Ok(f(a));
        }
        match name {
            "powi" => {
                arity(2)?;
                match args[1].as_constant() {
                    Some(n) if n.fract() == 0.0 && n.abs() <= i32::MAX as f64 => {
                        Ok(a.powi(n as i32))
                    }
                    _ => Err(self.error_at(t, "`powi` needs an integer constant exponent")),
                }
            }
            "powf" => {
                arity(2)?;
                match args[1].as_constant() {
                    Some(p) => Ok(a.powf(p)),
                    None => Err(self.error_at(t, "`powf` needs a constant exponent")),
                }
            }
            "pow" => {
                arity(2)?;
                Ok(match args[1].as_constant() {
                    Some(p) if p.fract() == 0.0 && p.abs() <= 64.0 => a.powi(p as i32),
                    Some(p) => a.powf(p),
                    None => a.pow(&args[1]),
                })
            }
            "atan2" => {
                arity(2)?;
                Ok(a.atan2(&args[1]))
            }
            "min" => {
                arity(2)?;
                Ok(a.min(&args[1]))
            }
            "max" => {
                arity(2)?;
                Ok(a.max(&args[1]))
            }
            "select" => {
                arity(3)?;
                Ok(Expr::select(a, &args[1], &args[2]))
            }
            _ => Err(self.error_at(t, format!("unknown function `{name}`"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ocp_ad::Function;

    fn scope() -> (Vec<(String, Expr)>, Vec<Expr>) {
        let syms: Vec<Expr> = ["x", "y", "z"].iter().map(|n| Expr::symbol(n)).collect();
        let scope = ["x", "y", "z"]
            .iter()
            .map(|n| n.to_string())
            .zip(syms.iter().cloned())
            .collect();
        (scope, syms)
    }

    fn eval(e: &Expr, syms: &[Expr], at: &[f64]) -> f64 {
        Function::new("e", syms, std::slice::from_ref(e))
            .unwrap()
            .eval(at)
            .unwrap()[0]
    }

    #[test]
    fn precedence_and_associativity() {
        let (mut s, syms) = scope();
        let at = [0.7, -1.3, 2.1];
        let cases: &[(&str, f64)] = &[
            ("1 + 2 * 3", 7.0),
            ("(1 + 2) * 3", 9.0),
            ("2 ^ 3 ^ 2", 512.0),
            ("-2 ^ 2", -4.0),
            ("2 ^ -1", 0.5),
            ("8 / 4 / 2", 1.0),
            ("1 - 2 - 3", -4.0),
            ("x * y + z", 0.7 * -1.3 + 2.1),
            ("-x * -y", 0.7 * -1.3),
            ("x ^ 2 * 3", 0.49 * 3.0),
            (
                "atan2(y, x) + max(x, z) - min(x, y)",
                (-1.3f64).atan2(0.7) + 2.1 + 1.3,
            ),
            (
                "powi(x, 3) + powf(z, 0.5) + pow(z, x)",
                0.343 + 2.1f64.sqrt() + 2.1f64.powf(0.7),
            ),
            ("select(y, 1, 2) + select(x, 10, 20)", 12.0),
            ("sin(pi / 2) + 1.5e-1 + .5 + 2E1", 1.0 + 0.15 + 0.5 + 20.0),
        ];
        for (text, want) in cases {
            let e = parse(text, &mut s).unwrap();
            let got = eval(&e, &syms, &at);
            assert!((got - want).abs() < 1e-12, "{text}: {got} vs {want}");
        }
    }

    #[test]
    fn numbers_out_of_range_are_parse_errors() {
        let (mut s, _) = scope();
        let e = parse("x + 1e400", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (1, 5), "{e}");
        assert!(e.message.contains("out of range"), "{e}");
        assert!(parse("x + inf", &mut s).is_ok());
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let (mut s, _) = scope();
        // At the limit, in every form that recurses, an expression parses.
        let ok = format!(
            "{}x{}",
            "(".repeat(MAX_NESTING - 1),
            ")".repeat(MAX_NESTING - 1)
        );
        parse(&ok, &mut s).unwrap();
        for deep in [
            format!("{}x{}", "(".repeat(20_000), ")".repeat(20_000)),
            format!("{}x{}", "sin(".repeat(20_000), ")".repeat(20_000)),
            format!("{}x", "-".repeat(100_000)),
            format!("x{}", "^-x".repeat(20_000)),
        ] {
            let e = parse(&deep, &mut s).unwrap_err();
            assert!(e.message.contains("nests deeper than 500"), "{e}");
            assert_eq!(e.line, 1);
        }
    }

    #[test]
    fn errors_have_line_and_column() {
        let (mut s, _) = scope();
        let e = parse("x + \n  2 * w", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (2, 7));
        assert!(e.message.contains("unknown name `w`"));
        let e = parse("sin(x, y)", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (1, 1));
        assert!(e.message.contains("takes 1 argument"));
        let e = parse("x + (y * 2", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (1, 11));
        let e = parse("x $ y", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (1, 3));
        let e = parse("x y", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (1, 3));
        let e = parse("foo(x)", &mut s).unwrap_err();
        assert!(e.message.contains("unknown function `foo`"));
        let e = parse("", &mut s).unwrap_err();
        assert_eq!((e.line, e.column), (1, 1));
    }

    struct Der(Vec<(String, Expr)>, Vec<Expr>);
    impl Scope for Der {
        fn symbol(&self, name: &str) -> Option<Expr> {
            self.0.symbol(name)
        }
        fn special(&mut self, name: &str, args: &[Expr]) -> Option<Result<Expr, String>> {
            (name == "der").then(|| {
                self.1.push(args[0].clone());
                Ok(Expr::symbol("d"))
            })
        }
    }

    #[test]
    fn special_functions_go_to_the_scope() {
        let (s, _) = scope();
        let mut d = Der(s, vec![]);
        let e = parse("1 + der(x * y)", &mut d).unwrap();
        assert_eq!(d.1.len(), 1);
        assert!(!e.is_symbol());
    }

    mod roundtrip {
        use super::*;
        use proptest::prelude::*;

        #[derive(Debug, Clone)]
        enum Tree {
            Var(usize),
            Num(f64),
            Un(usize, Box<Tree>),
            Bin(usize, Box<Tree>, Box<Tree>),
        }

        fn tree() -> impl Strategy<Value = Tree> {
            let leaf = prop_oneof![
                (0usize..3).prop_map(Tree::Var),
                (-5.0f64..5.0).prop_map(Tree::Num),
            ];
            leaf.prop_recursive(5, 40, 2, |inner| {
                prop_oneof![
                    (0usize..9, inner.clone()).prop_map(|(k, a)| Tree::Un(k, Box::new(a))),
                    (0usize..9, inner.clone(), inner).prop_map(|(k, a, b)| Tree::Bin(
                        k,
                        Box::new(a),
                        Box::new(b)
                    )),
                ]
            })
        }

        fn build(t: &Tree, x: &[Expr]) -> Expr {
            match t {
                Tree::Var(i) => x[*i].clone(),
                Tree::Num(v) => Expr::constant(*v),
                Tree::Un(k, a) => {
                    let a = build(a, x);
                    match k {
                        0 => -&a,
                        1 => a.sin(),
                        2 => a.cos(),
                        3 => a.exp().min(&Expr::constant(50.0)),
                        4 => a.tanh(),
                        5 => a.square(),
                        6 => a.powi(3),
                        7 => a.atan(),
                        _ => (a.square() + 1.0).sqrt(),
                    }
                }
                Tree::Bin(k, a, b) => {
                    let (a, b) = (build(a, x), build(b, x));
                    match k {
                        0 | 1 => &a + &b,
                        2 => &a - &b,
                        3 | 4 => &a * &b,
                        5 => &a / &(b.square() + 1.0),
                        6 => a.atan2(&b),
                        7 => a.max(&b),
                        _ => (a.square() + 0.5).powf(0.3) - b,
                    }
                }
            }
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(200))]
            #[test]
            fn printed_expressions_parse_back_to_the_same_function(
                t in tree(), at in proptest::collection::vec(-2.0f64..2.0, 3)
            ) {
                let (mut s, syms) = scope();
                let e = build(&t, &syms);
                let text = e.to_string();
                let back = parse(&text, &mut s).map_err(|err| {
                    TestCaseError::fail(format!("{text}: {err}"))
                })?;
                let (a, b) = (eval(&e, &syms, &at), eval(&back, &syms, &at));
                prop_assert!(
                    (a - b).abs() <= 1e-9 * (1.0 + a.abs()) || (a.is_nan() && b.is_nan()),
                    "{} -> {}: {} vs {}", text, back, a, b
                );
            }
        }
    }
}
