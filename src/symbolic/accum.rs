//! Accumulation of terms in a hash table keyed by monomial, with the
//! `sin² q_i → 1 − cos² q_i` rule applied on insertion.
//!
//! Products, derivatives and substitutions generate raw terms into an
//! [`Acc`]; equal monomials are combined as they arrive (the additive monomial
//! hash of [`super::atom::hash_of`] makes the hash of a product one addition), and
//! [`Acc::finish`] sorts the survivors once into the normal form.

use std::mem;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use super::atom::{self, Atom, Factor, Kind, atom, exp_in, f_atom, f_exp, factor, kind, weight};
use super::coeff::Coeff;
use super::{Expr, SymbolicError, Term, arena_index};

const EMPTY: u32 = u32::MAX;

/// A hash map from monomials to coefficients (open addressing, linear probing;
/// the slot of a hash is its top bits) with insertion-ordered storage.
pub(crate) struct Acc {
    terms: Vec<Term>,
    arena: Vec<Factor>,
    slots: Vec<u32>,
    shift: u32,
    /// Scratch buffers of the sine expansion.
    base: Vec<Factor>,
    tmp: Vec<Factor>,
    tmp2: Vec<Factor>,
    prod: Vec<Factor>,
    highs: Vec<(Atom, u32)>,
    ks: Vec<u32>,
    /// Some product exceeded [`atom::MAX_STORED_EXPONENT`]: the value is not
    /// representable and [`Acc::finish_checked`] reports it.
    overflow: bool,
}

impl Acc {
    /// An accumulator expecting about `n` distinct monomials.
    pub(crate) fn with_capacity(n: usize) -> Acc {
        Acc::with_capacity_factors(n, n, 0)
    }

    /// An accumulator with a table for about `n` distinct monomials and room
    /// for `reserve` terms of `len` factors each (reserving is cheap: untouched
    /// memory is never paged in, while the table is filled at once).
    pub(crate) fn with_capacity_factors(n: usize, reserve: usize, len: usize) -> Acc {
        let n = n.clamp(4, 1 << 22);
        let reserve = reserve.min(1 << 20).max(n);
        let slots = (2 * n).next_power_of_two();
        Acc {
            terms: Vec::with_capacity(reserve),
            arena: Vec::with_capacity(reserve.saturating_mul(len)),
            slots: vec![EMPTY; slots],
            shift: 64 - slots.trailing_zeros(),
            base: Vec::new(),
            tmp: Vec::new(),
            tmp2: Vec::new(),
            prod: Vec::new(),
            highs: Vec::new(),
            ks: Vec::new(),
            overflow: false,
        }
    }

    fn grow(&mut self) {
        let n = self.slots.len() * 2;
        self.slots.clear();
        self.slots.resize(n, EMPTY);
        self.shift = 64 - n.trailing_zeros();
        let mask = n - 1;
        for (idx, t) in self.terms.iter().enumerate() {
            let mut s = (t.hash >> self.shift) as usize;
            while self.slots[s] != EMPTY {
                s = (s + 1) & mask;
            }
            self.slots[s] = idx as u32;
        }
    }

    /// Adds `c · fa · fb` for sin-reduced factor lists with `hash_of(fa · fb) == h`,
    /// merging them straight into the arena.
    #[inline]
    pub(crate) fn add_product(&mut self, h: u64, fa: &[Factor], fb: &[Factor], c: Coeff) {
        let start = self.arena.len();
        let m = atom::merge_append(fa, fb, &mut self.arena);
        if m.overflow {
            self.overflow = true;
            self.arena.truncate(start);
            return;
        }
        self.add_tail(h, start, c, m.sin);
    }

    /// Adds `c · m` where `build` appends the sorted factors of `m` (with
    /// `hash_of == h`) to the vector it is given; `sin` tells whether `m` may
    /// contain `sin^e`, e ≥ 2.
    #[inline]
    pub(crate) fn add_built(
        &mut self,
        h: u64,
        c: Coeff,
        sin: bool,
        build: impl FnOnce(&mut Vec<Factor>),
    ) {
        let start = self.arena.len();
        build(&mut self.arena);
        let sin = sin && atom::has_high_sin(&self.arena[start..]);
        self.add_tail(h, start, c, sin);
    }

    /// Adds `c · Π arena[start..]`, keeping those factors as the new term's or
    /// taking them back if the monomial is present.
    #[inline]
    fn add_tail(&mut self, h: u64, start: usize, c: Coeff, sin: bool) {
        if sin {
            let mut buf = mem::take(&mut self.prod);
            buf.clear();
            buf.extend_from_slice(&self.arena[start..]);
            self.arena.truncate(start);
            self.add_reduced(h, &buf, c);
            self.prod = buf;
            return;
        }
        if self.terms.len() * 2 >= self.slots.len() {
            assert!(self.terms.len() < EMPTY as usize / 2, "too many terms");
            self.grow();
        }
        let mask = self.slots.len() - 1;
        let mut s = (h >> self.shift) as usize;
        loop {
            let idx = self.slots[s];
            if idx == EMPTY {
                self.slots[s] = self.terms.len() as u32;
                self.terms.push(Term {
                    hash: h,
                    start: arena_index(start),
                    len: (self.arena.len() - start) as u32,
                    coeff: c,
                });
                return;
            }
            let t = &mut self.terms[idx as usize];
            if t.hash == h
                && self.arena[t.start as usize..(t.start + t.len) as usize] == self.arena[start..]
            {
                t.coeff.add_assign(&c);
                self.arena.truncate(start);
                return;
            }
            s = (s + 1) & mask;
        }
    }

    /// Adds `c · Π f` where `f` is a sorted factor list with `hash_of(f) == h`,
    /// without the sine rule.
    #[inline]
    pub(crate) fn add_raw(&mut self, h: u64, f: &[Factor], c: Coeff) {
        self.add_built(h, c, false, |out| out.extend_from_slice(f));
    }

    #[cold]
    /// Adds `c · Π f`, rewriting `sin^e q_i` (e ≥ 2) as
    /// `sin^(e mod 2) q_i · (1 − cos² q_i)^(e div 2)`.
    fn add_reduced(&mut self, h: u64, f: &[Factor], c: Coeff) {
        let mut base = mem::take(&mut self.base);
        let mut highs = mem::take(&mut self.highs);
        let mut ks = mem::take(&mut self.ks);
        let mut tmp = mem::take(&mut self.tmp);
        let mut tmp2 = mem::take(&mut self.tmp2);
        base.clear();
        highs.clear();
        let mut hb = h;
        for &x in f {
            let (a, e) = (f_atom(x), f_exp(x));
            if kind(a) == Kind::Sin && e >= 2 {
                highs.push((atom(Kind::Cos, atom::index(a)), e / 2));
                hb = hb.wrapping_sub(((e - e % 2) as u64).wrapping_mul(weight(a)));
                if e % 2 == 1 {
                    base.push(factor(a, 1));
                }
            } else {
                base.push(x);
            }
        }
        if highs.len() <= 8 && highs.iter().all(|&(_, hj)| hj == 1) {
            // Only squares: Σ_{S ⊆ highs} (−1)^|S| Π_{j∈S} cos² q_j · base.
            let neg = c.neg();
            for mask in 0u32..1 << highs.len() {
                tmp2.clear();
                let mut hh = hb;
                for (j, &(ca, _)) in highs.iter().enumerate() {
                    if mask & (1 << j) != 0 {
                        tmp2.push(factor(ca, 2));
                        hh = hh.wrapping_add(2u64.wrapping_mul(weight(ca)));
                    }
                }
                if atom::merge_into(&base, &tmp2, &mut tmp).overflow {
                    self.overflow = true;
                    continue;
                }
                let coef = if mask.count_ones() % 2 == 1 {
                    neg.clone()
                } else {
                    c.clone()
                };
                self.add_raw(hh, &tmp, coef);
            }
        } else {
            self.expand_powers(hb, &base, &highs, &mut ks, &mut tmp, &mut tmp2, &c);
        }
        self.base = base;
        self.highs = highs;
        self.ks = ks;
        self.tmp = tmp;
        self.tmp2 = tmp2;
    }

    /// The general case of [`Acc::add_reduced`]: `sin^(2 h_j)` factors removed
    /// from `base` (hash `hb`), expanded binomially.
    #[allow(clippy::too_many_arguments)]
    fn expand_powers(
        &mut self,
        hb: u64,
        base: &[Factor],
        highs: &[(Atom, u32)],
        ks: &mut Vec<u32>,
        tmp: &mut Vec<Factor>,
        tmp2: &mut Vec<Factor>,
        c: &Coeff,
    ) {
        // Σ over k_j ∈ 0..=h_j of Π_j (−1)^k_j C(h_j, k_j) cos^(2 k_j) q_j · base.
        ks.clear();
        ks.resize(highs.len(), 0);
        loop {
            tmp.clear();
            tmp.extend_from_slice(base);
            let mut hh = hb;
            let mut coef = c.clone();
            for (&(ca, hj), &k) in highs.iter().zip(ks.iter()) {
                if k == 0 {
                    continue;
                }
                let old = exp_in(tmp, ca);
                let new = (old as u64) + 2 * k as u64;
                if new > atom::MAX_STORED_EXPONENT as u64 {
                    self.overflow = true;
                    return;
                }
                atom::set_exp(tmp, ca, new as u32, tmp2);
                mem::swap(tmp, tmp2);
                hh = hh.wrapping_add((2 * k as u64).wrapping_mul(weight(ca)));
                coef = coef.mul(&signed_binomial(hj, k));
            }
            self.add_raw(hh, tmp, coef);
            let mut j = 0;
            while j < ks.len() {
                ks[j] += 1;
                if ks[j] <= highs[j].1 {
                    break;
                }
                ks[j] = 0;
                j += 1;
            }
            if j == ks.len() {
                break;
            }
        }
    }

    /// The accumulated terms without zeros, sorted: a normal form.
    ///
    /// Panics if an exponent overflowed (see [`Acc::finish_checked`]): an
    /// overflow is an error, never a wrong value.
    pub(crate) fn finish(self) -> Expr {
        match self.finish_checked() {
            Ok(e) => e,
            Err(e) => panic!("{e}"),
        }
    }

    /// [`Acc::finish`], with an exponent overflow as an error.
    pub(crate) fn finish_checked(self) -> Result<Expr, SymbolicError> {
        if self.overflow {
            return Err(SymbolicError::ExponentOverflow {
                limit: atom::MAX_STORED_EXPONENT,
            });
        }
        Ok(self.finish_unchecked())
    }

    fn finish_unchecked(self) -> Expr {
        let (mut raw, arena, shift) = (self.terms, self.arena, self.shift);
        // The slot of a hash is its top bits, so reading the table in slot order
        // gives the terms almost sorted (probing moves them a few places; those
        // that wrapped around the end go last).
        let mut terms = Vec::with_capacity(raw.len());
        let mut wrapped = Vec::new();
        for (pos, &idx) in self.slots.iter().enumerate() {
            if idx == EMPTY {
                continue;
            }
            let t = &mut raw[idx as usize];
            if t.coeff.is_zero() {
                continue;
            }
            let t = Term {
                hash: t.hash,
                start: t.start,
                len: t.len,
                coeff: mem::replace(&mut t.coeff, Coeff::ONE),
            };
            if (t.hash >> shift) as usize > pos {
                wrapped.push(t);
            } else {
                terms.push(t);
            }
        }
        drop(raw);
        terms.append(&mut wrapped);
        let f = |t: &Term| &arena[t.start as usize..(t.start + t.len) as usize];
        let less = |a: &Term, b: &Term| atom::cmp_mono(a.hash, f(a), b.hash, f(b)).is_lt();
        // Insertion sort, with a budget against unlucky clustering.
        let mut budget = 8 * terms.len() + 64;
        'sort: for i in 1..terms.len() {
            let mut j = i;
            while j > 0 && less(&terms[j], &terms[j - 1]) {
                terms.swap(j, j - 1);
                j -= 1;
                budget -= 1;
                if budget == 0 {
                    terms.sort_unstable_by(|a, b| atom::cmp_mono(a.hash, f(a), b.hash, f(b)));
                    break 'sort;
                }
            }
        }
        // The arena stays in insertion order (rearranging it is a random gather,
        // as slow as the product itself for large results); see
        // `Expr::arena_order`. Only drop it when it is mostly garbage.
        let mut e = Expr {
            terms,
            arena,
            basis: 0,
        };
        if e.arena.len() > 2 * e.terms.iter().map(|t| t.len as usize).sum::<usize>() + 64 {
            e.compact();
        }
        e
    }
}

/// `(−1)^k C(h, k)`.
fn signed_binomial(h: u32, k: u32) -> Coeff {
    let sign = if k % 2 == 1 { -1 } else { 1 };
    if h <= 60 {
        // C(h, i) · (h − i) < 2^64 · 60 fits in u128 at every step.
        let mut b: u128 = 1;
        for i in 0..k as u128 {
            b = b * (h as u128 - i) / (i + 1);
        }
        return Coeff::from_i128(sign * b as i128, 1);
    }
    let mut b = BigInt::one();
    for i in 0..k {
        b = b * BigInt::from(h - i) / BigInt::from(i + 1);
    }
    Coeff::from_big(BigRational::from_integer(b * BigInt::from(sign)))
}

#[cfg(test)]
mod tests {
    use super::super::atom::{Kind, atom, factor, hash_of};
    use super::super::{Coeff, Expr};
    use super::Acc;

    /// `sin^e` with e ≥ 3 never arises from sin-reduced operands; the general
    /// binomial expansion is checked here against repeated multiplication.
    #[test]
    fn high_sine_powers_expand_binomially() {
        for (e1, e2, ec) in [(3, 0, 0), (5, 1, 0), (4, 2, 3), (2, 7, 1), (6, 6, 2)] {
            let mut f = vec![factor(atom(Kind::Cos, 1), 1)];
            if ec > 0 {
                f.push(factor(atom(Kind::Cos, 2), ec));
            }
            f.push(factor(atom(Kind::Sin, 1), e1));
            if e2 > 0 {
                f.push(factor(atom(Kind::Sin, 2), e2));
            }
            f.sort_unstable();
            let mut acc = Acc::with_capacity(1);
            acc.add_built(hash_of(&f), Coeff::int(-3), true, |out| {
                out.extend_from_slice(&f)
            });
            let got = acc.finish();
            let want = Expr::int(-3)
                * Expr::cos_q(1)
                * Expr::cos_q(2).pow(ec)
                * Expr::sin_q(1).pow(e1)
                * Expr::sin_q(2).pow(e2);
            assert_eq!(got.check_normal_form(), Ok(()));
            assert_eq!(got, want, "sin^{e1} q1 sin^{e2} q2 cos^{ec} q2");
        }
    }

    /// A binomial coefficient beyond the u128 fast path.
    #[test]
    fn large_binomials() {
        let f = vec![factor(atom(Kind::Sin, 1), 130)];
        let mut acc = Acc::with_capacity(1);
        acc.add_built(hash_of(&f), Coeff::ONE, true, |out| {
            out.extend_from_slice(&f)
        });
        let got = acc.finish();
        assert_eq!(got, (Expr::one() - Expr::cos_q(1).pow(2)).pow(65));
        assert_eq!(got.n_terms(), 66);
    }

    /// Table sizes beyond the reservation cap (values of millions of terms).
    #[test]
    fn large_tables() {
        for n in [0, 1, 1 << 20, (1 << 20) + 1, 3 << 20, usize::MAX] {
            let acc = Acc::with_capacity_factors(n, n / 2, 3);
            assert!(acc.slots.len() >= 8 && acc.slots.len().is_power_of_two());
        }
    }
}
