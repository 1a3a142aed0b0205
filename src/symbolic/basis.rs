//! Angle bases of the trigonometric part of the normal form.
//!
//! In the default basis the trigonometric atoms are `cos q_i` and `sin q_i`, and an angle
//! sum such as `cos(q_1 + ⋯ + q_k)` is expanded into 2^(k−1) products. A chain whose joint
//! axes are parallel (a planar arm) is described far more compactly by its *absolute*
//! angles: in a basis with the block of joints `a..=b`, the atoms `cos φ_j`, `sin φ_j` for
//! `a ≤ j ≤ b` stand for the cosine and sine of
//!
//! ```text
//! φ_j = q_a + q_(a+1) + ⋯ + q_j,
//! ```
//!
//! the orientation of link j in the plane of the block. The map q ↦ φ is linear and
//! invertible (`q_a = φ_a`, `q_j = φ_j − φ_(j−1)`), so the φ_j are independent coordinates
//! and the normal form over them (the same rules as over the q_i, in particular
//! `sin² φ_j → 1 − cos² φ_j`) is again unique: within one basis `==` is the comparison of
//! normal forms. Values in different bases are compared after converting one of them
//! ([`super::Expr::to_basis`]), which is exact.
//!
//! What the change buys: `cos(q_2 + q_3 + q_4)` is `cos φ_4 cos φ_1 + sin φ_4 sin φ_1`
//! (two terms instead of four, and two instead of 2^(k−1) for any run of k joints), so
//! the inertia matrix of a planar N-joint arm has polynomially many terms in N instead of
//! exponentially many.
//!
//! Bases are interned for the process: a value stores the small id of its basis.

use std::borrow::Cow;
use std::collections::HashMap;
use std::sync::{Arc, OnceLock, RwLock};

use super::accum::Acc;
use super::atom::{self, Atom, Factor, Kind, MAX_JOINT, f_atom, f_exp, index, kind};
use super::budget::Meter;
use super::{Expr, PiMultiple, SymbolicError};

/// The id of an interned basis; 0 is the default basis of the joint angles.
pub(crate) type BasisId = u32;

/// A basis of the trigonometric atoms: disjoint blocks of consecutive joints whose
/// trigonometric atoms are those of the absolute angles φ_j (see the module doc).
/// Joints outside every block keep the atoms `cos q_j`, `sin q_j`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct AngleBasis {
    id: BasisId,
}

#[derive(Default)]
struct Registry {
    /// Blocks `(first, last)`, sorted and disjoint, with `first < last`, per id.
    blocks: Vec<Arc<[(u32, u32)]>>,
    ids: HashMap<Arc<[(u32, u32)]>, BasisId>,
}

fn registry() -> &'static RwLock<Registry> {
    static R: OnceLock<RwLock<Registry>> = OnceLock::new();
    R.get_or_init(|| {
        let mut r = Registry::default();
        let empty: Arc<[(u32, u32)]> = Arc::from(Vec::new());
        r.blocks.push(empty.clone());
        r.ids.insert(empty, 0);
        RwLock::new(r)
    })
}

/// The blocks of the basis `id`.
pub(crate) fn blocks(id: BasisId) -> Arc<[(u32, u32)]> {
    registry().read().unwrap_or_else(|e| e.into_inner()).blocks[id as usize].clone()
}

/// The first joint of the block of joint `j` in `blocks` (`j` itself outside a block):
/// φ_j = q_start + ⋯ + q_j.
pub(crate) fn start_in(blocks: &[(u32, u32)], j: u32) -> u32 {
    match blocks.binary_search_by(|&(a, _)| a.cmp(&j)) {
        Ok(_) => j,
        Err(0) => j,
        Err(k) => {
            let (a, b) = blocks[k - 1];
            if j <= b { a } else { j }
        }
    }
}

impl AngleBasis {
    /// The default basis: atoms `cos q_j`, `sin q_j` for every joint.
    pub fn joint_angles() -> AngleBasis {
        AngleBasis { id: 0 }
    }

    /// The basis with the absolute angles of the given blocks of consecutive joints
    /// `(first, last)` (1-based, inclusive). Blocks of a single joint change nothing and
    /// are dropped. Overlapping blocks or joint indices out of range are an error.
    pub fn with_blocks(blocks: &[(u32, u32)]) -> Result<AngleBasis, SymbolicError> {
        let mut v: Vec<(u32, u32)> = Vec::with_capacity(blocks.len());
        let mut sorted = blocks.to_vec();
        sorted.sort_unstable();
        for (a, b) in sorted {
            if a == 0 || b > MAX_JOINT || a > b {
                return Err(SymbolicError::JointIndex {
                    index: u64::from(if a == 0 { a } else { b }),
                });
            }
            if a == b {
                continue;
            }
            if let Some(&(_, pb)) = v.last()
                && a <= pb
            {
                return Err(SymbolicError::OverlappingBlocks { first: a, last: b });
            }
            v.push((a, b));
        }
        let key: Arc<[(u32, u32)]> = Arc::from(v);
        if let Some(&id) = registry()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .ids
            .get(&key)
        {
            return Ok(AngleBasis { id });
        }
        let mut w = registry().write().unwrap_or_else(|e| e.into_inner());
        if let Some(&id) = w.ids.get(&key) {
            return Ok(AngleBasis { id });
        }
        let id = w.blocks.len() as BasisId;
        w.blocks.push(key.clone());
        w.ids.insert(key, id);
        Ok(AngleBasis { id })
    }

    /// The blocks `(first, last)` of consecutive joints with absolute angles.
    pub fn blocks(&self) -> Vec<(u32, u32)> {
        blocks(self.id).to_vec()
    }

    pub(crate) fn id(&self) -> BasisId {
        self.id
    }

    pub(crate) fn from_id(id: BasisId) -> AngleBasis {
        AngleBasis { id }
    }
}

/// The block `(first, last)` containing joint `j`, if any.
pub(crate) fn block_of(blocks: &[(u32, u32)], j: u32) -> Option<(u32, u32)> {
    let k = blocks.partition_point(|&(a, _)| a <= j);
    if k == 0 {
        return None;
    }
    let (a, b) = blocks[k - 1];
    (j <= b).then_some((a, b))
}

fn is_trig(a: Atom) -> bool {
    matches!(kind(a), Kind::Cos | Kind::Sin)
}

/// Two values brought to one basis: the common basis if they share it, the non-default
/// one if the other is in the default basis (converting into a block basis is cheap:
/// `cos q_j` becomes two terms), and the default basis otherwise.
pub(crate) fn harmonize<'a>(a: &'a Expr, b: &'a Expr) -> (Cow<'a, Expr>, Cow<'a, Expr>) {
    if a.basis == b.basis {
        return (Cow::Borrowed(a), Cow::Borrowed(b));
    }
    let target = if a.basis == 0 {
        b.basis
    } else if b.basis == 0 {
        a.basis
    } else {
        let (ea, eb) = (a.effective_basis(), b.effective_basis());
        if ea == 0 {
            eb
        } else if eb == 0 || ea == eb {
            ea
        } else {
            0
        }
    };
    let cow = |x: &'a Expr| {
        if x.basis == target {
            Cow::Borrowed(x)
        } else {
            Cow::Owned(x.rebase(target))
        }
    };
    (cow(a), cow(b))
}

impl Expr {
    /// The angle basis of the value's trigonometric atoms.
    pub fn basis(&self) -> AngleBasis {
        AngleBasis::from_id(self.basis)
    }

    /// The same value written in the basis `target` (exact). Converting into a block
    /// basis is cheap; converting out of one expands every absolute angle
    /// `cos(q_a + ⋯ + q_j)` into 2^(j−a) products.
    pub fn to_basis(&self, target: &AngleBasis) -> Expr {
        self.rebase(target.id())
    }

    /// The same terms, declared to be in basis `b` (the atom algebra is the same in
    /// every basis; only the meaning of the trigonometric atoms differs). For results
    /// of operations on operands that were all in basis `b`.
    pub(crate) fn relabel(mut self, b: BasisId) -> Expr {
        self.basis = if self.is_zero() { 0 } else { b };
        self
    }

    /// An upper bound on the number of terms of the value in the default basis: an
    /// absolute angle of k joints expands into 2^(k−1) products, its e-th power into
    /// at most (2^(k−1))^e, before cancellations.
    pub(crate) fn joint_angle_terms_bound(&self) -> u128 {
        if self.basis == 0 {
            return self.terms.len() as u128;
        }
        let bl = blocks(self.basis);
        let mut total: u128 = 0;
        for t in &self.terms {
            let mut n: u128 = 1;
            for &f in self.factors(t) {
                let a = f_atom(f);
                if is_trig(a) {
                    let k = index(a) - start_in(&bl, index(a));
                    let bits = (k as u128).saturating_mul(f_exp(f) as u128);
                    n = if bits >= 64 {
                        u128::MAX
                    } else {
                        n.saturating_mul(1 << bits)
                    };
                }
            }
            total = total.saturating_add(n);
        }
        total
    }

    /// The value in the default basis when its bound ([`Expr::joint_angle_terms_bound`])
    /// is at most `limit` terms.
    pub(crate) fn in_joint_angles_within(&self, limit: u128) -> Option<Expr> {
        if self.basis == 0 {
            return Some(self.clone());
        }
        (self.joint_angle_terms_bound() <= limit).then(|| self.rebase(0))
    }

    /// True when some trigonometric atom is an absolute angle of more than one joint.
    pub(crate) fn has_block_atoms(&self) -> bool {
        if self.basis == 0 {
            return false;
        }
        let bl = blocks(self.basis);
        self.arena_order().iter().any(|t| {
            self.factors(t).iter().any(|&f| {
                let a = f_atom(f);
                is_trig(a) && start_in(&bl, index(a)) != index(a)
            })
        })
    }

    /// The basis the value needs: its own if it uses absolute angles, else the default.
    fn effective_basis(&self) -> BasisId {
        if self.has_block_atoms() {
            self.basis
        } else {
            0
        }
    }

    /// An upper bound on the term products of rewriting the value in the joint angles
    /// (`rebase(0)`, as [`Expr::monomials`] does), computed from its terms without doing
    /// it: `cos φ_j` or `sin φ_j` of a block starting at joint `a` is an angle sum of
    /// `j − a + 1` joints, 2^(j−a) terms over `cos q_i`, `sin q_i`, so a term with the
    /// factors `f^e` costs at most Π (2^(j−a))^e products (saturating at `u128::MAX`).
    /// A budget can refuse the rewrite before it runs: its output grows exponentially with
    /// the length of a planar block.
    pub fn joint_basis_work(&self) -> u128 {
        if self.basis == 0 {
            return self.n_terms() as u128;
        }
        let from = blocks(self.basis);
        let mut total: u128 = 0;
        for t in &self.terms {
            let mut bits: u128 = 0;
            for &f in self.factors(t) {
                let a = f_atom(f);
                if is_trig(a) {
                    let j = index(a);
                    let length = (j - start_in(&from, j)) as u128;
                    bits = bits.saturating_add(length.saturating_mul(f_exp(f) as u128));
                }
            }
            let products = if bits >= 127 {
                u128::MAX
            } else {
                1u128 << bits
            };
            total = total.saturating_add(products);
        }
        total
    }

    /// The value in basis `target`: every trigonometric atom whose angle differs between
    /// the two bases is replaced by the cosine or sine of its angle written in `target`.
    pub(crate) fn rebase(&self, target: BasisId) -> Expr {
        if self.basis == target {
            return self.clone();
        }
        let (from, to) = (blocks(self.basis), blocks(target));
        let moves = |a: Atom| is_trig(a) && start_in(&from, index(a)) != start_in(&to, index(a));
        let any = self
            .terms
            .iter()
            .any(|t| self.factors(t).iter().any(|&f| moves(f_atom(f))));
        if !any {
            return self.clone().relabel(target);
        }
        let mut trig: HashMap<u32, (Expr, Expr)> = HashMap::new();
        let mut products: HashMap<Vec<Factor>, Expr> = HashMap::new();
        let mut acc = Acc::with_capacity(2 * self.terms.len());
        let (mut kept, mut moved) = (Vec::new(), Vec::new());
        for t in self.arena_order() {
            kept.clear();
            moved.clear();
            for &f in self.factors(t) {
                if moves(f_atom(f)) {
                    moved.push(f);
                } else {
                    kept.push(f);
                }
            }
            if moved.is_empty() {
                acc.add_raw(t.hash, &kept, t.coeff.clone());
                continue;
            }
            if !products.contains_key(&moved) {
                let mut p = Expr::one();
                for &f in &moved {
                    let a = f_atom(f);
                    let j = index(a);
                    let (c, s) = trig.entry(j).or_insert_with(|| {
                        let angle: Vec<(u32, i64)> =
                            (start_in(&from, j)..=j).map(|i| (i, 1)).collect();
                        Expr::trig_sum_in(target, &angle, &PiMultiple::zero())
                            .expect("angles of joints have rational trigonometric values")
                    });
                    let base = if kind(a) == Kind::Cos { &*c } else { &*s };
                    p *= base.pow(f_exp(f));
                }
                products.insert(moved.clone(), p);
            }
            let p = &products[&moved];
            let hk = atom::hash_of(&kept);
            for (m, c) in p.iter() {
                acc.add_product(hk.wrapping_add(m.hash), &kept, m.factors(), t.coeff.mul(c));
            }
        }
        acc.finish().relabel(target)
    }

    /// `(cos θ, sin θ)` of `θ = Σ k_j q_j + offset` written in the basis `b`: the angle
    /// is first rewritten in the absolute angles of `b` (`q_j = φ_j − φ_(j−1)` inside a
    /// block), then expanded with the angle-sum formulas, so that an angle of
    /// consecutive joints of a block costs two terms.
    pub(crate) fn trig_sum_in(
        b: BasisId,
        angles: &[(u32, i64)],
        offset: &PiMultiple,
    ) -> Result<(Expr, Expr), SymbolicError> {
        let unbounded = super::Budget::unbounded();
        Expr::trig_sum_in_within(b, angles, offset, &Meter::new(unbounded))
    }

    /// [`Expr::trig_sum_in`] with every intermediate value checked against `budget`.
    pub(crate) fn trig_sum_in_within(
        b: BasisId,
        angles: &[(u32, i64)],
        offset: &PiMultiple,
        budget: &Meter,
    ) -> Result<(Expr, Expr), SymbolicError> {
        if b == 0 {
            return Expr::trig_sum_within(angles, offset, budget);
        }
        let bl = blocks(b);
        let mut phi: std::collections::BTreeMap<u32, i64> = std::collections::BTreeMap::new();
        for &(j, k) in angles {
            *phi.entry(j).or_default() += k;
            if start_in(&bl, j) != j {
                *phi.entry(j - 1).or_default() -= k;
            }
        }
        let phi: Vec<(u32, i64)> = phi.into_iter().filter(|&(_, k)| k != 0).collect();
        let (c, s) = Expr::trig_sum_within(&phi, offset, budget)?;
        Ok((c.relabel(b), s.relabel(b)))
    }

    /// `(cos(q_i + offset), sin(q_i + offset))` in the basis `basis`.
    pub fn trig_angle_in(
        basis: &AngleBasis,
        i: u32,
        offset: &PiMultiple,
    ) -> Result<(Expr, Expr), SymbolicError> {
        Expr::trig_sum_in(basis.id(), &[(i, 1)], offset)
    }
}
