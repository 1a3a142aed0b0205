//! Parser for the plain-text syntax printed by [`Expr::to_text`].
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*        division only by a nonzero constant
//! unary   := ('-' | '+') unary | power
//! power   := primary ('^' integer)?            0 <= integer <= 64
//! primary := number | symbol | ('sin' | 'cos') '(' angle ')' | '(' expr ')'
//! number  := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]
//! symbol  := q<i> | qd<i> | qdd<i> (i >= 1) | any other identifier (a parameter)
//! angle   := expr that is Σ k_j q_j + r·pi, k_j integers (|k_j| <= 64), r rational,
//!            with the constant part r·pi a multiple of pi/2 when joint angles occur
//! ```

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

use super::atom::{self, Kind, atom, f_atom, f_exp, kind};
use super::budget::Meter;
use super::coeff::Coeff;
use super::{Budget, Expr, PiMultiple, SymbolicError};

/// A syntax error in an expression.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expression {} at column {column}: expected {expected}{}", quoted_src(.src), found_suffix(.found))]
pub struct ParseError {
    /// The whole source text.
    pub src: String,
    /// 1-based column (in characters) where the problem is.
    pub column: usize,
    /// What would have been accepted there.
    pub expected: String,
    /// What was found instead (`None` at the end of the input).
    pub found: Option<String>,
}

impl ParseError {
    /// The expression is well formed but larger than the size [`Budget`] allows (a
    /// term count, an exponent or a coefficient above its limit): not a syntax error.
    pub fn is_too_large(&self) -> bool {
        self.expected == TOO_LARGE
    }
}

/// The `expected` of a budget error ([`ParseError::is_too_large`]).
const TOO_LARGE: &str = "a smaller expression";

/// Longest source quoted in a parse error, in characters (a 65 536-digit literal gives
/// a short error line, not a 65 KB one).
const QUOTE_CHARS: usize = 120;

/// The source as a quoted string (escapes shown), cut to [`QUOTE_CHARS`] characters.
fn quoted_src(src: &str) -> String {
    let n = src.chars().count();
    if n <= QUOTE_CHARS {
        format!("{src:?}")
    } else {
        let head: String = src.chars().take(QUOTE_CHARS).collect();
        format!("{head:?}… ({n} characters)")
    }
}

fn found_suffix(found: &Option<String>) -> String {
    match found {
        Some(f) => format!(", found {f}"),
        None => String::new(),
    }
}

const MAX_EXPONENT: u32 = 64;
const MAX_MULTIPLE: i64 = 64;
const MAX_DEPTH: usize = 200;
const MAX_DECIMAL_EXPONENT: i64 = 1000;
/// Most digits of a decimal literal (integer and fraction part): 1000 digits are about
/// 3 300 bits, within the default coefficient budget of 4 096 bits; longer literals are
/// refused before any big-number arithmetic runs.
pub(crate) const MAX_DECIMAL_DIGITS: usize = 1000;

/// The exact value of `[+-]digits[.digits][e[+-]digits]`.
pub(crate) fn decimal(s: &str) -> Option<BigRational> {
    let (neg, s) = match s.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(k) => (&s[..k], Some(&s[k + 1..])),
        None => (s, None),
    };
    let (int, frac) = match mant.find('.') {
        Some(k) => (&mant[..k], &mant[k + 1..]),
        None => (mant, ""),
    };
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    if int.len() + frac.len() == 0
        || int.len() + frac.len() > MAX_DECIMAL_DIGITS
        || !digits(int)
        || !digits(frac)
    {
        return None;
    }
    let mut e: i64 = -(frac.len() as i64);
    if let Some(x) = exp {
        let x = x.strip_prefix('+').unwrap_or(x);
        let (sgn, body) = match x.strip_prefix('-') {
            Some(b) => (-1, b),
            None => (1, x),
        };
        if body.is_empty() || !digits(body) || body.len() > 6 {
            return None;
        }
        let v: i64 = body.parse().ok()?;
        if v > MAX_DECIMAL_EXPONENT {
            return None;
        }
        e += sgn * v;
    }
    let n: BigInt = format!("{int}{frac}").parse().ok()?;
    let n = if neg { -n } else { n };
    let ten = BigInt::from(10);
    let p = num_traits::pow(ten, e.unsigned_abs() as usize);
    Some(if e >= 0 {
        BigRational::from_integer(n * p)
    } else {
        BigRational::new(n, p)
    })
}

/// `Some((kind, index))` when `s` has the form of a joint variable `q<i>`, `qd<i>`, `qdd<i>`.
pub(crate) fn joint_name(s: &str) -> Option<(Kind, Result<u32, SymbolicError>)> {
    let (k, digits) = if let Some(d) = s.strip_prefix("qdd") {
        (Kind::Qdd, d)
    } else if let Some(d) = s.strip_prefix("qd") {
        (Kind::Qd, d)
    } else if let Some(d) = s.strip_prefix('q') {
        (Kind::Q, d)
    } else {
        return None;
    };
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let idx = match digits.parse::<u64>() {
        Ok(i) if (1..=atom::MAX_JOINT as u64).contains(&i) => Ok(i as u32),
        Ok(i) => Err(SymbolicError::JointIndex { index: i }),
        Err(_) => Err(SymbolicError::JointIndex { index: u64::MAX }),
    };
    Some((k, idx))
}

pub(crate) fn check_param_name(name: &str) -> Result<(), SymbolicError> {
    let bad = |rule| {
        Err(SymbolicError::InvalidName {
            name: name.to_string(),
            rule,
        })
    };
    let mut chars = name.chars();
    match chars.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return bad("a name starts with an ASCII letter or '_'"),
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return bad("a name has only ASCII letters, digits and '_'");
    }
    if matches!(name, "sin" | "cos" | "pi") || joint_name(name).is_some() {
        return bad("sin, cos, pi, q<i>, qd<i>, qdd<i> are reserved");
    }
    Ok(())
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(BigRational),
    Ident(String),
    Op(char),
    End,
}

fn describe(t: &Tok) -> Option<String> {
    match t {
        Tok::Num(_) => Some("a number".into()),
        Tok::Ident(s) => Some(format!("'{s}'")),
        Tok::Op(c) => Some(format!("'{c}'")),
        Tok::End => None,
    }
}

struct Parser<'a> {
    src: &'a str,
    meter: Meter,
    toks: Vec<(Tok, usize)>,
    pos: usize,
    depth: usize,
    in_angle: bool,
    /// The angle basis of the trigonometric functions built.
    basis: super::basis::BasisId,
}

/// The placeholder atom for `pi` inside angles; it never leaves the parser.
fn pi_atom() -> atom::Atom {
    atom(Kind::Param, (1 << 28) - 1)
}

fn lex(src: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut toks = Vec::new();
    let mut i = 0;
    let err = |col: usize, expected: &str, found: Option<String>| ParseError {
        src: src.to_string(),
        column: col,
        expected: expected.to_string(),
        found,
    };
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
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
            let text: String = chars[start..i].iter().collect();
            match decimal(&text) {
                Some(v) => toks.push((Tok::Num(v), col)),
                None => {
                    return Err(err(
                        col,
                        "a number of at most 1000 digits with a decimal exponent of at most 1000",
                        Some(if text.chars().count() > 40 {
                            format!(
                                "'{}…' ({} characters)",
                                text.chars().take(20).collect::<String>(),
                                text.chars().count()
                            )
                        } else {
                            format!("'{text}'")
                        }),
                    ));
                }
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            toks.push((Tok::Ident(chars[start..i].iter().collect()), col));
        } else if "+-*/^()".contains(c) {
            toks.push((Tok::Op(c), col));
            i += 1;
        } else {
            return Err(err(
                col,
                "a number, symbol, operator or parenthesis",
                Some(format!("{c:?}")),
            ));
        }
    }
    toks.push((Tok::End, chars.len() + 1));
    Ok(toks)
}

/// Parses the plain-text syntax (see the module grammar) into the normal form,
/// within the process-wide [`Budget::current`].
///
/// Bad input is a [`ParseError`] with the 1-based column; the parser never panics.
pub fn parse(src: &str) -> Result<Expr, ParseError> {
    parse_within(src, Budget::current())
}

/// [`parse`] with an explicit size budget: every sum, product and power is
/// checked against it (products and powers before they are computed), so a
/// hostile input fails fast instead of exhausting time or memory.
pub fn parse_within(src: &str, budget: Budget) -> Result<Expr, ParseError> {
    parse_in_basis(src, budget, 0)
}

/// [`parse_within`] with the trigonometric functions built in the angle basis `basis`
/// (an angle sum of consecutive joints of a block costs two terms there).
pub(crate) fn parse_in_basis(
    src: &str,
    budget: Budget,
    basis: super::basis::BasisId,
) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let mut p = Parser {
        src,
        meter: Meter::new(budget),
        toks,
        pos: 0,
        depth: 0,
        in_angle: false,
        basis,
    };
    let e = p.expr()?;
    if p.peek() != &Tok::End {
        return Err(p.error("an operator or the end of the expression"));
    }
    Ok(e)
}

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }

    fn col(&self) -> usize {
        self.toks[self.pos].1
    }

    fn error(&self, expected: &str) -> ParseError {
        self.error_at(self.col(), expected, describe(self.peek()))
    }

    fn error_at(&self, column: usize, expected: &str, found: Option<String>) -> ParseError {
        ParseError {
            src: self.src.to_string(),
            column,
            expected: expected.to_string(),
            found,
        }
    }

    fn eat(&mut self, c: char) -> bool {
        if self.peek() == &Tok::Op(c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error("at most 200 nested operations"));
        }
        Ok(())
    }

    /// A budget error at `column`.
    fn too_big(&self, column: usize, e: SymbolicError) -> ParseError {
        self.error_at(column, TOO_LARGE, Some(e.to_string()))
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        self.enter()?;
        let mut acc = self.term()?;
        loop {
            let col = self.col();
            let negate = if self.eat('+') {
                false
            } else if self.eat('-') {
                true
            } else {
                break;
            };
            let t = self.term()?;
            acc = self
                .meter
                .add(&acc, &t, negate)
                .map_err(|e| self.too_big(col, e))?;
        }
        self.depth -= 1;
        Ok(acc)
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut acc = self.unary()?;
        loop {
            let col = self.col();
            if self.eat('*') {
                let f = self.unary()?;
                acc = self.meter.mul(&acc, &f).map_err(|e| self.too_big(col, e))?;
            } else if self.peek() == &Tok::Op('/') {
                self.pos += 1;
                let col = self.col();
                let d = self.unary()?;
                let inv = d
                    .as_rational()
                    .and_then(|r| Coeff::from_big(r).recip())
                    .ok_or_else(|| self.error_at(col, "a nonzero constant divisor", None))?;
                acc = self
                    .meter
                    .mul(&acc, &Expr::constant(inv))
                    .map_err(|e| self.too_big(col, e))?;
            } else {
                return Ok(acc);
            }
        }
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        self.enter()?;
        let e = if self.eat('-') {
            -self.unary()?
        } else if self.eat('+') {
            self.unary()?
        } else {
            self.power()?
        };
        self.depth -= 1;
        Ok(e)
    }

    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.primary()?;
        if !self.eat('^') {
            return Ok(base);
        }
        let expected = "an integer exponent from 0 to 64";
        match self.peek() {
            Tok::Num(n) if n.is_integer() && !n.is_negative() => {
                match n.to_integer().to_u32().filter(|&k| k <= MAX_EXPONENT) {
                    Some(k) => {
                        let col = self.col();
                        self.pos += 1;
                        self.meter
                            .pow(&base, k as u64)
                            .map_err(|e| self.too_big(col, e))
                    }
                    None => Err(self.error(expected)),
                }
            }
            _ => Err(self.error(expected)),
        }
    }

    fn primary(&mut self) -> Result<Expr, ParseError> {
        let col = self.col();
        match self.peek().clone() {
            Tok::Num(n) => {
                self.pos += 1;
                Ok(Expr::rational(n))
            }
            Tok::Op('(') => {
                self.pos += 1;
                let e = self.expr()?;
                if !self.eat(')') {
                    return Err(self.error("')'"));
                }
                Ok(e)
            }
            Tok::Ident(name) => {
                self.pos += 1;
                match name.as_str() {
                    "sin" | "cos" => self.trig(name == "cos"),
                    "pi" if self.in_angle => Ok(Expr::atom_expr(pi_atom())),
                    "pi" => Err(self.error_at(
                        col,
                        "a number, symbol or '(' (pi is allowed only inside sin and cos)",
                        Some("'pi'".into()),
                    )),
                    _ => match joint_name(&name) {
                        Some((k, Ok(i))) => Ok(Expr::atom_expr(atom(k, i))),
                        Some((_, Err(_))) => Err(self.error_at(
                            col,
                            "a joint index from 1 to 1048576",
                            Some(format!("'{name}'")),
                        )),
                        None => Ok(Expr::atom_expr(atom::param_atom(&name))),
                    },
                }
            }
            _ => Err(self.error("a number, symbol or '('")),
        }
    }

    fn trig(&mut self, cos: bool) -> Result<Expr, ParseError> {
        if !self.eat('(') {
            return Err(self.error("'(' after sin or cos"));
        }
        let col = self.col();
        let saved = self.in_angle;
        self.in_angle = true;
        let arg = self.expr();
        self.in_angle = saved;
        let arg = arg?;
        if !self.eat(')') {
            return Err(self.error("')'"));
        }
        let bad = |p: &Self| {
            p.error_at(col, "an angle: integer multiples of joint angles q_i (at most 64) plus a rational multiple of pi", None)
        };
        let mut angles = Vec::new();
        let mut offset = BigRational::zero();
        for (m, c) in arg.iter() {
            match m.factors() {
                [] => return Err(bad(self)),
                [f] if f_exp(*f) == 1 && f_atom(*f) == pi_atom() => offset = c.to_big(),
                [f] if f_exp(*f) == 1 && kind(f_atom(*f)) == Kind::Q => match c.as_i64() {
                    Some(k) if k.abs() <= MAX_MULTIPLE => angles.push((atom::index(f_atom(*f)), k)),
                    _ => return Err(bad(self)),
                },
                _ => return Err(bad(self)),
            }
        }
        let offset = PiMultiple::from_rational(offset);
        let r = if angles.is_empty() {
            if cos {
                Expr::cos_const(&offset)
            } else {
                Expr::sin_const(&offset)
            }
        } else {
            Expr::trig_sum_in_within(self.basis, &angles, &offset, &self.meter)
                .map(|(c, s)| if cos { c } else { s })
        };
        if let Err(e @ SymbolicError::Budget { .. }) = r {
            return Err(self.too_big(col, e));
        }
        r.map_err(|_| {
            self.error_at(
                col,
                "an angle whose constant part has a rational sine and cosine (a multiple of pi/2)",
                None,
            )
        })
    }
}
