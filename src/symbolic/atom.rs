//! Atoms (parameters and joint variables), their interning, and monomials.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::sync::{Arc, OnceLock, RwLock};

/// Kinds of atoms, stored in the top bits of an atom id.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Kind {
    Param = 0,
    Q = 1,
    Cos = 2,
    Sin = 3,
    Qd = 4,
    Qdd = 5,
}

const KIND_SHIFT: u32 = 28;
const INDEX_MASK: u32 = (1 << KIND_SHIFT) - 1;
/// Largest joint index accepted (1-based).
pub(crate) const MAX_JOINT: u32 = 1 << 20;
/// Largest exponent ever stored (`i32::MAX`, so that an exponent plus one still
/// fits in the 32 bits of a [`Factor`] and converts to `i32` for `powi`). A
/// product that would exceed it is an error ([`merge_append`] reports it),
/// never a wrap into the atom bits.
pub(crate) const MAX_STORED_EXPONENT: u32 = i32::MAX as u32;

/// An atom id: kind in the top bits, joint index or interned parameter id below.
pub(crate) type Atom = u32;

pub(crate) fn atom(kind: Kind, index: u32) -> Atom {
    debug_assert!(index <= INDEX_MASK);
    ((kind as u32) << KIND_SHIFT) | index
}

pub(crate) fn kind(a: Atom) -> Kind {
    match a >> KIND_SHIFT {
        0 => Kind::Param,
        1 => Kind::Q,
        2 => Kind::Cos,
        3 => Kind::Sin,
        4 => Kind::Qd,
        _ => Kind::Qdd,
    }
}

pub(crate) fn index(a: Atom) -> u32 {
    a & INDEX_MASK
}

#[derive(Default)]
struct Interner {
    names: Vec<Arc<str>>,
    ids: HashMap<Arc<str>, u32>,
}

fn interner() -> &'static RwLock<Interner> {
    static I: OnceLock<RwLock<Interner>> = OnceLock::new();
    I.get_or_init(Default::default)
}

/// The atom of the parameter `name` (interned; ids are process-local and never
/// appear in output, which is ordered by names).
pub(crate) fn param_atom(name: &str) -> Atom {
    if let Some(&id) = interner()
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .ids
        .get(name)
    {
        return atom(Kind::Param, id);
    }
    let mut w = interner().write().unwrap_or_else(|e| e.into_inner());
    if let Some(&id) = w.ids.get(name) {
        return atom(Kind::Param, id);
    }
    let id = w.names.len() as u32;
    let name: Arc<str> = Arc::from(name);
    w.names.push(name.clone());
    w.ids.insert(name, id);
    atom(Kind::Param, id)
}

/// Looks up an already interned parameter without interning it.
pub(crate) fn find_param(name: &str) -> Option<Atom> {
    interner()
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .ids
        .get(name)
        .map(|&id| atom(Kind::Param, id))
}

pub(crate) fn param_name(a: Atom) -> Arc<str> {
    debug_assert_eq!(kind(a), Kind::Param);
    interner().read().unwrap_or_else(|e| e.into_inner()).names[index(a) as usize].clone()
}

/// A factor `atom^exp`, packed as `atom << 32 | exp` so that monomials compare fast.
pub(crate) type Factor = u64;

pub(crate) fn factor(a: Atom, exp: u32) -> Factor {
    ((a as u64) << 32) | exp as u64
}

pub(crate) fn f_atom(f: Factor) -> Atom {
    (f >> 32) as u32
}

pub(crate) fn f_exp(f: Factor) -> u32 {
    f as u32
}

/// The additive hash weight of an atom (splitmix64 of its id): a monomial's hash
/// is `Σ e · weight(a)` (wrapping), so the hash of a product is the sum of the
/// hashes and exponent changes update it in O(1). Deterministic for given ids.
pub(crate) fn weight(a: Atom) -> u64 {
    let mut z = (a as u64).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The additive hash of a factor list.
pub(crate) fn hash_of(f: &[Factor]) -> u64 {
    f.iter().fold(0u64, |h, &x| {
        h.wrapping_add((f_exp(x) as u64).wrapping_mul(weight(f_atom(x))))
    })
}

/// A monomial, borrowed from the factor arena of an expression: factors sorted
/// by atom, each atom at most once, exponents >= 1, and its additive hash
/// ([`hash_of`]).
///
/// The terms of an expression are ordered by monomial hash, then
/// lexicographically by factors: a total order that depends only on the value
/// (and the process-local atom ids), which is all the normal form needs;
/// comparisons rarely look past the hash.
#[derive(Clone, Copy)]
pub(crate) struct MonoRef<'a> {
    pub(crate) hash: u64,
    pub(crate) f: &'a [Factor],
}

impl<'a> MonoRef<'a> {
    pub(crate) fn factors(&self) -> &'a [Factor] {
        self.f
    }

    pub(crate) fn exp_of(&self, a: Atom) -> u32 {
        exp_in(self.f, a)
    }

    pub(crate) fn atoms(self) -> impl Iterator<Item = Atom> + 'a {
        self.f.iter().map(|&f| f_atom(f))
    }
}

/// The total order of monomials (hash, then factors).
pub(crate) fn cmp_mono(ha: u64, a: &[Factor], hb: u64, b: &[Factor]) -> Ordering {
    ha.cmp(&hb).then_with(|| a.cmp(b))
}

/// The exponent of `a` in the sorted factor list `f` (0 if absent).
pub(crate) fn exp_in(f: &[Factor], a: Atom) -> u32 {
    match f.binary_search_by_key(&a, |&x| f_atom(x)) {
        Ok(k) => f_exp(f[k]),
        Err(_) => 0,
    }
}

/// What [`merge_append`] found besides the merged list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Merged {
    /// An atom `sin q_i` occurs in both (so the product has `sin^e q_i` with
    /// `e >= 2` if the inputs have exponents >= 1).
    pub(crate) sin: bool,
    /// Some exponent of the product exceeds [`MAX_STORED_EXPONENT`]; the list
    /// written is then garbage and must be discarded.
    pub(crate) overflow: bool,
}

/// Merges two sorted factor lists (the product of two monomials) into `out`.
pub(crate) fn merge_into(a: &[Factor], b: &[Factor], out: &mut Vec<Factor>) -> Merged {
    out.clear();
    merge_append(a, b, out)
}

/// [`merge_into`], appending to `out`.
#[inline]
pub(crate) fn merge_append(a: &[Factor], b: &[Factor], out: &mut Vec<Factor>) -> Merged {
    out.reserve(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    let mut sin = false;
    let mut overflow = false;
    // Branch-free merge step: the order of atoms is unpredictable.
    while i < a.len() && j < b.len() {
        let (x, y) = (a[i], b[j]);
        let (ax, ay) = (f_atom(x), f_atom(y));
        let eq = ax == ay;
        let v = if ax <= ay { x } else { y };
        let add = if eq { f_exp(y) as u64 } else { 0 };
        // Both exponents are at most MAX_STORED_EXPONENT < 2^31, so the sum fits in
        // the low 32 bits; past the limit the result is flagged, never used.
        overflow |= f_exp(v) as u64 + add > MAX_STORED_EXPONENT as u64;
        out.push(v + add);
        sin |= eq & (ax >> KIND_SHIFT == Kind::Sin as u32);
        i += usize::from(ax <= ay);
        j += usize::from(ay <= ax);
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    Merged { sin, overflow }
}

/// Appends `f` with the exponents of `a1 < a2` set to `e1`, `e2` (0 removes)
/// to `out`.
pub(crate) fn set_two_append(
    f: &[Factor],
    (a1, e1): (Atom, u32),
    (a2, e2): (Atom, u32),
    out: &mut Vec<Factor>,
) {
    debug_assert!(a1 < a2);
    out.reserve(f.len() + 2);
    let (mut done1, mut done2) = (false, false);
    for &x in f {
        let a = f_atom(x);
        if !done1 && a >= a1 {
            if e1 > 0 {
                out.push(factor(a1, e1));
            }
            done1 = true;
        }
        if !done2 && a >= a2 {
            if e2 > 0 {
                out.push(factor(a2, e2));
            }
            done2 = true;
        }
        if a != a1 && a != a2 {
            out.push(x);
        }
    }
    if !done1 && e1 > 0 {
        out.push(factor(a1, e1));
    }
    if !done2 && e2 > 0 {
        out.push(factor(a2, e2));
    }
}

/// Writes `f` with the exponent of `a` set to `exp` (0 removes it) into `out`;
/// returns the old exponent.
pub(crate) fn set_exp(f: &[Factor], a: Atom, exp: u32, out: &mut Vec<Factor>) -> u32 {
    out.clear();
    match f.binary_search_by_key(&a, |&x| f_atom(x)) {
        Ok(k) => {
            out.extend_from_slice(&f[..k]);
            if exp > 0 {
                out.push(factor(a, exp));
            }
            out.extend_from_slice(&f[k + 1..]);
            f_exp(f[k])
        }
        Err(k) => {
            out.extend_from_slice(&f[..k]);
            if exp > 0 {
                out.push(factor(a, exp));
            }
            out.extend_from_slice(&f[k..]);
            0
        }
    }
}

pub(crate) fn has_high_sin(f: &[Factor]) -> bool {
    f.iter()
        .any(|&x| kind(f_atom(x)) == Kind::Sin && f_exp(x) >= 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights are splitmix64 as its doc says: `weight(s)` is the first output of
    /// the generator seeded with `s`. Published values: seed 0 gives
    /// 0xe220a8397b1dcdaf (Vigna's reference `splitmix64.c`), seed 1234567 gives
    /// 6457827717110365317 (the Rosetta Code task "Pseudo-random numbers/Splitmix64").
    /// The order of terms in the normal form follows these hashes, so a weaker mix would
    /// change which of two equally long terms the display pass anchors on.
    #[test]
    fn weights_are_splitmix64() {
        assert_eq!(weight(0), 0xe220_a839_7b1d_cdaf);
        assert_eq!(weight(1_234_567), 6_457_827_717_110_365_317);
    }

    /// `merge_into` multiplies monomials: exponents of a shared atom add, the others
    /// are kept, the list stays sorted, and a shared sine is reported.
    #[test]
    fn merge_into_multiplies_sorted_factor_lists() {
        let (c1, s1, c2) = (atom(Kind::Cos, 1), atom(Kind::Sin, 1), atom(Kind::Cos, 2));
        let sorted = |mut v: Vec<Factor>| {
            v.sort_unstable();
            v
        };
        let a = sorted(vec![factor(c1, 2), factor(s1, 1)]);
        let b = sorted(vec![factor(s1, 1), factor(c2, 3)]);
        let mut out = Vec::new();
        let merged = merge_into(&a, &b, &mut out);
        assert_eq!(
            out,
            sorted(vec![factor(c1, 2), factor(s1, 2), factor(c2, 3)])
        );
        assert!(merged.sin && !merged.overflow);
        // Reusing the buffer: the old contents are gone.
        let merged = merge_into(&b, &[], &mut out);
        assert_eq!(out, b);
        assert!(!merged.sin);
    }
}
