//! Tokens of the `.nl` format in its two encodings.
//!
//! Text (`g`): one item per line, integers and reals in decimal, anything after the expected
//! fields of a line (usually a `#` comment) ignored. Binary (`b`): the same items with no line
//! structure, single-byte keys (`C`, `o`, `n`, ...), 4-byte integers, 2-byte shorts (`s`
//! constants), 8-byte IEEE doubles, strings as a 4-byte length and the bytes; the byte order is
//! the one named by the header's `arith` field (1 little-endian, 2 big-endian).

use super::error::NlError;

/// The encoding of the body of the file (the header is always text).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// Text (`g` files).
    Text,
    /// Binary (`b` files), with the byte order of the file.
    Binary {
        /// True for a big-endian file.
        big_endian: bool,
    },
}

/// What is being read, for error messages: a static description and an optional index.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ctx {
    pub what: &'static str,
    pub index: Option<usize>,
}

impl Ctx {
    pub fn new(what: &'static str) -> Ctx {
        Ctx { what, index: None }
    }
    pub fn at(what: &'static str, index: usize) -> Ctx {
        Ctx {
            what,
            index: Some(index),
        }
    }
    fn render(self) -> String {
        match self.index {
            Some(i) => format!("{} {}", self.what, i),
            None => self.what.to_string(),
        }
    }
}

/// A cursor over the bytes of an `.nl` file.
pub(crate) struct Lexer<'a> {
    data: &'a [u8],
    pos: usize,
    /// Start of the token being read (the offset errors report).
    token: usize,
    pub encoding: Encoding,
    pub ctx: Ctx,
}

type Res<T> = Result<T, NlError>;

impl<'a> Lexer<'a> {
    pub fn new(data: &'a [u8]) -> Lexer<'a> {
        Lexer {
            data,
            pos: 0,
            token: 0,
            encoding: Encoding::Text,
            ctx: Ctx::new("header"),
        }
    }

    pub fn pos(&self) -> usize {
        self.pos
    }

    pub fn token_offset(&self) -> usize {
        self.token
    }

    pub fn is_binary(&self) -> bool {
        matches!(self.encoding, Encoding::Binary { .. })
    }

    /// A syntax error at the current token.
    pub fn err(&self, message: impl Into<String>) -> NlError {
        NlError::Syntax {
            offset: self.token,
            construct: self.ctx.render(),
            message: message.into(),
        }
    }

    /// An unsupported-construct error at `offset`.
    pub fn unsupported(&self, offset: usize, message: impl Into<String>) -> NlError {
        NlError::Unsupported {
            offset,
            construct: self.ctx.render(),
            message: message.into(),
        }
    }

    /// True at the end of the data; in text, blank lines before the end are skipped.
    pub fn at_end(&mut self) -> bool {
        if !self.is_binary() {
            while self.pos < self.data.len() && self.data[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
        }
        self.pos >= self.data.len()
    }

    /// One byte (a segment key, an expression key, a bound type).
    pub fn read_char(&mut self) -> Res<u8> {
        self.token = self.pos;
        match self.data.get(self.pos) {
            Some(&c) => {
                self.pos += 1;
                Ok(c)
            }
            None => Err(self.err("unexpected end of file")),
        }
    }

    fn skip_space(&mut self) {
        while let Some(&c) = self.data.get(self.pos) {
            if c == b' ' || c == b'\t' || c == b'\r' {
                self.pos += 1;
            } else {
                break;
            }
        }
        self.token = self.pos;
    }

    fn take(&mut self, n: usize) -> Res<&'a [u8]> {
        self.token = self.pos;
        if self.data.len() - self.pos < n {
            return Err(self.err("unexpected end of file"));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn big_endian(&self) -> bool {
        matches!(self.encoding, Encoding::Binary { big_endian: true })
    }

    /// The text token at the cursor: everything up to white space or `#`.
    fn text_token(&mut self) -> Res<&'a str> {
        self.skip_space();
        let start = self.pos;
        while let Some(&c) = self.data.get(self.pos) {
            if c.is_ascii_whitespace() || c == b'#' {
                break;
            }
            self.pos += 1;
        }
        if start == self.pos {
            return Err(self.err(if start >= self.data.len() {
                "unexpected end of file"
            } else {
                "expected a number"
            }));
        }
        std::str::from_utf8(&self.data[start..self.pos])
            .map_err(|_| self.err("number is not ASCII"))
    }

    /// A signed integer (4 bytes in binary).
    pub fn read_int(&mut self) -> Res<i64> {
        match self.encoding {
            Encoding::Text => {
                let t = self.text_token()?;
                t.parse::<i32>()
                    .map(i64::from)
                    .map_err(|_| self.err(format!("bad integer `{}`", t.escape_default())))
            }
            Encoding::Binary { .. } => {
                let b: [u8; 4] = self
                    .take(4)?
                    .try_into()
                    .map_err(|_| self.err("short read"))?;
                Ok(i64::from(if self.big_endian() {
                    i32::from_be_bytes(b)
                } else {
                    i32::from_le_bytes(b)
                }))
            }
        }
    }

    /// A nonnegative integer.
    pub fn read_uint(&mut self) -> Res<usize> {
        let v = self.read_int()?;
        usize::try_from(v).map_err(|_| self.err(format!("expected a nonnegative integer, got {v}")))
    }

    /// A nonnegative integer below `bound`, naming what it counts.
    pub fn read_index(&mut self, bound: usize, what: &str) -> Res<usize> {
        let v = self.read_uint()?;
        if v >= bound {
            return Err(self.err(format!("{what} {v} out of range (only {bound})")));
        }
        Ok(v)
    }

    /// A short integer (`s` constants; 2 bytes in binary).
    pub fn read_short(&mut self) -> Res<f64> {
        match self.encoding {
            Encoding::Text => Ok(self.read_int()? as f64),
            Encoding::Binary { .. } => {
                let b: [u8; 2] = self
                    .take(2)?
                    .try_into()
                    .map_err(|_| self.err("short read"))?;
                Ok(f64::from(if self.big_endian() {
                    i16::from_be_bytes(b)
                } else {
                    i16::from_le_bytes(b)
                }))
            }
        }
    }

    /// A real number (8 bytes in binary).
    pub fn read_double(&mut self) -> Res<f64> {
        match self.encoding {
            Encoding::Text => {
                let t = self.text_token()?;
                t.parse::<f64>()
                    .map_err(|_| self.err(format!("bad number `{}`", t.escape_default())))
            }
            Encoding::Binary { .. } => {
                let b: [u8; 8] = self
                    .take(8)?
                    .try_into()
                    .map_err(|_| self.err("short read"))?;
                Ok(if self.big_endian() {
                    f64::from_be_bytes(b)
                } else {
                    f64::from_le_bytes(b)
                })
            }
        }
    }

    /// A name (of a suffix or an imported function): a token in text, a counted string in
    /// binary.
    pub fn read_name(&mut self) -> Res<String> {
        match self.encoding {
            Encoding::Text => {
                self.skip_space();
                let start = self.pos;
                while let Some(&c) = self.data.get(self.pos) {
                    if c.is_ascii_whitespace() {
                        break;
                    }
                    self.pos += 1;
                }
                Ok(String::from_utf8_lossy(&self.data[start..self.pos]).into_owned())
            }
            Encoding::Binary { .. } => {
                let n = self.read_uint()?;
                let s = self.take(n)?;
                Ok(String::from_utf8_lossy(s).into_owned())
            }
        }
    }

    /// Text: skips the rest of the line (a comment) and the newline. Binary: nothing.
    pub fn end_line(&mut self) {
        if self.is_binary() {
            return;
        }
        while let Some(&c) = self.data.get(self.pos) {
            self.pos += 1;
            if c == b'\n' {
                return;
            }
        }
    }

    /// Header lines (always text): the integers on the line, up to a `#` or the newline.
    pub fn header_ints(&mut self) -> Res<Vec<i64>> {
        let mut v = Vec::new();
        loop {
            self.skip_space();
            match self.data.get(self.pos) {
                None | Some(b'\n') | Some(b'#') => break,
                _ => {
                    let t = self.text_token()?;
                    let k = t
                        .parse::<i32>()
                        .map_err(|_| self.err(format!("bad integer `{}`", t.escape_default())))?;
                    v.push(i64::from(k));
                }
            }
        }
        if self.pos >= self.data.len() {
            return Err(self.err("unexpected end of file in the header"));
        }
        self.end_line();
        Ok(v)
    }

    /// A real on a header line (the `vbtol` option).
    pub fn header_double(&mut self) -> Res<f64> {
        let t = self.text_token()?;
        t.parse::<f64>()
            .map_err(|_| self.err(format!("bad number `{}`", t.escape_default())))
    }
}
