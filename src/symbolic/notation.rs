//! The one printer of values: [`Expr::print`] writes a value in a [`Syntax`] and a
//! [`Notation`] (the names of the joint variables, the number style of the
//! coefficients, a length budget) and says whether a coefficient was rounded, so a page
//! can write its relation as `≈` from that fact, never by rewriting printed text.

use std::cell::Cell;

use super::Expr;
use super::print::{DAtom, Latex, NamedLatex, Syntax as Writer, Text};
use crate::number::Coefficients;

/// The written language of a printed value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// LaTeX math in the course notes' notation (`c_{12}`, `\dot q_2`, `I_{c2,zz}`).
    Latex,
    /// The plain text read back by [`super::parse`] (`cos(q1+q2)`, `qd2`, `I_c2zz`).
    Text,
}

/// How values are written on one page: fixed for the page, chosen where the page is
/// made, passed to every print.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Notation {
    /// The LaTeX name of the variable of joint `i + 1` (`\theta`), or `None` for the
    /// default `q_{i+1}`. Only LaTeX is named: the plain text keeps `q1`, which is what
    /// the parser reads.
    pub joints: Vec<Option<String>>,
    /// How coefficients print: exact fractions, or decimals rounded to some digits.
    pub coefficients: Coefficients,
    /// The longest text printed, in bytes: past it [`Expr::print`] gives `None` without
    /// printing the rest (a page shows a placeholder instead).
    pub max_len: Option<usize>,
}

/// A printed value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Printed {
    pub text: String,
    /// Some coefficient of the text is rounded (only with decimal coefficients): the
    /// text is near the value, not equal to it.
    pub rounded: bool,
}

/// The Greek letters LaTeX names (`theta`, `varphi`, `Omega`): the one list of them,
/// read by the names of parameters and joint variables, the whitelist of math in user
/// text and the width model of the layout (lower case first, then upper case).
pub const GREEK: &[&str] = &[
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "varepsilon",
    "zeta",
    "eta",
    "theta",
    "vartheta",
    "iota",
    "kappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "pi",
    "varpi",
    "rho",
    "varrho",
    "sigma",
    "varsigma",
    "tau",
    "upsilon",
    "phi",
    "varphi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
];

/// `_1` for a one-character subscript, `_{12}` otherwise.
fn subscript(i: usize) -> String {
    if i < 10 {
        format!("_{i}")
    } else {
        format!("_{{{i}}}")
    }
}

impl Notation {
    /// Exact coefficients, joints named `q_i`, no budget.
    pub fn exact() -> Notation {
        Notation::default()
    }

    /// The same notation with joint names (see [`Notation::joints`]).
    pub fn with_joints(mut self, joints: Vec<Option<String>>) -> Notation {
        self.joints = joints;
        self
    }

    /// The same notation with a number style.
    pub fn with_coefficients(mut self, coefficients: Coefficients) -> Notation {
        self.coefficients = coefficients;
        self
    }

    /// The same notation with a length budget.
    pub fn within(mut self, max_len: usize) -> Notation {
        self.max_len = Some(max_len);
        self
    }

    /// Whether some joint has a name of its own.
    pub fn names_joints(&self) -> bool {
        self.joints.iter().any(Option::is_some)
    }

    fn name(&self, i: usize) -> Option<&str> {
        i.checked_sub(1)
            .and_then(|k| self.joints.get(k))
            .and_then(|n| n.as_deref())
    }

    /// The LaTeX of the variable of joint `i` (1-based): its name, or `q_i`.
    pub fn q(&self, i: usize) -> String {
        match self.name(i) {
            Some(n) => n.to_owned(),
            None => format!("q{}", subscript(i)),
        }
    }

    /// The LaTeX of the velocity of joint `i`: `\dot{\theta}` or `\dot q_i`.
    pub fn qd(&self, i: usize) -> String {
        match self.name(i) {
            Some(n) => format!("\\dot{{{n}}}"),
            None => format!("\\dot q{}", subscript(i)),
        }
    }

    /// The LaTeX of the acceleration of joint `i`: `\ddot{\theta}` or `\ddot q_i`.
    pub fn qdd(&self, i: usize) -> String {
        match self.name(i) {
            Some(n) => format!("\\ddot{{{n}}}"),
            None => format!("\\ddot q{}", subscript(i)),
        }
    }

    /// `\cos 2\theta` or `\cos 2q_{i}`: a harmonic of one joint angle.
    pub fn harmonic(&self, f: &str, h: u32, i: usize) -> String {
        match self.name(i) {
            Some(n) => format!("\\{f} {h}{n}"),
            None => format!("\\{f} {h}q_{{{i}}}"),
        }
    }
}

/// A writer in a notation, which records whether it rounded a coefficient.
pub(super) struct Noted<'a, W> {
    inner: &'a W,
    coefficients: Coefficients,
    rounded: Cell<bool>,
}

impl<W: Writer> Writer for Noted<'_, W> {
    fn atom(&self, a: &DAtom) -> String {
        self.inner.atom(a)
    }
    fn power(&self, base: String, exp: u32) -> String {
        self.inner.power(base, exp)
    }
    fn times(&self) -> &'static str {
        self.inner.times()
    }
    fn goes_last(&self, a: &DAtom) -> bool {
        self.inner.goes_last(a)
    }
    fn fraction(&self, n: &str, d: &str) -> String {
        self.inner.fraction(n, d)
    }
    fn group(&self, key: String, inner: String) -> String {
        self.inner.group(key, inner)
    }
    fn paren(&self, inner: String) -> String {
        self.inner.paren(inner)
    }
    fn coefficients(&self) -> Coefficients {
        self.coefficients
    }
    fn rounded(&self) {
        self.rounded.set(true);
    }
    fn restart(&self) {
        self.rounded.set(false);
    }
}

fn noted<'a, W: Writer>(w: &'a W, n: &Notation) -> Noted<'a, W> {
    Noted {
        inner: w,
        coefficients: n.coefficients,
        rounded: Cell::new(false),
    }
}

/// The text of `e` in `w`, or `None` past `max_len` bytes.
fn text_within<W: Writer>(
    e: &Expr,
    w: &W,
    coefficients: Coefficients,
    max_len: usize,
) -> Option<String> {
    match coefficients {
        // Exact coefficients print the value as read through the joint angles (the
        // display pass works there); decimal ones print the value as it is, in the
        // basis whose coefficients they round.
        Coefficients::Exact => {
            super::display::print_within(&super::print::printable(e), w, max_len)
        }
        Coefficients::Decimal { .. } => super::display::print_within(e, w, max_len),
    }
}

/// The text of `e` in `w`, whatever its length.
fn text<W: Writer>(e: &Expr, w: &W, coefficients: Coefficients) -> String {
    let e = match coefficients {
        Coefficients::Exact => super::print::printable(e),
        Coefficients::Decimal { .. } => std::borrow::Cow::Borrowed(e),
    };
    match e.display_bounded() {
        Ok(Some(t)) => t.print_with(w),
        _ => {
            w.restart();
            super::print::render_plain(w, &e)
        }
    }
}

fn print_in<W: Writer>(e: &Expr, w: &W, n: &Notation) -> Option<Printed> {
    let w = noted(w, n);
    let text = match n.max_len {
        Some(max) => text_within(e, &w, n.coefficients, max)?,
        None => text(e, &w, n.coefficients),
    };
    Some(Printed {
        text,
        rounded: w.rounded.get(),
    })
}

fn printed_in<W: Writer>(e: &Expr, w: &W, n: &Notation) -> Printed {
    let w = noted(w, n);
    let text = text(e, &w, n.coefficients);
    Printed {
        text,
        rounded: w.rounded.get(),
    }
}

impl Expr {
    /// The value written in `syntax` and the notation `n`: the display form (angle sums
    /// recombined, terms collected, common factors taken out; checked equal to the value
    /// before it is used), its joints named as `n` says, its coefficients in `n`'s number
    /// style. `None` when the text would be longer than `n.max_len`, found out without
    /// printing all of it.
    pub fn print(&self, syntax: Syntax, n: &Notation) -> Option<Printed> {
        match syntax {
            Syntax::Text => print_in(self, &Text, n),
            Syntax::Latex if n.names_joints() => {
                print_in(self, &NamedLatex { names: &n.joints }, n)
            }
            Syntax::Latex => print_in(self, &Latex, n),
        }
    }

    /// [`Expr::print`] whatever the length (the notation's budget is not applied).
    pub fn printed(&self, syntax: Syntax, n: &Notation) -> Printed {
        match syntax {
            Syntax::Text => printed_in(self, &Text, n),
            Syntax::Latex if n.names_joints() => {
                printed_in(self, &NamedLatex { names: &n.joints }, n)
            }
            Syntax::Latex => printed_in(self, &Latex, n),
        }
    }
}
