//! Atoms (parameters and joint variables), their interning, and monomials.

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

/// A monomial: factors sorted by atom, each atom at most once, exponents >= 1.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub(crate) struct Mono(pub(crate) Vec<Factor>);

impl Mono {
    pub(crate) fn one() -> Mono {
        Mono(Vec::new())
    }

    pub(crate) fn single(a: Atom, exp: u32) -> Mono {
        Mono(vec![factor(a, exp)])
    }

    pub(crate) fn mul(&self, other: &Mono) -> Mono {
        let (a, b) = (&self.0, &other.0);
        if a.is_empty() {
            return other.clone();
        }
        if b.is_empty() {
            return self.clone();
        }
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            let (fa, fb) = (f_atom(a[i]), f_atom(b[j]));
            if fa < fb {
                out.push(a[i]);
                i += 1;
            } else if fb < fa {
                out.push(b[j]);
                j += 1;
            } else {
                out.push(factor(fa, f_exp(a[i]) + f_exp(b[j])));
                i += 1;
                j += 1;
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Mono(out)
    }

    pub(crate) fn exp_of(&self, a: Atom) -> u32 {
        match self.0.binary_search_by_key(&a, |&f| f_atom(f)) {
            Ok(k) => f_exp(self.0[k]),
            Err(_) => 0,
        }
    }

    /// The monomial with the exponent of `a` changed to `exp` (0 removes it).
    pub(crate) fn with_exp(&self, a: Atom, exp: u32) -> Mono {
        let mut v = self.0.clone();
        match v.binary_search_by_key(&a, |&f| f_atom(f)) {
            Ok(k) => {
                if exp == 0 {
                    v.remove(k);
                } else {
                    v[k] = factor(a, exp);
                }
            }
            Err(k) => {
                if exp > 0 {
                    v.insert(k, factor(a, exp));
                }
            }
        }
        Mono(v)
    }

    pub(crate) fn atoms(&self) -> impl Iterator<Item = Atom> + '_ {
        self.0.iter().map(|&f| f_atom(f))
    }

    pub(crate) fn has_high_sin(&self) -> bool {
        self.0
            .iter()
            .any(|&f| kind(f_atom(f)) == Kind::Sin && f_exp(f) >= 2)
    }
}
