//! Printing: plain text (read back by [`parse`](super::parse)) and LaTeX in the
//! course notes' notation.
//!
//! Printing goes through a *display form*: the terms of the normal form with
//! names resolved, optionally with angle sums recombined (`c_1 c_2 − s_1 s_2` →
//! `c_{12}`) and terms collected by masses and inertias. The display form only
//! changes looks: [`Expr::to_display_text`] prints it in the plain syntax, and
//! the test suite checks that it parses back to the same value.

use std::cmp::Ordering;
use std::collections::BTreeMap;
use std::sync::Arc;

use super::Expr;
use super::atom::{self, Kind, f_atom, f_exp, kind};
use super::coeff::Coeff;

#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum DAtom {
    Param(Arc<str>),
    Q(u32),
    /// cos of the sum of the listed joint angles (sorted).
    Cos(Vec<u32>),
    Sin(Vec<u32>),
    Qd(u32),
    Qdd(u32),
}

fn is_mass(name: &str) -> bool {
    name == "m"
        || name.starts_with("m_")
        || (name.len() > 1
            && name.starts_with('m')
            && name[1..].bytes().all(|b| b.is_ascii_digit()))
}

fn is_inertia(name: &str) -> bool {
    name.starts_with('I')
}

/// The first run of digits in a name (the link it belongs to), for ordering
/// (`u64::MAX` when there is none or it overflows). No allocation: this runs in
/// every comparison of display atoms.
fn link_of(name: &str) -> u64 {
    let b = name.as_bytes();
    let Some(start) = b.iter().position(|c| c.is_ascii_digit()) else {
        return u64::MAX;
    };
    let mut v: u64 = 0;
    for &c in b[start..].iter().take_while(|c| c.is_ascii_digit()) {
        match v
            .checked_mul(10)
            .and_then(|x| x.checked_add(u64::from(c - b'0')))
        {
            Some(x) => v = x,
            None => return u64::MAX,
        }
    }
    v
}

impl DAtom {
    /// Display order: masses and inertias (by link, inertia first), other
    /// parameters (by link, then name), q, cos/sin, q̇, q̈ (by joint).
    fn key(&self) -> (u8, u64, u8, &str, &[u32]) {
        match self {
            DAtom::Param(n) => {
                let (rank, sub) = if is_inertia(n) {
                    (0, 0)
                } else if is_mass(n) {
                    (0, 1)
                } else {
                    (1, 0)
                };
                (rank, link_of(n), sub, n, &[])
            }
            DAtom::Q(i) => (2, *i as u64, 0, "", &[]),
            DAtom::Cos(v) => (3, 0, 0, "", v),
            DAtom::Sin(v) => (3, 0, 1, "", v),
            DAtom::Qd(i) => (4, *i as u64, 0, "", &[]),
            DAtom::Qdd(i) => (5, *i as u64, 0, "", &[]),
        }
    }

    fn is_collected(&self) -> bool {
        matches!(self, DAtom::Param(n) if is_mass(n) || is_inertia(n))
    }
}

/// Masses and inertias: the factors terms are collected by.
pub(super) fn is_collected(a: &DAtom) -> bool {
    a.is_collected()
}

impl Ord for DAtom {
    fn cmp(&self, other: &Self) -> Ordering {
        let (a, b) = (self.key(), other.key());
        (a.0, a.1, a.2, a.4, a.3).cmp(&(b.0, b.1, b.2, b.4, b.3))
    }
}

impl PartialOrd for DAtom {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct DFactor {
    pub(super) atom: DAtom,
    pub(super) exp: u32,
}

/// By atom, then higher powers first.
impl Ord for DFactor {
    fn cmp(&self, other: &Self) -> Ordering {
        self.atom.cmp(&other.atom).then(other.exp.cmp(&self.exp))
    }
}

impl PartialOrd for DFactor {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[derive(Clone, Debug)]
struct DTerm {
    coeff: Coeff,
    factors: Vec<DFactor>,
}

/// Order of factor lists: lexicographic, with the empty list (a constant) last.
fn cmp_factors(a: &[DFactor], b: &[DFactor]) -> Ordering {
    match (a.is_empty(), b.is_empty()) {
        (true, true) => Ordering::Equal,
        (true, false) => Ordering::Greater,
        (false, true) => Ordering::Less,
        _ => a.cmp(b),
    }
}

struct DGroup {
    /// Collected mass/inertia factors (empty: not collected).
    key: Vec<DFactor>,
    terms: Vec<DTerm>,
}

fn display_terms(e: &Expr) -> Vec<DTerm> {
    // In a basis with absolute angles, `cos φ_j` is the cosine of the sum of the
    // joint angles of its block up to j, which is how the printers read a joint list.
    let bl = super::basis::blocks(e.basis);
    let angle = |i: u32| -> Vec<u32> { (super::basis::start_in(&bl, i)..=i).collect() };
    e.iter()
        .map(|(m, c)| {
            let mut factors: Vec<DFactor> = m
                .factors()
                .iter()
                .map(|&f| {
                    let a = f_atom(f);
                    let i = atom::index(a);
                    let atom = match kind(a) {
                        Kind::Param => DAtom::Param(atom::param_name(a)),
                        Kind::Q => DAtom::Q(i),
                        Kind::Cos => DAtom::Cos(angle(i)),
                        Kind::Sin => DAtom::Sin(angle(i)),
                        Kind::Qd => DAtom::Qd(i),
                        Kind::Qdd => DAtom::Qdd(i),
                    };
                    DFactor {
                        atom,
                        exp: f_exp(f),
                    }
                })
                .collect();
            factors.sort();
            DTerm {
                coeff: c.clone(),
                factors,
            }
        })
        .collect()
}

fn sort_terms(terms: &mut [DTerm]) {
    terms.sort_by(|a, b| cmp_factors(&a.factors, &b.factors));
}

/// For a term and a joint set `s`: the mask of sines and the remaining factors,
/// if the term has exactly one of `cos q_j`, `sin q_j` (exponent 1) for each `j ∈ s`.
fn split_pattern(t: &DTerm, s: &[u32]) -> Option<(usize, Vec<DFactor>)> {
    let mut mask = 0usize;
    let mut seen = 0usize;
    let mut rest = Vec::with_capacity(t.factors.len());
    for f in &t.factors {
        let (j, is_sin) = match &f.atom {
            DAtom::Cos(v) if v.len() == 1 => (v[0], false),
            DAtom::Sin(v) if v.len() == 1 => (v[0], true),
            _ => {
                rest.push(f.clone());
                continue;
            }
        };
        match s.iter().position(|&x| x == j) {
            Some(k) => {
                if f.exp != 1 || seen & (1 << k) != 0 {
                    return None;
                }
                seen |= 1 << k;
                if is_sin {
                    mask |= 1 << k;
                }
            }
            None => rest.push(f.clone()),
        }
    }
    (seen == (1 << s.len()) - 1).then_some((mask, rest))
}

/// Replaces the expansions of `cos(Σ_{j∈S} q_j)` and `sin(Σ_{j∈S} q_j)` (times a
/// common factor) by single factors, for ranges `S` of consecutive joints,
/// longest first. Each replacement removes `2^(|S|−1) − 1` terms.
fn recombine(mut terms: Vec<DTerm>) -> Vec<DTerm> {
    let mut joints: Vec<u32> = terms
        .iter()
        .flat_map(|t| t.factors.iter())
        .filter_map(|f| match &f.atom {
            DAtom::Cos(v) | DAtom::Sin(v) if v.len() == 1 => Some(v[0]),
            _ => None,
        })
        .collect();
    joints.sort_unstable();
    joints.dedup();
    // Maximal runs of consecutive joint indices.
    let mut runs: Vec<Vec<u32>> = Vec::new();
    for &j in &joints {
        match runs.last_mut() {
            Some(r) if *r.last().unwrap_or(&0) + 1 == j => r.push(j),
            _ => runs.push(vec![j]),
        }
    }
    let longest = runs.iter().map(|r| r.len()).max().unwrap_or(0).min(8);
    for len in (2..=longest).rev() {
        for run in &runs {
            for s in run.windows(len) {
                terms = recombine_set(terms, s);
            }
        }
    }
    terms
}

fn recombine_set(terms: Vec<DTerm>, s: &[u32]) -> Vec<DTerm> {
    let k = s.len();
    let mut groups: BTreeMap<Vec<DFactor>, BTreeMap<usize, usize>> = BTreeMap::new();
    for (idx, t) in terms.iter().enumerate() {
        if let Some((mask, rest)) = split_pattern(t, s) {
            groups.entry(rest).or_default().insert(mask, idx);
        }
    }
    let mut removed = vec![false; terms.len()];
    let mut added = Vec::new();
    for (rest, masks) in groups {
        for want_sin in [false, true] {
            // cos(Σ) = Σ_{|T| even} (−1)^{|T|/2} Π_T s Π_rest c; sin(Σ): |T| odd, (−1)^{(|T|−1)/2}.
            let parity = usize::from(want_sin);
            let pattern: Vec<(usize, bool)> = (0..1usize << k)
                .filter(|m| m.count_ones() as usize % 2 == parity)
                .map(|m| (m, (m.count_ones() as usize / 2) % 2 == 1))
                .collect();
            let Some(&first) = masks.get(&pattern[0].0) else {
                continue;
            };
            let alpha = if pattern[0].1 {
                terms[first].coeff.neg()
            } else {
                terms[first].coeff.clone()
            };
            let ok = pattern.iter().all(|&(m, neg)| {
                masks.get(&m).is_some_and(|&i| {
                    let want = if neg { alpha.neg() } else { alpha.clone() };
                    !removed[i] && terms[i].coeff == want
                })
            });
            if !ok {
                continue;
            }
            for &(m, _) in &pattern {
                removed[masks[&m]] = true;
            }
            let mut factors = rest.clone();
            let a = if want_sin {
                DAtom::Sin(s.to_vec())
            } else {
                DAtom::Cos(s.to_vec())
            };
            factors.push(DFactor { atom: a, exp: 1 });
            factors.sort();
            added.push(DTerm {
                coeff: alpha,
                factors,
            });
        }
    }
    let mut out: Vec<DTerm> = terms
        .into_iter()
        .zip(removed)
        .filter(|(_, r)| !r)
        .map(|(t, _)| t)
        .collect();
    out.extend(added);
    out
}

/// Groups terms by their mass/inertia factors, in display order.
fn collect(terms: Vec<DTerm>) -> Vec<DGroup> {
    let mut groups: Vec<DGroup> = Vec::new();
    let mut map: BTreeMap<Vec<DFactor>, Vec<DTerm>> = BTreeMap::new();
    for t in terms {
        let (key, rest): (Vec<DFactor>, Vec<DFactor>) =
            t.factors.into_iter().partition(|f| f.atom.is_collected());
        map.entry(key).or_default().push(DTerm {
            coeff: t.coeff,
            factors: rest,
        });
    }
    for (key, mut terms) in map {
        sort_terms(&mut terms);
        if key.is_empty() || terms.len() == 1 {
            // Nothing to collect: print the terms flat.
            for mut t in terms {
                t.factors.extend(key.iter().cloned());
                t.factors.sort();
                groups.push(DGroup {
                    key: Vec::new(),
                    terms: vec![t],
                });
            }
        } else {
            groups.push(DGroup { key, terms });
        }
    }
    let sort_key = |g: &DGroup| {
        if g.key.is_empty() {
            g.terms[0].factors.clone()
        } else {
            g.key.clone()
        }
    };
    groups.sort_by(|a, b| cmp_factors(&sort_key(a), &sort_key(b)));
    groups
}

/// The two output syntaxes.
pub(super) trait Syntax {
    fn atom(&self, a: &DAtom) -> String;
    fn power(&self, base: String, exp: u32) -> String;
    fn times(&self) -> &'static str;
    fn fraction(&self, n: &str, d: &str) -> String;
    fn group(&self, key: String, inner: String) -> String;
    /// `(inner)`, sized to its content in LaTeX.
    fn paren(&self, inner: String) -> String;
    /// How coefficients print ([`super::round::coeff_str`]).
    fn coefficients(&self) -> crate::number::Coefficients {
        crate::number::Coefficients::Exact
    }
    /// Whether the factor `a` goes after the other factors of a product: a named
    /// angle prints `\cos \theta`, and `d \cos \theta \dot{\theta}` would read as
    /// the cosine of θθ̇, so textbooks write `d \dot{\theta} \cos \theta`.
    fn goes_last(&self, _a: &DAtom) -> bool {
        false
    }
    /// Told that a coefficient was printed rounded.
    fn rounded(&self) {}
    /// Told that the text printed so far is dropped and printing starts again (a
    /// display form that failed its check gives way to the plain form).
    fn restart(&self) {}
}

pub(super) struct Text;
pub(super) struct Latex;

fn joint_list(v: &[u32], sep: &str) -> String {
    v.iter()
        .map(|j| j.to_string())
        .collect::<Vec<_>>()
        .join(sep)
}

impl Syntax for Text {
    fn atom(&self, a: &DAtom) -> String {
        match a {
            DAtom::Param(n) => n.to_string(),
            DAtom::Q(i) => format!("q{i}"),
            DAtom::Cos(v) => format!("cos(q{})", joint_list(v, "+q")),
            DAtom::Sin(v) => format!("sin(q{})", joint_list(v, "+q")),
            DAtom::Qd(i) => format!("qd{i}"),
            DAtom::Qdd(i) => format!("qdd{i}"),
        }
    }
    fn power(&self, base: String, exp: u32) -> String {
        format!("{base}^{exp}")
    }
    fn times(&self) -> &'static str {
        "*"
    }
    fn fraction(&self, n: &str, d: &str) -> String {
        format!("{n}/{d}")
    }
    fn group(&self, key: String, inner: String) -> String {
        format!("{key}*({inner})")
    }
    fn paren(&self, inner: String) -> String {
        format!("({inner})")
    }
}

fn sub(s: &str) -> String {
    if s.chars().count() == 1 {
        format!("_{s}")
    } else {
        format!("_{{{s}}}")
    }
}

/// `I_c2zz` → `I_{c2,zz}`, `d_c2` → `d_{c2}`, `m2` → `m_2`, `n_r` → `n_r`, `theta` → `\theta`.
pub(crate) fn latex_param(name: &str) -> String {
    let (base, subscript) = match name.find('_') {
        Some(k) if k > 0 => (&name[..k], &name[k + 1..]),
        _ => {
            let k = name
                .find(|c: char| !c.is_ascii_alphabetic())
                .unwrap_or(name.len());
            (&name[..k], &name[k..])
        }
    };
    let base = if base.is_empty() {
        return format!("\\mathit{{{}}}", name.replace('_', "\\_"));
    } else if super::notation::GREEK.contains(&base) {
        format!("\\{base}")
    } else if base.len() == 1 {
        base.to_string()
    } else {
        format!("\\mathrm{{{base}}}")
    };
    let parts: Vec<String> = subscript
        .split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            // letters, digits, letters: "c2zz" → "c2,zz"
            let a = p.find(|c: char| c.is_ascii_digit());
            match a {
                Some(a) => {
                    let b = p[a..].find(|c: char| !c.is_ascii_digit()).map(|b| a + b);
                    match b {
                        Some(b) => format!("{},{}", &p[..b], &p[b..]),
                        None => p.to_string(),
                    }
                }
                None => p.to_string(),
            }
        })
        .collect();
    if parts.is_empty() {
        base
    } else {
        format!("{base}{}", sub(&parts.join(",")))
    }
}

fn joint_sub(v: &[u32]) -> String {
    if v.iter().all(|&j| j < 10) {
        sub(&joint_list(v, ""))
    } else {
        sub(&joint_list(v, ","))
    }
}

/// [`Latex`] with named joint variables.
pub(super) struct NamedLatex<'a> {
    pub(super) names: &'a [Option<String>],
}

impl NamedLatex<'_> {
    fn name(&self, v: &[u32]) -> Option<&str> {
        match v {
            [i] => self.names.get(*i as usize - 1).and_then(|n| n.as_deref()),
            _ => None,
        }
    }
}

impl Syntax for NamedLatex<'_> {
    fn goes_last(&self, a: &DAtom) -> bool {
        matches!(a, DAtom::Cos(v) | DAtom::Sin(v) if self.name(v).is_some())
    }
    fn atom(&self, a: &DAtom) -> String {
        match a {
            DAtom::Q(i) => match self.name(&[*i]) {
                Some(n) => n.to_owned(),
                None => Latex.atom(a),
            },
            DAtom::Cos(v) => match self.name(v) {
                Some(n) => format!("\\cos {n}"),
                None => Latex.atom(a),
            },
            DAtom::Sin(v) => match self.name(v) {
                Some(n) => format!("\\sin {n}"),
                None => Latex.atom(a),
            },
            DAtom::Qd(i) => match self.name(&[*i]) {
                Some(n) => format!("\\dot{{{n}}}"),
                None => Latex.atom(a),
            },
            DAtom::Qdd(i) => match self.name(&[*i]) {
                Some(n) => format!("\\ddot{{{n}}}"),
                None => Latex.atom(a),
            },
            DAtom::Param(_) => Latex.atom(a),
        }
    }
    fn power(&self, base: String, exp: u32) -> String {
        // `\cos^2 \theta`, not `\cos \theta^2`.
        for f in ["\\cos ", "\\sin "] {
            if let Some(arg) = base.strip_prefix(f) {
                return format!("{}^{{{exp}}} {arg}", f.trim_end());
            }
        }
        Latex.power(base, exp)
    }
    fn times(&self) -> &'static str {
        Latex.times()
    }
    fn fraction(&self, n: &str, d: &str) -> String {
        Latex.fraction(n, d)
    }
    fn group(&self, key: String, inner: String) -> String {
        Latex.group(key, inner)
    }
    fn paren(&self, inner: String) -> String {
        Latex.paren(inner)
    }
}

impl Syntax for Latex {
    fn atom(&self, a: &DAtom) -> String {
        match a {
            DAtom::Param(n) => latex_param(n),
            DAtom::Q(i) => format!("q{}", joint_sub(&[*i])),
            DAtom::Cos(v) => format!("c{}", joint_sub(v)),
            DAtom::Sin(v) => format!("s{}", joint_sub(v)),
            DAtom::Qd(i) => format!("\\dot q{}", joint_sub(&[*i])),
            DAtom::Qdd(i) => format!("\\ddot q{}", joint_sub(&[*i])),
        }
    }
    fn power(&self, base: String, exp: u32) -> String {
        let e = exp.to_string();
        if e.len() == 1 {
            format!("{base}^{e}")
        } else {
            format!("{base}^{{{e}}}")
        }
    }
    fn times(&self) -> &'static str {
        " "
    }
    fn fraction(&self, n: &str, d: &str) -> String {
        format!("\\frac{{{n}}}{{{d}}}")
    }
    fn group(&self, key: String, inner: String) -> String {
        format!("{key} \\left({inner}\\right)")
    }
    fn paren(&self, inner: String) -> String {
        format!("\\left({inner}\\right)")
    }
}

fn factors_str<S: Syntax>(syn: &S, fs: &[DFactor]) -> String {
    let mut fs: Vec<&DFactor> = fs.iter().collect();
    fs.sort_by_key(|f| syn.goes_last(&f.atom));
    fs.iter()
        .map(|f| {
            let a = syn.atom(&f.atom);
            if f.exp == 1 { a } else { syn.power(a, f.exp) }
        })
        .collect::<Vec<_>>()
        .join(syn.times())
}

/// A term without its sign.
fn term_str<S: Syntax>(syn: &S, t: &DTerm) -> String {
    let c = t.coeff.abs();
    let coeff = super::round::coeff_str(syn, &c);
    if t.factors.is_empty() {
        coeff
    } else if c.is_one() {
        factors_str(syn, &t.factors)
    } else {
        format!("{coeff}{}{}", syn.times(), factors_str(syn, &t.factors))
    }
}

/// Joins signed pieces: `a - b + c`, with a leading `-` when the first is negative;
/// gives up (`None`) as soon as the text is longer than `max_len` bytes, so the pieces
/// after that point are never formatted.
fn join_signed_within(
    pieces: impl IntoIterator<Item = (bool, String)>,
    max_len: usize,
) -> Option<String> {
    let mut out = String::new();
    for (k, (neg, s)) in pieces.into_iter().enumerate() {
        match (k, neg) {
            (0, true) => out.push('-'),
            (0, false) => {}
            (_, true) => out.push_str(" - "),
            (_, false) => out.push_str(" + "),
        }
        out.push_str(&s);
        if out.len() > max_len {
            return None;
        }
    }
    Some(if out.is_empty() { "0".to_string() } else { out })
}

fn sum_str<S: Syntax>(syn: &S, terms: &[DTerm], flip: bool) -> String {
    sum_str_within(syn, terms, flip, usize::MAX).unwrap_or_default()
}

/// [`sum_str`], or `None` once the text is longer than `max_len` bytes.
fn sum_str_within<S: Syntax>(
    syn: &S,
    terms: &[DTerm],
    flip: bool,
    max_len: usize,
) -> Option<String> {
    join_signed_within(
        terms
            .iter()
            .map(|t| (t.coeff.is_negative() != flip, term_str(syn, t))),
        max_len,
    )
}

fn render<S: Syntax>(syn: &S, groups: &[DGroup]) -> String {
    render_within(syn, groups, usize::MAX).unwrap_or_default()
}

/// [`render`], or `None` once the text is longer than `max_len` bytes.
fn render_within<S: Syntax>(syn: &S, groups: &[DGroup], max_len: usize) -> Option<String> {
    // Each group's inner sum is printed with what is left of the budget, so a group
    // of thousands of terms past the limit is not printed in full first.
    let mut used = 0usize;
    let mut pieces = Vec::with_capacity(groups.len());
    for g in groups {
        let left = max_len.saturating_sub(used);
        let piece = if g.key.is_empty() {
            let t = &g.terms[0];
            (t.coeff.is_negative(), term_str(syn, t))
        } else {
            let neg = g.terms.iter().all(|t| t.coeff.is_negative());
            let inner = sum_str_within(syn, &g.terms, neg, left)?;
            (neg, syn.group(factors_str(syn, &g.key), inner))
        };
        // The joined text has every piece and a sign between any two.
        used = used.saturating_add(piece.1.len() + 1);
        if used > max_len.saturating_add(1) {
            return None;
        }
        pieces.push(piece);
    }
    join_signed_within(pieces, max_len)
}

fn display_groups(e: &Expr) -> Vec<DGroup> {
    collect(plain_terms(e))
}

/// The terms of the plain form, before they are collected into groups.
fn plain_terms(e: &Expr) -> Vec<DTerm> {
    plain_terms_given(e, may_recombine(e))
}

/// Whether recombination can change the terms of `e`: only in the default basis
/// (recombination reads sums off products of single-joint atoms; the atoms of absolute
/// angles are printed as they are), and only with a mergeable pair ([`any_pair_merges`]).
fn may_recombine(e: &Expr) -> bool {
    e.basis == 0 && any_pair_merges(e)
}

/// [`plain_terms`], with [`may_recombine`] of `e` already known.
fn plain_terms_given(e: &Expr, merges: bool) -> Vec<DTerm> {
    if merges {
        recombine(display_terms(e))
    } else {
        display_terms(e)
    }
}

/// Whether [`recombine`] can merge anything in `e` (in the default basis), decided on
/// the packed monomials, without building display terms. A merge over a run `S` of
/// `k ≥ 3` consecutive joints with last joint `j` contains, among its terms with
/// `cos q_j`, a merge over `S ∖ {j}` (`cos(A + q_j) = cos A cos q_j − sin A sin q_j`,
/// `sin(A + q_j) = sin A cos q_j + cos A sin q_j`), with the same coefficient. So by
/// induction every merge contains one over two consecutive joints `i, i + 1`:
/// `α c_i c_{i+1} − α s_i s_{i+1}` or `α s_i c_{i+1} + α c_i s_{i+1}` times the same rest.
/// When no such pair exists in `e`, recombination returns the terms unchanged.
fn any_pair_merges(e: &Expr) -> bool {
    pair_merges(e, true)
}

/// [`any_pair_merges`]; with `sines` false it knows only the cosine pattern (a
/// deliberately wrong pre-check for the tests).
fn pair_merges(e: &Expr, sines: bool) -> bool {
    // (i, hash of the rest) → the coefficient of each pattern (bit 0: sin q_i, bit 1:
    // sin q_{i+1}). The rest is keyed by its additive hash (the monomial's hash minus
    // the two factors). Colliding rests are answered with `true` (a slot written twice)
    // or may report a merge that is not there; either way the full recombination then
    // runs and decides, so the printed form never depends on a collision.
    let mut slots: std::collections::HashMap<(u32, u64), [Option<&Coeff>; 4]> =
        std::collections::HashMap::new();
    // (joint, atom, is sine, exponent) of the trigonometric factors of a term.
    let mut trig: Vec<(u32, atom::Atom, bool, u32)> = Vec::new();
    for (m, c) in e.iter() {
        trig.clear();
        for &f in m.factors() {
            let a = f_atom(f);
            if matches!(kind(a), Kind::Cos | Kind::Sin) {
                trig.push((atom::index(a), a, kind(a) == Kind::Sin, f_exp(f)));
            }
        }
        trig.sort_unstable();
        // A joint takes part when it has exactly one trigonometric factor, of degree 1.
        let single = |k: usize| {
            let j = trig[k].0;
            trig[k].3 == 1
                && (k == 0 || trig[k - 1].0 != j)
                && trig.get(k + 1).is_none_or(|t| t.0 != j)
        };
        for k in 1..trig.len() {
            let (x, y) = (trig[k - 1], trig[k]);
            if x.0 + 1 != y.0 || !single(k - 1) || !single(k) {
                continue;
            }
            let rest = m
                .hash
                .wrapping_sub(atom::weight(x.1))
                .wrapping_sub(atom::weight(y.1));
            let mask = usize::from(x.2) | usize::from(y.2) << 1;
            let slot = &mut slots.entry((x.0, rest)).or_default()[mask];
            if slot.is_some() {
                // Two terms of a normal form never share a monomial: the rests collide,
                // and only the full recombination can tell.
                return true;
            }
            *slot = Some(c);
        }
    }
    slots.values().any(|s| {
        // α c_i c_{i+1} − α s_i s_{i+1} = α c_{i,i+1}; α s_i c_{i+1} + α c_i s_{i+1} = α s_{i,i+1}.
        matches!((s[0], s[3]), (Some(cc), Some(ss)) if *ss == cc.neg())
            || (sines && matches!((s[1], s[2]), (Some(sc), Some(cs)) if sc == cs))
    })
}

/// Values in a basis of absolute angles print through the default basis when that
/// has at most this many terms before cancellation, so that small models print the
/// same in every basis; larger ones print their absolute angles (`c_{123}`) as atoms.
pub(super) const PRINT_REBASE_LIMIT: u128 = 512;

/// `e` in the form the printers use (see [`PRINT_REBASE_LIMIT`]).
pub(super) fn printable(e: &Expr) -> std::borrow::Cow<'_, Expr> {
    if e.basis == 0 {
        return std::borrow::Cow::Borrowed(e);
    }
    match e.in_joint_angles_within(PRINT_REBASE_LIMIT) {
        Some(x) => std::borrow::Cow::Owned(x),
        None => std::borrow::Cow::Borrowed(e),
    }
}

/// The plain display form (no display pass) of `e` in `syn`.
pub(super) fn render_plain<S: Syntax>(syn: &S, e: &Expr) -> String {
    render(syn, &display_groups(&printable(e)))
}

/// A lower bound on the number of terms of the plain form of `e`, known before the
/// (costly) recombination of angle sums, from two facts about [`recombine`]:
/// - it merges only terms that agree in every factor but the single-joint cosines and
///   sines, so at least one term is left per distinct non-trigonometric part;
/// - a merge over the joints `S` turns `2^(|S|−1)` terms into one, and the joint sets
///   merged into one final term are disjoint, so a final term stands for at most
///   `2^(J−1)` terms of `e`, with `J` the joints that have a cosine or sine in `e`.
///
/// In a basis of absolute angles nothing is recombined: every term stays.
fn least_plain_terms(e: &Expr) -> usize {
    let n = e.n_terms();
    if e.basis != 0 {
        return n;
    }
    let mut joints = std::collections::BTreeSet::new();
    let parts: std::collections::HashSet<Vec<atom::Factor>> = e
        .iter()
        .map(|(m, _)| {
            m.factors()
                .iter()
                .copied()
                .filter(|&f| {
                    let a = f_atom(f);
                    let trig = matches!(kind(a), Kind::Cos | Kind::Sin);
                    if trig {
                        joints.insert(atom::index(a));
                    }
                    !trig
                })
                .collect()
        })
        .collect();
    let per_term = 1usize << joints.len().saturating_sub(1).min(62);
    parts.len().max(n.div_ceil(per_term))
}

/// [`render_plain`], or `None` once the text is longer than `max_len` bytes (known
/// early when even the fewest terms it can have, [`least_plain_terms`], are too many).
pub(super) fn render_plain_within<S: Syntax>(syn: &S, e: &Expr, max_len: usize) -> Option<String> {
    let e = printable(e);
    // Without a mergeable pair nothing recombines: the plain form has every term.
    let merges = may_recombine(&e);
    let least = if merges {
        least_plain_terms(&e)
    } else {
        e.n_terms()
    };
    if least.saturating_mul(4).saturating_sub(3) > max_len {
        return None;
    }
    let terms = plain_terms_given(&e, merges);
    // Collecting does not merge terms: each prints as at least one character, and
    // any two are separated by ` + ` or ` - `, so the text has at least 4n − 3 bytes
    // (a value of thousands of terms is known to be too long without collecting it).
    if terms.len().saturating_mul(4).saturating_sub(3) > max_len {
        return None;
    }
    render_within(syn, &collect(terms), max_len)
}

impl Expr {
    /// The normal form in the plain-text syntax read by [`parse`](super::parse),
    /// e.g. `-m2*d_c2*sin(q2)`, `1/2*I_c2zz*qd2^2`; terms in a deterministic order.
    pub fn to_text(&self) -> String {
        let e = printable(self);
        let mut terms = display_terms(&e);
        sort_terms(&mut terms);
        sum_str(&Text, &terms, false)
    }

    /// The display form (angle sums recombined, terms collected by masses and
    /// inertias) in the plain-text syntax, e.g. `l1*cos(q1) + l2*cos(q1+q2)`.
    /// It parses back to the same value: [`Expr::print`] in [`Syntax::Text`](super::Syntax).
    pub fn to_display_text(&self) -> String {
        self.printed(super::Syntax::Text, &super::Notation::exact())
            .text
    }

    /// LaTeX in the course notes' notation: `c_2`, `s_{12}`, `m_2`, `d_{c2}`,
    /// `I_{c2,zz}`, `\dot q_2`, with angle sums recombined where that shortens the
    /// expression and terms collected by masses and inertias.
    pub fn to_latex(&self) -> String {
        self.printed(super::Syntax::Latex, &super::Notation::exact())
            .text
    }
}

#[cfg(test)]
mod tests {
    use super::{
        any_pair_merges, display_terms, latex_param, least_plain_terms, pair_merges, recombine,
    };
    use crate::symbolic::{Expr, parse};

    /// Sums of up to three signed pieces from a list of expanded angle sums, products
    /// and lone factors over four joints, with the number of them where recombination
    /// changes the terms but `precheck` said it could not, and where `precheck` says no.
    fn precheck_misses(precheck: fn(&Expr) -> bool) -> (usize, usize, usize) {
        let pieces = [
            "cos(q1+q2)",
            "sin(q2+q3)",
            "m1*cos(q1+q2+q3)",
            "m1*sin(q1+q2+q3+q4)",
            "sin(q1)*cos(q2)",
            "l1*cos(q1)*cos(q2)",
            "l1*sin(q1)*sin(q2)",
            "cos(q1)*sin(q3)",
            "cos(q2+q3)*qd1",
            "sin(q1)^2*cos(q2)",
        ];
        let parsed: Vec<Expr> = pieces.iter().map(|p| parse(p).unwrap()).collect();
        let (mut missed, mut merged, mut said_no) = (0, 0, 0);
        let n = parsed.len();
        for a in 0..n {
            for b in a..=n {
                for c in b..=n {
                    for signs in 0..8u32 {
                        let mut e = Expr::zero();
                        for (k, &i) in [a, b, c].iter().enumerate() {
                            if i == n {
                                continue;
                            }
                            if signs & (1 << k) != 0 {
                                e -= &parsed[i];
                            } else {
                                e += &parsed[i];
                            }
                        }
                        let terms = display_terms(&e);
                        let changed = recombine(terms.clone()).len() != terms.len();
                        let may = precheck(&e);
                        missed += usize::from(changed && !may);
                        merged += usize::from(changed);
                        said_no += usize::from(!may);
                    }
                }
            }
        }
        (missed, merged, said_no)
    }

    /// Every case where recombination changes the terms is one where the pair
    /// pre-check said it could, so skipping recombination when it says no never changes
    /// a printed form; and it does say no, often.
    #[test]
    fn recombination_needs_a_mergeable_pair() {
        let (missed, merged, said_no) = precheck_misses(any_pair_merges);
        assert_eq!(missed, 0);
        assert!(merged > 100 && said_no > 100, "{merged} {said_no}");
        let neither = parse("m1*cos(q1)*cos(q2) + m1*sin(q1)*sin(q2)").unwrap();
        assert!(
            !any_pair_merges(&neither),
            "c1 c2 + s1 s2 is cos(q1 - q2), not a sum"
        );
        // Recombination merges only consecutive joints, each with one factor of degree 1.
        for text in [
            "m1*cos(q1)*cos(q3) - m1*sin(q1)*sin(q3)",
            "m1*cos(q1)^2*cos(q2) - m1*cos(q1)*sin(q1)*sin(q2)",
        ] {
            let e = parse(text).unwrap();
            let terms = display_terms(&e);
            assert_eq!(recombine(terms.clone()).len(), terms.len(), "{text}");
            assert!(!any_pair_merges(&e), "{text}");
        }
        assert!(any_pair_merges(
            &parse("m1*cos(q1)*cos(q2) - m1*sin(q1)*sin(q2)").unwrap()
        ));
    }

    /// A pre-check that knows only the cosine pattern misses the sums with
    /// `sin(q_i + q_{i+1})`: the comparison above catches it.
    #[test]
    fn a_precheck_without_the_sine_pattern_is_caught() {
        let (missed, _, _) = precheck_misses(|e| pair_merges(e, false));
        assert!(missed > 0);
    }

    /// The lower bound on the terms of the plain form, worked out by hand: m1 c_12
    /// expands to two terms over two joints and recombines into one; m1 c1 + l1 s2 has
    /// two non-trigonometric parts, so at least two terms; four terms with four
    /// different non-trigonometric parts (m1, l1, d1 and 1) keep all four.
    #[test]
    fn least_plain_terms_is_a_lower_bound_met_by_hand_cases() {
        for (text, least) in [
            ("m1*cos(q1+q2)", 1),
            ("m1*cos(q1) + l1*sin(q2)", 2),
            ("m1*cos(q1) + l1*cos(q1)^2 + d1*sin(q1) + a1", 4),
        ] {
            let e = parse(text).unwrap();
            assert_eq!(least_plain_terms(&e), least, "{text}");
            assert_eq!(recombine(display_terms(&e)).len(), least, "{text}");
        }
    }

    #[test]
    fn parameter_names() {
        assert_eq!(latex_param("I_c2zz"), "I_{c2,zz}");
        assert_eq!(latex_param("d_c2"), "d_{c2}");
        assert_eq!(latex_param("m2"), "m_2");
        assert_eq!(latex_param("g0"), "g_0");
        assert_eq!(latex_param("n_r"), "n_r");
        assert_eq!(latex_param("theta"), "\\theta");
        assert_eq!(latex_param("theta12"), "\\theta_{12}");
        assert_eq!(latex_param("mass"), "\\mathrm{mass}");
        // The base is everything before the first underscore.
        assert_eq!(latex_param("k1_x"), "\\mathrm{k1}_x");
    }
}
