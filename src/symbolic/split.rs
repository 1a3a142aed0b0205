//! Terms by name: the monomials of a value as name-ordered data, and values built
//! back from them (for the linear algebra of [`crate::regressor`], which splits
//! every term into a parameter part and a state part).

use num_rational::BigRational;
use num_traits::Zero;

use super::Expr;
use super::accum::Acc;
use super::atom::{self, Kind, atom, f_atom, f_exp, factor, kind};
use super::coeff::Coeff;

/// One atom of a monomial, named: the derived order (parameters by name, then
/// `q_i`, `cos q_i`, `sin q_i`, `q̇_i`, `q̈_i` by joint) depends only on names,
/// never on process-local ids, so it can order output.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AtomName {
    Param(String),
    Q(u32),
    Cos(u32),
    Sin(u32),
    Qd(u32),
    Qdd(u32),
}

impl AtomName {
    /// True for a parameter, false for a joint variable (`q`, `cos q`, `sin q`, `q̇`, `q̈`).
    pub fn is_param(&self) -> bool {
        matches!(self, AtomName::Param(_))
    }

    fn id(&self) -> atom::Atom {
        match self {
            AtomName::Param(n) => atom::param_atom(n),
            AtomName::Q(i) => atom(Kind::Q, *i),
            AtomName::Cos(i) => atom(Kind::Cos, *i),
            AtomName::Sin(i) => atom(Kind::Sin, *i),
            AtomName::Qd(i) => atom(Kind::Qd, *i),
            AtomName::Qdd(i) => atom(Kind::Qdd, *i),
        }
    }
}

/// A monomial `Π a^e` with named atoms, sorted by [`AtomName`], each once, `e ≥ 1`
/// (the empty list is the monomial 1).
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Monomial(pub Vec<(AtomName, u32)>);

impl Monomial {
    /// The total degree `Σ e`.
    pub fn degree(&self) -> u32 {
        self.0.iter().map(|(_, e)| e).sum()
    }

    /// Splits into (parameter factors, joint-variable factors), both sorted.
    pub fn split_params(&self) -> (Monomial, Monomial) {
        let (p, s): (Vec<_>, Vec<_>) = self.0.iter().cloned().partition(|(a, _)| a.is_param());
        (Monomial(p), Monomial(s))
    }

    /// The monomial as a value (coefficient 1).
    pub fn to_expr(&self) -> Expr {
        Expr::from_monomials(std::iter::once((
            self,
            &BigRational::from_integer(1.into()),
        )))
    }
}

impl Expr {
    /// The terms as (monomial, coefficient), sorted by monomial (names, not ids).
    ///
    /// The monomials are those of the default basis of joint angles: a value in a
    /// basis with absolute angles is converted first (see [`super::AngleBasis`]).
    pub fn monomials(&self) -> Vec<(Monomial, BigRational)> {
        if self.basis != 0 {
            return self.rebase(0).monomials();
        }
        self.monomials_in_basis()
    }

    /// The terms as (monomial, coefficient) in the value's own basis ([`Expr::basis`]):
    /// in a block `a..=b` of that basis, `Cos(j)` and `Sin(j)` stand for the cosine and
    /// sine of the absolute angle φ_j = q_a + ⋯ + q_j (see [`super::AngleBasis`]), not of
    /// q_j. Sorted by monomial. Code generation reads these (one cosine per absolute
    /// angle instead of the 2^(j−a) products of the default basis).
    pub fn monomials_in_basis(&self) -> Vec<(Monomial, BigRational)> {
        let mut out: Vec<(Monomial, BigRational)> = self
            .iter()
            .map(|(m, c)| {
                let mut f: Vec<(AtomName, u32)> = m
                    .factors()
                    .iter()
                    .map(|&x| {
                        let a = f_atom(x);
                        let i = atom::index(a);
                        let name = match kind(a) {
                            Kind::Param => AtomName::Param(atom::param_name(a).to_string()),
                            Kind::Q => AtomName::Q(i),
                            Kind::Cos => AtomName::Cos(i),
                            Kind::Sin => AtomName::Sin(i),
                            Kind::Qd => AtomName::Qd(i),
                            Kind::Qdd => AtomName::Qdd(i),
                        };
                        (name, f_exp(x))
                    })
                    .collect();
                f.sort();
                (Monomial(f), c.to_big())
            })
            .collect();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }

    /// `Σ c · m` over the given terms (repeated monomials are added; `sin² q_i` is
    /// reduced as everywhere). Exponents must fit the representation (they do for
    /// monomials taken from values by [`Expr::monomials`]).
    pub fn from_monomials<'a>(
        terms: impl IntoIterator<Item = (&'a Monomial, &'a BigRational)>,
    ) -> Expr {
        let mut acc = Acc::with_capacity(16);
        let mut buf = Vec::new();
        for (m, c) in terms {
            if c.is_zero() {
                continue;
            }
            buf.clear();
            buf.extend(m.0.iter().map(|(a, e)| factor(a.id(), *e)));
            buf.sort_unstable_by_key(|&f| f_atom(f));
            let h = atom::hash_of(&buf);
            // `add_built` with `sin = true` reduces `sin^e`, e ≥ 2, when present.
            acc.add_built(h, Coeff::from_big(c.clone()), true, |out| {
                out.extend_from_slice(&buf)
            });
        }
        acc.finish()
    }
}
