//! Display math that fits its column: a width model of LaTeX math and the line
//! breaking built on it.
//!
//! # The width model
//! [`width_em`] estimates the rendered width of a LaTeX formula in em (the font size)
//! from its glyphs, the way TeX sets display math: italic letters, digits and
//! delimiters have the advance widths of Computer Modern / Latin Modern rounded *up*
//! (`m` 0.88, most lower-case letters 0.53, upper case 0.77, digits 0.5); a binary
//! operator (`+`, `-`, `\cdot`) adds its medium spaces (1.22 em in all), a relation
//! (`=`, `\le`) its thick spaces (1.34 em); sub- and superscripts are set at 0.7 of the
//! size, and a subscript under a superscript counts once (the wider of the two);
//! `\frac` is as wide as its wider part; a matrix is the sum of its widest entry per
//! column plus the column gaps (`2\arraycolsep`) and its delimiters; `\text{..}` counts
//! 0.5 em per character; an unknown command counts 1 em. The estimate errs on the wide
//! side: it is meant to decide when to break, never to draw.
//!
//! # The column
//! The binding column is the PDF's: an A4 page with 2.5 cm margins at 11 pt leaves
//! 455 pt, 427 pt inside a numbered step (the list indents by 2.5 em), that is 38.8 em.
//! The HTML book's column is 750 px at a 16 px font, 46.9 em. [`LINE_EM`] keeps 12 %
//! of the narrower one for the error of the estimate.
//!
//! # Breaking
//! [`fit`] lays out every row of a [`Display`] wider than [`LINE_EM`]:
//! a row of several equations joined by `, \qquad` becomes one row per equation; a row
//! `lhs = rhs` whose right-hand side is a sum is broken at the `+`/`-` signs between
//! terms into aligned rows (`lhs = {} & t_1 + t_2` then `& \quad + t_3 ...`), preferring
//! the signs between top-level terms and otherwise breaking inside a parenthesized
//! factor (`\left( .. \right.` / `\left. .. \right)`); `lhs = ` a matrix too wide for
//! the column is shown entry by entry (`[lhs]_{ij} = ..`), zero entries left out.

use super::{Display, Row};
use crate::symbolic::GREEK;

/// The widest row, in em, that [`fit`] leaves on one line (see the module docs).
pub const LINE_EM: f64 = 34.0;

#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    Eof,
    Brace,
    Amp,
    Row,
    Close,
}

struct Meter<'a> {
    s: &'a [char],
    i: usize,
}

/// Width in em of a lower- or upper-case Latin letter, a digit or a sign of math.
fn glyph(c: char) -> f64 {
    match c {
        'm' => 0.88,
        'w' => 0.72,
        'i' | 'j' | 'l' => 0.36,
        'a'..='z' => 0.53,
        'M' | 'W' => 0.98,
        'I' | 'J' => 0.5,
        'A'..='Z' => 0.77,
        '0'..='9' => 0.5,
        '(' | ')' | '[' | ']' => 0.39,
        '|' | '.' | '\'' | '!' => 0.28,
        '/' | '*' => 0.5,
        '~' => 0.33,
        _ => 0.8,
    }
}

const OPERATOR_NAMES: &[&str] = &[
    "sin", "cos", "tan", "cot", "sec", "csc", "exp", "log", "ln", "det", "max", "min", "arg",
    "sinh", "cosh", "tanh", "arctan", "arcsin", "arccos", "lim", "sup", "inf", "gcd", "dim", "ker",
    "deg", "tr",
];
const RELATIONS: &[&str] = &[
    "le", "leq", "ge", "geq", "ne", "neq", "approx", "equiv", "sim", "simeq", "to", "mapsto", "in",
    "subset", "propto", "coloneqq",
];
const ARROWS: &[&str] = &[
    "Rightarrow",
    "Leftarrow",
    "Leftrightarrow",
    "rightarrow",
    "leftarrow",
    "iff",
    "implies",
    "Longrightarrow",
];

impl Meter<'_> {
    fn peek(&self) -> Option<char> {
        self.s.get(self.i).copied()
    }

    fn skip_spaces(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.i += 1;
        }
    }

    /// The name of the command after a backslash (already consumed).
    fn command(&mut self) -> String {
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_alphabetic()) {
            self.i += 1;
        }
        if self.i == start
            && let Some(c) = self.peek()
        {
            self.i += 1;
            return c.to_string();
        }
        self.s[start..self.i].iter().collect()
    }

    /// The raw text of a `{..}` group (or of one character), braces removed.
    fn raw_group(&mut self) -> String {
        self.skip_spaces();
        if self.peek() != Some('{') {
            return self
                .peek()
                .map(|c| {
                    self.i += 1;
                    c.to_string()
                })
                .unwrap_or_default();
        }
        self.i += 1;
        let start = self.i;
        let mut depth = 1;
        while let Some(c) = self.peek() {
            self.i += 1;
            match c {
                '\\' => self.i += 1,
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        return self.s[start..self.i - 1].iter().collect();
                    }
                }
                _ => {}
            }
        }
        self.s[start..self.i.min(self.s.len())].iter().collect()
    }

    /// One argument: a group, a command with its arguments, or one character.
    fn atom(&mut self, scale: f64) -> f64 {
        self.skip_spaces();
        match self.peek() {
            Some('{') => {
                self.i += 1;
                self.seq(scale, false).0
            }
            Some('\\') => {
                self.i += 1;
                let name = self.command();
                let mut operand = true;
                self.cmd(&name, scale, &mut operand)
            }
            Some(c) => {
                self.i += 1;
                glyph(c) * scale
            }
            None => 0.0,
        }
    }

    /// A delimiter after `\left`, `\right`, `\bigl`, ...
    fn delimiter(&mut self, scale: f64) -> f64 {
        self.skip_spaces();
        match self.peek() {
            Some('.') => {
                self.i += 1;
                0.12 * scale
            }
            Some('\\') => {
                self.i += 1;
                self.command();
                0.5 * scale
            }
            Some(_) => {
                self.i += 1;
                0.5 * scale
            }
            None => 0.0,
        }
    }

    fn cmd(&mut self, name: &str, scale: f64, operand: &mut bool) -> f64 {
        let was_operand = *operand;
        *operand = true;
        let n = name;
        match n {
            "frac" | "dfrac" | "cfrac" => self.atom(scale).max(self.atom(scale)) + 0.24 * scale,
            "tfrac" => self.atom(0.7 * scale).max(self.atom(0.7 * scale)) + 0.24 * scale,
            "binom" => self.atom(scale).max(self.atom(scale)) + 0.8 * scale,
            "sqrt" => {
                self.skip_spaces();
                if self.peek() == Some('[') {
                    while self.peek().is_some_and(|c| c != ']') {
                        self.i += 1;
                    }
                    self.i += 1;
                }
                self.atom(scale) + 0.85 * scale
            }
            // The label under (over) the brace is centred: the wider of the two.
            "underbrace" | "overbrace" => {
                let body = self.atom(scale);
                self.skip_spaces();
                if matches!(self.peek(), Some('_' | '^')) {
                    self.i += 1;
                    body.max(self.atom(0.7 * scale))
                } else {
                    body
                }
            }
            "dot" | "ddot" | "hat" | "bar" | "vec" | "tilde" | "widehat" | "widetilde"
            | "overline" | "underline" | "mathbf" | "mathit" | "mathcal" | "boldsymbol" | "bm"
            | "mathsf" | "mathrm" | "operatorname" | "mathbb" => self.atom(scale),
            "text" | "textrm" | "textit" | "textbf" | "texttt" | "mbox" | "emph" => {
                let t = self.raw_group();
                let chars = t.chars().filter(|c| *c != '\\').count() as f64;
                chars * if n == "texttt" { 0.53 } else { 0.5 } * scale
            }
            "left" | "right" | "bigl" | "bigr" | "Bigl" | "Bigr" | "big" | "Big" | "bigg"
            | "Bigg" | "biggl" | "biggr" | "middle" => {
                *operand = n.ends_with('r') || n == "right";
                self.delimiter(scale)
            }
            // Spaces leave the class of the previous atom as it was.
            "quad" => {
                *operand = was_operand;
                scale
            }
            "qquad" => {
                *operand = was_operand;
                2.0 * scale
            }
            "," | ":" | ">" | ";" | "!" | " " | "enspace" => {
                *operand = was_operand;
                scale
                    * match n {
                        "," => 0.167,
                        ":" | ">" => 0.222,
                        ";" => 0.278,
                        "!" => -0.167,
                        " " => 0.333,
                        _ => 0.5,
                    }
            }
            "hspace" | "hskip" => {
                self.raw_group();
                scale
            }
            "cdot" | "times" | "pm" | "mp" | "circ" | "ast" | "wedge" | "vee" | "cup" | "cap" => {
                *operand = false;
                if was_operand {
                    1.22 * scale
                } else {
                    0.78 * scale
                }
            }
            r if RELATIONS.contains(&r) => {
                *operand = false;
                1.34 * scale
            }
            a if ARROWS.contains(&a) => {
                *operand = false;
                let w = if a == "implies" || a == "iff" || a.starts_with("Long") {
                    2.2
                } else {
                    1.56
                };
                w * scale
            }
            "sum" | "prod" | "int" | "oint" | "iint" | "iiint" | "bigoplus" => 1.45 * scale,
            o if OPERATOR_NAMES.contains(&o) => (o.len() as f64 * 0.5 + 0.17) * scale,
            g if GREEK.contains(&g) && g.starts_with(|c: char| c.is_ascii_lowercase()) => {
                0.6 * scale
            }
            g if GREEK.contains(&g) => 0.77 * scale,
            "partial" => 0.57 * scale,
            "nabla" | "#" | "%" | "&" => 0.83 * scale,
            "infty" | "dots" | "ldots" | "cdots" | "vdots" | "ddots" => 1.2 * scale,
            "ell" => 0.42 * scale,
            "hbar" | "top" | "intercal" | "T" => 0.75 * scale,
            "prime" | "dagger" => 0.45 * scale,
            "{" | "}" | "|" | "_" | "$" | "lbrace" | "rbrace" | "langle" | "rangle" | "lvert"
            | "rvert" | "lVert" | "rVert" | "vert" | "Vert" => {
                *operand = matches!(n, "}" | "rbrace" | "rangle" | "rvert" | "rVert");
                0.5 * scale
            }
            "displaystyle" | "textstyle" | "scriptstyle" | "limits" | "nolimits" | "nonumber"
            | "notag" | "hline" => {
                *operand = was_operand;
                0.0
            }
            "begin" => {
                let env = self.raw_group();
                self.env(&env, scale)
            }
            _ => scale,
        }
    }

    /// The body of `\begin{env} .. \end{env}` (the `\begin{env}` already read).
    fn env(&mut self, env: &str, scale: f64) -> f64 {
        let scale = if env == "smallmatrix" {
            0.7 * scale
        } else {
            scale
        };
        if env == "array" {
            self.raw_group();
        }
        let mut cols: Vec<f64> = Vec::new();
        let mut j = 0;
        loop {
            let (w, end) = self.seq(scale, true);
            if cols.len() <= j {
                cols.push(0.0);
            }
            cols[j] = cols[j].max(w);
            match end {
                End::Amp => j += 1,
                End::Row => j = 0,
                End::Close | End::Eof | End::Brace => break,
            }
        }
        let n = cols.len() as f64;
        let sum: f64 = cols.iter().sum();
        let gap = 0.91 * scale;
        match env {
            "pmatrix" | "bmatrix" | "vmatrix" | "Bmatrix" | "Vmatrix" => {
                sum + (n - 1.0) * gap + 1.1 * scale
            }
            "aligned" | "align" | "align*" | "split" | "alignedat" | "gathered" => {
                sum + ((n - 1.0) / 2.0).floor() * 2.0 * scale
            }
            "cases" => sum + gap + 0.9 * scale,
            "array" => sum + (n + 1.0) * gap,
            _ => sum + (n - 1.0) * gap,
        }
    }

    /// A sequence up to the end, a closing brace, or (in an environment) a cell end.
    fn seq(&mut self, scale: f64, in_env: bool) -> (f64, End) {
        let mut w = 0.0;
        let mut operand = false;
        // The previous script: (is a superscript, its width), for sub/sup stacking.
        let mut last_script: Option<(bool, f64)> = None;
        loop {
            let Some(c) = self.peek() else {
                return (w, End::Eof);
            };
            self.i += 1;
            let script = last_script.take();
            match c {
                '}' => return (w, End::Brace),
                '{' => {
                    w += self.seq(scale, false).0;
                    operand = true;
                }
                '&' => {
                    if in_env {
                        return (w, End::Amp);
                    }
                }
                '^' | '_' => {
                    let sup = c == '^';
                    let ws = self.atom(0.7 * scale);
                    match script {
                        Some((was_sup, prev)) if was_sup != sup => {
                            w += (ws - prev).max(0.0);
                            last_script = None;
                        }
                        _ => {
                            w += ws;
                            last_script = Some((sup, ws));
                        }
                    }
                    operand = true;
                }
                '\\' => {
                    let name = self.command();
                    match name.as_str() {
                        "\\" => {
                            if in_env {
                                return (w, End::Row);
                            }
                        }
                        "end" => {
                            self.raw_group();
                            return (w, End::Close);
                        }
                        _ => w += self.cmd(&name, scale, &mut operand),
                    }
                }
                c if c.is_whitespace() => last_script = script,
                '+' | '-' => {
                    w += if operand { 1.22 } else { 0.78 } * scale;
                    operand = false;
                }
                '=' | '<' | '>' => {
                    w += 1.34 * scale;
                    operand = false;
                }
                ':' => {
                    w += 1.06 * scale;
                    operand = false;
                }
                ',' | ';' => {
                    w += 0.45 * scale;
                    operand = false;
                }
                '(' | '[' => {
                    w += glyph(c) * scale;
                    operand = false;
                }
                c => {
                    w += glyph(c) * scale;
                    operand = true;
                }
            }
        }
    }
}

/// The estimated rendered width of a LaTeX math formula, in em (see the module docs).
/// Alignment points `&` take no room; rows separated by `\\` at the top are not
/// expected (measure rows one by one).
pub fn width_em(latex: &str) -> f64 {
    let chars: Vec<char> = latex.chars().collect();
    let mut m = Meter { s: &chars, i: 0 };
    let mut w = 0.0;
    // A stray closing brace ends `seq`; carry on after it.
    loop {
        let (part, end) = m.seq(1.0, false);
        w += part;
        if end == End::Eof {
            return w;
        }
    }
}

/// The estimated width of a laid-out display: rows aligned at their first `&`, so the
/// widest left part plus the widest right part.
pub fn display_width_em(d: &Laid) -> f64 {
    let mut left: f64 = 0.0;
    let mut right: f64 = 0.0;
    for r in &d.rows {
        match top_level(r).amp {
            Some(k) => {
                left = left.max(width_em(&r[..k]));
                right = right.max(width_em(&r[k + 1..]));
            }
            None => left = left.max(width_em(r)),
        }
    }
    left + right
}

/// Where a row can be broken: found by one scan at brace depth 0, outside
/// environments.
#[derive(Debug, Default)]
struct TopLevel {
    /// The first `&`.
    amp: Option<usize>,
    /// Just after the first `=` (or `&=`) outside parentheses.
    after_eq: Option<usize>,
    /// Where that relation starts, and whether it is `\approx` rather than `=`.
    rel_start: usize,
    approx: bool,
    /// Binary `+`/`-` signs: (byte position of the sign, the `\left..` openers around
    /// it, outermost first; parenthesis depth).
    signs: Vec<(usize, Vec<String>, usize)>,
    /// Where a chain `a = b \overset{..}{=} c` continues: the `\overset` commands.
    chain: Vec<usize>,
    /// `, \qquad` (or `, \quad`) separators between equations: (start of `,`, end
    /// of the space).
    separators: Vec<(usize, usize)>,
}

fn top_level(row: &str) -> TopLevel {
    top_level_from(row, false)
}

/// [`top_level`]; with `whole`, the signs on both sides of the `=` count.
fn top_level_from(row: &str, whole: bool) -> TopLevel {
    let b = row.as_bytes();
    let mut t = TopLevel::default();
    let mut brace = 0i32;
    let mut env = 0i32;
    // The open parentheses: Some(opener) for `\left<d>`, None for a bare `(`/`[`.
    let mut parens: Vec<Option<String>> = Vec::new();
    let mut prev_operand = false;
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'\\' {
            let start = i;
            i += 1;
            let name_start = i;
            while i < b.len() && b[i].is_ascii_alphabetic() {
                i += 1;
            }
            if i == name_start && i < b.len() {
                i += 1;
            }
            let name = &row[name_start..i];
            if brace == 0 {
                match name {
                    "begin" => env += 1,
                    "end" => env -= 1,
                    "left" | "right" if env == 0 => {
                        // The delimiter: one character or a command.
                        let d_start = i;
                        if i < b.len() && b[i] == b'\\' {
                            i += 1;
                            while i < b.len() && b[i].is_ascii_alphabetic() {
                                i += 1;
                            }
                            if i == d_start + 1 && i < b.len() {
                                i += 1;
                            }
                        } else if i < b.len() {
                            i += 1;
                        }
                        if name == "left" {
                            parens.push(Some(row[start..i].to_owned()));
                            prev_operand = false;
                        } else {
                            parens.pop();
                            prev_operand = true;
                        }
                        continue;
                    }
                    "overset" if env == 0 && parens.is_empty() && t.after_eq.is_some() => {
                        t.chain.push(start);
                    }
                    // `≈` relates like `=` (a formula with a rounded number).
                    "approx" if env == 0 && parens.is_empty() && t.after_eq.is_none() => {
                        t.after_eq = Some(i);
                        t.rel_start = start;
                        t.approx = true;
                    }
                    "qquad" | "quad" if env == 0 && parens.is_empty() => {
                        let before = row[..start].trim_end();
                        if before.ends_with(',') {
                            t.separators.push((before.len() - 1, i));
                        }
                    }
                    _ => {}
                }
            }
            prev_operand = name.chars().all(|c| c.is_ascii_alphabetic())
                && !matches!(
                    name,
                    "quad" | "qquad" | "cdot" | "times" | "le" | "ge" | "ne"
                );
            continue;
        }
        match c {
            b'{' => brace += 1,
            b'}' => {
                brace -= 1;
                prev_operand = true;
                i += 1;
                continue;
            }
            _ => {}
        }
        if brace == 0 && env == 0 {
            match c {
                b'&' if t.amp.is_none() => t.amp = Some(i),
                b'=' if parens.is_empty() && t.after_eq.is_none() => {
                    t.after_eq = Some(i + 1);
                    t.rel_start = i;
                }
                b'(' | b'[' => parens.push(None),
                b')' | b']' => {
                    parens.pop();
                }
                b'+' | b'-' if prev_operand && (whole || t.after_eq.is_some_and(|k| k <= i)) => {
                    let lefts = parens.iter().flatten().cloned().collect();
                    t.signs.push((i, lefts, parens.len()));
                }
                _ => {}
            }
        }
        if !c.is_ascii_whitespace() {
            prev_operand = c.is_ascii_alphanumeric() || matches!(c, b')' | b']' | b'}' | b'\'');
        }
        i += 1;
    }
    t
}

/// Display math as laid out: rows of LaTeX, and whether they form an aligned block.
#[derive(Debug, Clone, PartialEq)]
pub struct Laid {
    pub rows: Vec<String>,
    pub aligned: bool,
}

impl Laid {
    fn aligned(rows: Vec<String>) -> Laid {
        Laid {
            rows,
            aligned: true,
        }
    }
}

/// Lays out a display so that each row fits [`LINE_EM`] where it can (see the module
/// docs), from the LaTeX of its rows ([`Display::latex_rows`]). A display that fits is
/// left as it is.
pub fn fit(d: &Display) -> Laid {
    fit_laid(Laid {
        rows: d.latex_rows(),
        aligned: d.aligned,
    })
}

fn fit_laid(d: Laid) -> Laid {
    if d.rows.iter().all(|r| width_em(r) <= LINE_EM) && display_width_em(&d) <= LINE_EM {
        return d;
    }
    let mut rows = Vec::new();
    for r in &d.rows {
        fit_row(r, &mut rows, 0);
    }
    // Rows that fit one by one can still be too wide together, aligned at their `&`
    // (a long left side above a long right side): then every row starts at the left
    // edge, its own `&` dropped, and continuation rows keep their indent.
    let aligned = Laid::aligned(rows.clone());
    if rows.len() > 1 && display_width_em(&aligned) > LINE_EM {
        for r in &mut rows {
            if r.starts_with('&') {
                continue;
            }
            if let Some(a) = top_level(r).amp {
                r.remove(a);
            }
            r.insert_str(0, "& ");
        }
    }
    Laid {
        aligned: rows.len() != 1 || d.aligned,
        rows,
    }
}

/// Whether a row fits the column on one line, by the width model.
pub fn fits_line(row: &Row) -> bool {
    width_em(&row.latex()) <= LINE_EM
}

/// The formulas a page prints whole only when their values are short, measured in
/// bytes of LaTeX (the sum over the values shown): each limit is set where the line
/// breaking of [`fit`] still gives a display a reader can follow, a few rows of one
/// equation; past it the page shows the entries one by one, or names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Budget {
    /// A matrix printed whole (M), about six rows of the column.
    Matrix,
    /// The partial Jacobians J_L, J_A of a link, side by side.
    Jacobians,
    /// The angular velocity in the link frame and the inertia there, side by side.
    LinkFrame,
    /// A column vector (g), which breaks entry by entry only.
    Column,
    /// A Christoffel matrix C_k, and the construction of it from ∂M_k/∂q and ∂M/∂q_k.
    Christoffel,
    /// The three expansions of one Euler–Lagrange equation (∂L/∂q̇_k, d/dt, ∂L/∂q_k).
    EulerLagrange,
    /// The equations of the robot, one row per joint.
    Equations,
    /// The factorizations S, Ṁ, Ṁ − 2S, S_v, S′ printed whole.
    Factorization,
    /// The list of the non-zero Christoffel symbols (Q2).
    Symbols,
    /// The cofactors adj(M)_ji of the couplings (Q3).
    Cofactors,
}

impl Budget {
    /// The limit: a formula of fewer bytes is short.
    fn limit(self) -> usize {
        match self {
            Budget::Matrix | Budget::Jacobians | Budget::LinkFrame => 600,
            Budget::Column => 300,
            Budget::Christoffel => 500,
            Budget::EulerLagrange => 900,
            // At most 900 bytes: the equations together.
            Budget::Equations => 901,
            Budget::Factorization => 700,
            // At most 400 and 600 bytes.
            Budget::Symbols => 401,
            Budget::Cofactors => 601,
        }
    }
}

/// Whether `bytes` of LaTeX are within `budget` (see [`Budget`]).
pub fn short(budget: Budget, bytes: usize) -> bool {
    bytes < budget.limit()
}

fn fit_row(row: &str, out: &mut Vec<String>, depth: usize) {
    if width_em(row) <= LINE_EM || depth > 3 {
        out.push(row.to_owned());
        return;
    }
    let t = top_level(row);
    if !t.separators.is_empty() {
        let mut start = 0;
        for &(comma, end) in &t.separators {
            fit_row(row[start..=comma].trim(), out, depth + 1);
            start = end;
        }
        fit_row(row[start..].trim(), out, depth + 1);
        return;
    }
    if !t.chain.is_empty() && t.amp.is_none() {
        // `lhs = a \overset{..}{=} b`: one row per member, aligned at the relations.
        let mut start = 0;
        let mut first = true;
        for &k in t.chain.iter().chain(std::iter::once(&row.len())) {
            let part = row[start..k].trim();
            let part = if first {
                format!(
                    "{} &{}",
                    row[..t.rel_start].trim_end(),
                    &row[t.rel_start..k]
                )
            } else {
                format!("& {part}")
            };
            fit_row(part.trim_end(), out, depth + 1);
            first = false;
            start = k;
        }
        return;
    }
    if let Some(rows) = matrix_entries(row, &t) {
        for r in rows {
            fit_row(&r, out, depth + 1);
        }
        return;
    }
    // A sum on the right of `=`, or (when that leaves rows too wide, as in
    // `I_1 \ddot q_1 + ... = u_1`) the whole row broken at its signs.
    let widest = |rows: &Option<Vec<String>>| {
        rows.as_ref().map_or(f64::INFINITY, |r| {
            r.iter().map(|x| width_em(x)).fold(0.0, f64::max)
        })
    };
    let mut best = break_sum(row, &t, false);
    if widest(&best) > LINE_EM {
        // Without its alignment point: the rows of the whole row align among
        // themselves.
        let bare = match t.amp {
            Some(a) => format!("{}{}", &row[..a], &row[a + 1..]),
            None => row.to_owned(),
        };
        let whole = break_sum(&bare, &top_level_from(&bare, true), true);
        if widest(&whole) < widest(&best) {
            best = whole;
        }
    }
    if best.is_none() && row.contains(AND) {
        best = break_list(row);
    }
    match best {
        Some(rows) => out.extend(rows),
        None => out.push(row.to_owned()),
    }
}

/// `lhs = \begin{pmatrix} .. \end{pmatrix}` (optionally ending in `,` or `.`) as the
/// rows `[lhs]_{ij} = entry` of its non-zero entries (all of them when every one is 0).
fn matrix_entries(row: &str, t: &TopLevel) -> Option<Vec<String>> {
    let eq = t.after_eq?;
    let rhs = row[eq..].trim();
    // The matrix is the last member of a chain `v = J \dot q = (..)`.
    let k = rhs.find("\\begin{pmatrix}")?;
    let before = &rhs[..k];
    let before_bare = before.replace("{}", "").replace('&', "");
    if !(before_bare.trim().is_empty() || before_bare.trim_end().ends_with('='))
        || before.matches('{').count() != before.matches('}').count()
    {
        return None;
    }
    let rhs = rhs[k..].trim_end_matches([',', '.']).trim_end();
    let body = rhs
        .strip_prefix("\\begin{pmatrix}")?
        .strip_suffix("\\end{pmatrix}")?;
    if body.contains("\\begin{") {
        return None;
    }
    let name = row[..t.rel_start].replace('&', "");
    let rel = if t.approx { "\\approx" } else { "=" };
    let name = name.trim();
    let cells: Vec<Vec<String>> = split_top(body, "\\\\")
        .into_iter()
        .map(|r| {
            split_top(&r, "&")
                .into_iter()
                .map(|c| c.trim().to_owned())
                .collect()
        })
        .collect();
    let column = cells.iter().all(|r| r.len() == 1);
    let mut rows = Vec::new();
    for (i, r) in cells.iter().enumerate() {
        for (j, e) in r.iter().enumerate() {
            if e == "0" {
                continue;
            }
            let index = if column {
                format!("{}", i + 1)
            } else {
                format!("{}{}", i + 1, j + 1)
            };
            rows.push(format!("\\left[{name}\\right]_{{{index}}} &{rel} {e}"));
        }
    }
    if rows.is_empty() {
        return None;
    }
    Some(rows)
}

/// The word joining the items of a list in math (`q_2 = 0 \text{ and } q_2 = \pi`).
const AND: &str = " \\text{ and } ";

/// A row listing items joined by [`AND`], as rows of as many items as fit, each
/// continuation starting with "and".
fn break_list(row: &str) -> Option<Vec<String>> {
    let items: Vec<&str> = row.split(AND).collect();
    let mut rows: Vec<String> = Vec::new();
    let mut cur = items[0].to_owned();
    for it in &items[1..] {
        let longer = format!("{cur}{AND}{it}");
        if width_em(&longer) <= LINE_EM {
            cur = longer;
        } else {
            rows.push(std::mem::take(&mut cur));
            cur = format!("\\quad \\text{{and }} {it}");
        }
    }
    rows.push(cur);
    (rows.len() > 1).then_some(rows)
}

/// Splits `s` at top-level (brace depth 0) occurrences of `sep`.
fn split_top(s: &str, sep: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let b = s.as_bytes();
    let mut depth = 0i32;
    let mut start = 0;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'\\' if s[i..].starts_with(sep) && depth == 0 => {
                parts.push(s[start..i].to_owned());
                i += sep.len();
                start = i;
                continue;
            }
            b'\\' => {
                i += 2;
                continue;
            }
            b'{' => depth += 1,
            b'}' => depth -= 1,
            c if depth == 0 && s[i..].starts_with(sep) && c == sep.as_bytes()[0] => {
                parts.push(s[start..i].to_owned());
                i += sep.len();
                start = i;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    parts.push(s[start..].to_owned());
    parts
}

/// Breaks `lhs = t_1 + t_2 + ...` into aligned rows at the signs found by
/// [`top_level`]; `None` when there is no sign to break at.
fn break_sum(row: &str, t: &TopLevel, whole: bool) -> Option<Vec<String>> {
    if t.signs.is_empty() {
        return None;
    }
    let eq = if whole { 0 } else { t.after_eq? };
    // The left column: up to the `&` if the row has one, else `lhs = {}`; nothing
    // when the whole row is broken.
    let (left, rhs_start) = match t.amp {
        _ if whole => ("& ".to_owned(), 0),
        Some(a) if a < eq => (format!("{} ", row[..eq].trim_end()), eq),
        Some(a) => (format!("{} ", row[..=a].trim_end()), a + 1),
        None => (format!("{} {{}} &", row[..eq].trim_end()), eq),
    };
    let left_w = width_em(&left);
    let cuts: Vec<&(usize, Vec<String>, usize)> =
        t.signs.iter().filter(|s| s.0 > rhs_start).collect();
    if cuts.is_empty() {
        return None;
    }
    // Pieces between cuts; piece k starts at cut k-1 (its sign) and carries the
    // `\left` openers still open there.
    let mut bounds = vec![rhs_start];
    bounds.extend(cuts.iter().map(|c| c.0));
    if whole && row.contains('&') {
        return None;
    }
    bounds.push(row.len());
    let n = bounds.len() - 1;
    let opens = |k: usize| -> &[String] {
        if k == 0 || k == n {
            &[]
        } else {
            &cuts[k - 1].1
        }
    };
    let depth_at = |k: usize| -> usize { cuts[k - 1].2 };
    let line = |from: usize, to: usize| -> String {
        let mut s = String::new();
        for _ in opens(from) {
            s.push_str("\\left. ");
        }
        s.push_str(row[bounds[from]..bounds[to]].trim());
        for _ in opens(to) {
            s.push_str(" \\right.");
        }
        s
    };
    let mut rows = Vec::new();
    let mut from = 0;
    while from < n {
        let avail = if from == 0 {
            LINE_EM - left_w
        } else {
            LINE_EM - left_w - 1.0
        };
        // Candidate ends: every cut after `from`, and the end of the row.
        let mut best: Option<usize> = None;
        let mut best_depth = usize::MAX;
        let mut furthest: Option<usize> = None;
        for to in from + 1..=n {
            let w = width_em(&line(from, to));
            if w > avail {
                break;
            }
            furthest = Some(to);
            let dep = if to == n { 0 } else { depth_at(to) };
            if dep <= best_depth {
                best = Some(to);
                best_depth = dep;
            }
        }
        let to = match (best, furthest) {
            (Some(b), Some(f)) => {
                let wb = width_em(&line(from, b));
                if wb >= 0.6 * avail { b } else { f }
            }
            _ => from + 1,
        };
        let text = line(from, to);
        if from == 0 {
            rows.push(format!("{left} {text}"));
        } else {
            rows.push(format!("& \\quad {text}"));
        }
        from = to;
    }
    (rows.len() > 1).then_some(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_grow_with_glyphs_and_scripts_are_smaller() {
        assert!(width_em("m") > width_em("a"));
        assert!(width_em("a + b") > width_em("a") + width_em("b") + 1.0);
        assert!((width_em("x_1^2") - width_em("x_1")).abs() < 1e-12);
        assert!(width_em("\\frac{a}{bcd}") < width_em("abcd"));
        let brace = "\\underbrace{x + y}_{\\text{a long label}}";
        assert!((width_em(brace) - width_em("\\text{a long label}") * 0.7).abs() < 1e-12);
        let m = "\\begin{pmatrix} a & b \\\\ c & dddd \\end{pmatrix}";
        assert!(width_em(m) > width_em("a dddd") && width_em(m) < width_em("ab cdddd") + 3.0);
        // A formula about 750 px wide in Chromium at 16 px (the rr_planar c_1 of
        // 1015 px measured before breaking) is estimated wider than the column.
        let c1 = "c_1 = -m_2 \\left(2 l_1 d_{c2} s_2 \\dot q_1 \\dot q_2 + l_1 d_{c2} s_2 \\dot q_2^2\\right) - m_3 \\left(2 l_1 l_2 s_2 \\dot q_1 \\dot q_2 + 2 l_1 d_{c3} s_{23} \\dot q_1 \\dot q_2 + l_1 l_2 s_2 \\dot q_2^2 + 2 l_1 d_{c3} s_{23} \\dot q_2 \\dot q_3\\right)";
        assert!(width_em(c1) > LINE_EM, "{}", width_em(c1));
    }

    #[test]
    fn long_sums_break_at_terms_and_join_back() {
        let terms: Vec<String> = (0..40).map(|i| format!("a_{{{i}}} b_{{{i}}}")).collect();
        let row = format!("x = {}", terms.join(" + "));
        let d = fit(&Display::tex(row.clone()));
        assert!(d.rows.len() > 1);
        assert!(display_width_em(&d) <= LINE_EM, "{d:?}");
        let joined = d
            .rows
            .iter()
            .map(|r| r.replace("x = {} & ", "").replace("& \\quad ", ""))
            .collect::<Vec<_>>()
            .join(" ");
        assert_eq!(joined, row.replace("x = ", ""));
    }

    #[test]
    fn a_long_factor_breaks_inside_its_parentheses() {
        let inner: Vec<String> = (0..30).map(|i| format!("a_{{{i}}} b")).collect();
        let row = format!("y = m_2 \\left({}\\right) + c", inner.join(" - "));
        let d = fit(&Display::tex(row));
        assert!(d.rows.len() > 1);
        assert!(display_width_em(&d) <= LINE_EM, "{d:?}");
        let lefts: usize = d.rows.iter().map(|r| r.matches("\\left").count()).sum();
        let rights: usize = d.rows.iter().map(|r| r.matches("\\right").count()).sum();
        assert_eq!(lefts, rights);
        for r in &d.rows {
            assert_eq!(
                r.matches("\\left").count(),
                r.matches("\\right").count(),
                "{r}"
            );
        }
    }

    #[test]
    fn wide_matrices_go_entry_by_entry_and_chains_split() {
        let e = "a_1 b_2 c_3 d_4 + a_5 b_6 c_7 d_8 + a_9 b_1 c_2 d_3 + a_4 b_5 c_6 d_7";
        let row = format!(
            "v = \\begin{{pmatrix}} {e} & 0 \\\\ {e} & {e} \\end{{pmatrix}}, \\qquad w = 1"
        );
        let d = fit(&Display::tex(row));
        assert_eq!(d.rows.len(), 4, "{d:?}");
        assert!(d.rows[0].starts_with("\\left[v\\right]_{11} &= a_1"));
        assert_eq!(d.rows[3], "w = 1");
    }

    #[test]
    fn a_long_left_side_breaks_too() {
        let terms: Vec<String> = (0..30).map(|i| format!("m_{{{i}}} \\ddot q_1")).collect();
        let row = format!("{} = u_1", terms.join(" + "));
        let d = fit(&Display::tex(row));
        assert!(d.rows.len() > 1, "{d:?}");
        assert!(d.rows.iter().all(|r| width_em(r) <= LINE_EM), "{d:?}");
        assert!(d.rows.last().unwrap().ends_with("= u_1"));
    }

    #[test]
    fn what_fits_is_left_alone() {
        let d = Display::tex("x = a + b");
        assert_eq!(fit(&d).rows, ["x = a + b"]);
    }
}
