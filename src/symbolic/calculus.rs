//! Derivatives, substitution, evaluation and dependency queries.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use super::accum::Acc;
use super::atom::{self, Atom, Kind, atom, f_atom, f_exp, kind};
use super::basis::{self, block_of, start_in};
use super::coeff::Coeff;
use super::{Expr, SymbolicError};

/// A symbol an expression can depend on. `cos q_i` and `sin q_i` count as `Q(i)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Symbol {
    /// A named parameter.
    Param(String),
    /// The joint coordinate `q_i`.
    Q(u32),
    /// The joint velocity `q̇_i`.
    Qd(u32),
    /// The joint acceleration `q̈_i`.
    Qdd(u32),
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Symbol::Param(n) => f.write_str(n),
            Symbol::Q(i) => write!(f, "q{i}"),
            Symbol::Qd(i) => write!(f, "qd{i}"),
            Symbol::Qdd(i) => write!(f, "qdd{i}"),
        }
    }
}

impl std::str::FromStr for Symbol {
    type Err = SymbolicError;
    /// `q2`, `qd2`, `qdd2` or a parameter name.
    fn from_str(s: &str) -> Result<Symbol, SymbolicError> {
        if let Some((k, i)) = super::parse::joint_name(s) {
            let i = i?;
            return Ok(match k {
                Kind::Q => Symbol::Q(i),
                Kind::Qd => Symbol::Qd(i),
                _ => Symbol::Qdd(i),
            });
        }
        super::parse::check_param_name(s)?;
        Ok(Symbol::Param(s.to_string()))
    }
}

/// A point at which to evaluate: `q[i-1]` is `q_i` (likewise `qd`, `qdd`), and
/// parameter values by name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Point {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub params: BTreeMap<String, f64>,
}

impl Point {
    /// A point with the given joint values and no parameters.
    pub fn new(q: &[f64], qd: &[f64], qdd: &[f64]) -> Point {
        Point {
            q: q.to_vec(),
            qd: qd.to_vec(),
            qdd: qdd.to_vec(),
            params: BTreeMap::new(),
        }
    }

    /// Adds (or replaces) the value of a parameter.
    pub fn with_param(mut self, name: &str, value: f64) -> Point {
        self.params.insert(name.to_string(), value);
        self
    }

    /// The value of the atom `a` of a value whose basis has the given blocks.
    fn value(&self, a: Atom, blocks: &[(u32, u32)]) -> Result<f64, SymbolicError> {
        let i = atom::index(a) as usize;
        // The angle of a trigonometric atom: φ_i = q_start + ⋯ + q_i.
        let angle = || -> Result<f64, SymbolicError> {
            let mut sum = 0.0;
            for j in start_in(blocks, i as u32)..=i as u32 {
                sum += self
                    .q
                    .get((j as usize).wrapping_sub(1))
                    .copied()
                    .ok_or_else(|| SymbolicError::MissingValue {
                        symbol: Symbol::Q(j).to_string(),
                    })?;
            }
            Ok(sum)
        };
        let get = |v: &[f64]| v.get(i.wrapping_sub(1)).copied();
        // The symbol (a `String` for a parameter) is built only for an error message.
        let missing = || SymbolicError::MissingValue {
            symbol: symbol_of(a).to_string(),
        };
        let v = match kind(a) {
            Kind::Param => self
                .params
                .get(&*atom::param_name(a))
                .copied()
                .ok_or_else(missing)?,
            Kind::Q => get(&self.q).ok_or_else(missing)?,
            Kind::Cos => angle()?.cos(),
            Kind::Sin => angle()?.sin(),
            Kind::Qd => get(&self.qd).ok_or_else(missing)?,
            Kind::Qdd => get(&self.qdd).ok_or_else(missing)?,
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(SymbolicError::NonFinite {
                symbol: symbol_of(a).to_string(),
            })
        }
    }
}

fn symbol_of(a: Atom) -> Symbol {
    let i = atom::index(a);
    match kind(a) {
        Kind::Param => Symbol::Param(atom::param_name(a).to_string()),
        Kind::Q | Kind::Cos | Kind::Sin => Symbol::Q(i),
        Kind::Qd => Symbol::Qd(i),
        Kind::Qdd => Symbol::Qdd(i),
    }
}

impl Expr {
    /// `∂/∂a` for an atom without relations to others (parameter, q̇, q̈): power rule.
    fn diff_power(&self, a: Atom) -> Expr {
        let w = atom::weight(a);
        let mut acc = Acc::with_capacity(self.terms.len());
        let mut buf = Vec::new();
        for t in self.arena_order() {
            let (m, c) = (
                atom::MonoRef {
                    hash: t.hash,
                    f: self.factors(t),
                },
                &t.coeff,
            );
            let e = m.exp_of(a);
            if e > 0 {
                atom::set_exp(m.factors(), a, e - 1, &mut buf);
                // Removing one atom keeps distinct monomials distinct and sin-reduced.
                acc.add_raw(m.hash.wrapping_sub(w), &buf, c.mul(&Coeff::int(e as i64)));
            }
        }
        acc.finish().relabel(self.basis)
    }

    /// `∂/∂q_i`, acting on `q_i`, `cos q_i` (→ `−sin q_i`) and `sin q_i` (→ `cos q_i`).
    ///
    /// In a basis with absolute angles ([`super::AngleBasis`]) `q_i` enters every
    /// `φ_j = q_a + ⋯ + q_j` of its block with `j ≥ i`, each with `∂φ_j/∂q_i = 1`:
    /// the chain rule sums the derivatives by those angles.
    pub fn diff_q(&self, i: u32) -> Expr {
        if self.basis == 0 {
            return self.diff_atoms(i, i);
        }
        let bl = basis::blocks(self.basis);
        let mut out = self.diff_atoms(i, i);
        if let Some((_, last)) = block_of(&bl, i) {
            for j in i + 1..=last {
                out += self.diff_atoms(0, j);
            }
        }
        out
    }

    /// Test hook: `∂/∂q_i` *without* the chain rule through the absolute angles (only
    /// the atoms of index `i` are differentiated), a deliberately wrong derivative in a
    /// block basis, so that suites can show they catch it. Not for use outside tests.
    #[doc(hidden)]
    pub fn diff_q_without_chain_rule(&self, i: u32) -> Expr {
        self.diff_atoms(i, i)
    }

    /// `∂/∂q_i` acting on the atom `q_i` (none for `i == 0`) plus `∂/∂θ` acting on the
    /// trigonometric atoms of index `j` as functions of their angle θ.
    fn diff_atoms(&self, i: u32, j: u32) -> Expr {
        let (aq, ac, as_) = (atom(Kind::Q, i), atom(Kind::Cos, j), atom(Kind::Sin, j));
        let (wq, wc, ws) = (atom::weight(aq), atom::weight(ac), atom::weight(as_));
        let len = self.arena.len() / self.terms.len().max(1) + 1;
        let mut acc = Acc::with_capacity_factors(self.terms.len(), 2 * self.terms.len(), len);
        for t in self.arena_order() {
            let (f, h, c) = (self.factors(t), t.hash, &t.coeff);
            let m = atom::MonoRef { hash: h, f };
            let (eq, ec, es) = (m.exp_of(aq), m.exp_of(ac), m.exp_of(as_));
            if eq > 0 {
                let c = c.mul(&Coeff::int(eq as i64));
                acc.add_built(h.wrapping_sub(wq), c, false, |out| {
                    atom::set_two_append(f, (aq, eq - 1), (ac, ec), out)
                });
            }
            if ec > 0 {
                // d(c^ec) = −ec c^(ec−1) s
                let (h, c) = (
                    h.wrapping_sub(wc).wrapping_add(ws),
                    c.mul(&Coeff::int(-(ec as i64))),
                );
                acc.add_built(h, c, true, |out| {
                    atom::set_two_append(f, (ac, ec - 1), (as_, es + 1), out)
                });
            }
            if es > 0 {
                assert!(ec < atom::MAX_STORED_EXPONENT, "exponent overflow");
                // d(s^es) = es s^(es−1) c
                let (h, c) = (
                    h.wrapping_sub(ws).wrapping_add(wc),
                    c.mul(&Coeff::int(es as i64)),
                );
                acc.add_built(h, c, false, |out| {
                    atom::set_two_append(f, (ac, ec + 1), (as_, es - 1), out)
                });
            }
        }
        acc.finish().relabel(self.basis)
    }

    /// `∂/∂q̇_i`.
    pub fn diff_qd(&self, i: u32) -> Expr {
        self.diff_power(atom(Kind::Qd, i))
    }

    /// `∂/∂q̈_i`.
    pub fn diff_qdd(&self, i: u32) -> Expr {
        self.diff_power(atom(Kind::Qdd, i))
    }

    /// `∂/∂p` for the parameter `name` (zero if the expression does not contain it).
    pub fn diff_param(&self, name: &str) -> Expr {
        match atom::find_param(name) {
            Some(a) => self.diff_power(a),
            None => Expr::zero(),
        }
    }

    /// The partial derivative with respect to any symbol.
    pub fn diff(&self, s: &Symbol) -> Expr {
        match s {
            Symbol::Param(n) => self.diff_param(n),
            Symbol::Q(i) => self.diff_q(*i),
            Symbol::Qd(i) => self.diff_qd(*i),
            Symbol::Qdd(i) => self.diff_qdd(*i),
        }
    }

    /// Total time derivative along a motion, with parameters constant:
    /// `d/dt f = Σ_i ∂f/∂q_i q̇_i + ∂f/∂q̇_i q̈_i`.
    ///
    /// An expression containing an acceleration `q̈_i` gives
    /// [`SymbolicError::AccelerationInTimeDerivative`] (jerks are not atoms).
    pub fn time_derivative(&self) -> Result<Expr, SymbolicError> {
        let mut joints = BTreeSet::new();
        let mut qds = BTreeSet::new();
        let bl = basis::blocks(self.basis);
        for (m, _) in self.iter() {
            for a in m.atoms() {
                match kind(a) {
                    Kind::Qdd => {
                        return Err(SymbolicError::AccelerationInTimeDerivative {
                            joint: atom::index(a),
                        });
                    }
                    Kind::Q => {
                        joints.insert(atom::index(a));
                    }
                    Kind::Cos | Kind::Sin => {
                        let j = atom::index(a);
                        joints.extend(start_in(&bl, j)..=j);
                    }
                    Kind::Qd => {
                        qds.insert(atom::index(a));
                    }
                    Kind::Param => {}
                }
            }
        }
        let mut out = Expr::zero();
        for i in joints {
            out += self.diff_q(i) * Expr::qd(i);
        }
        for i in qds {
            out += self.diff_qd(i) * Expr::qdd(i);
        }
        Ok(out)
    }

    /// Replaces the parameter `name` by `value` everywhere.
    pub fn subs(&self, name: &str, value: &Expr) -> Expr {
        let Some(a) = atom::find_param(name) else {
            return self.clone();
        };
        // Group the terms by the exponent of `a`: Σ_e rest_e · value^e.
        let w = atom::weight(a);
        let mut by_exp: BTreeMap<u32, Acc> = BTreeMap::new();
        let mut buf = Vec::new();
        for (m, c) in self.iter() {
            let e = m.exp_of(a);
            atom::set_exp(m.factors(), a, 0, &mut buf);
            let h = m.hash.wrapping_sub((e as u64).wrapping_mul(w));
            by_exp
                .entry(e)
                .or_insert_with(|| Acc::with_capacity(16))
                .add_raw(h, &buf, c.clone());
        }
        let mut out = Expr::zero();
        let mut pow = Expr::one();
        let mut pow_e = 0;
        for (e, terms) in by_exp {
            while pow_e < e {
                pow = &pow * value;
                pow_e += 1;
            }
            out += terms.finish().relabel(self.basis) * &pow;
        }
        out
    }

    /// The values of all atoms of the expression at `point`, sorted by atom.
    fn atom_values(&self, point: &Point) -> Result<Vec<(Atom, f64)>, SymbolicError> {
        // The distinct atoms, kept sorted as they are met (a value has few distinct
        // atoms and many factors: no sort of all factors).
        let mut atoms: Vec<Atom> = Vec::new();
        for (m, _) in self.iter() {
            for a in m.atoms() {
                if let Err(k) = atoms.binary_search(&a) {
                    atoms.insert(k, a);
                }
            }
        }
        let bl = basis::blocks(self.basis);
        atoms
            .into_iter()
            .map(|a| Ok((a, point.value(a, &bl)?)))
            .collect()
    }

    /// The value at `point`. Missing or non-finite values are errors.
    pub fn eval(&self, point: &Point) -> Result<f64, SymbolicError> {
        self.eval_with(point, |c, v| c * v)
    }

    /// `Σ |c_k| |monomial_k(point)|`: the scale of the floating-point evaluation
    /// (its rounding error is about `ε` times this), for relative tolerances.
    pub fn eval_magnitude(&self, point: &Point) -> Result<f64, SymbolicError> {
        self.eval_with(point, |c, v| (c * v).abs())
    }

    /// The value at `point` and `Σ |c_k| |monomial_k(point)|` ([`Expr::eval`] and
    /// [`Expr::eval_magnitude`]) in one pass over the terms.
    pub fn eval_with_magnitude(&self, point: &Point) -> Result<(f64, f64), SymbolicError> {
        let mut magnitude = 0.0;
        let value = self.eval_with(point, |c, v| {
            let t = c * v;
            magnitude += t.abs();
            t
        })?;
        Ok((value, magnitude))
    }

    fn eval_with(
        &self,
        point: &Point,
        mut f: impl FnMut(f64, f64) -> f64,
    ) -> Result<f64, SymbolicError> {
        let vals = self.atom_values(point)?;
        let look = |a: Atom| vals[vals.binary_search_by_key(&a, |&(b, _)| b).unwrap_or(0)].1;
        let mut sum = 0.0;
        for (m, c) in self.iter() {
            let mut v = 1.0;
            for &fa in m.factors() {
                let x = look(f_atom(fa));
                v *= match f_exp(fa) {
                    1 => x,
                    e => x.powi(e as i32),
                };
            }
            sum += f(c.to_f64(), v);
        }
        Ok(sum)
    }

    /// The symbols the value depends on (`cos q_i`, `sin q_i` count as `q_i`).
    pub fn symbols(&self) -> BTreeSet<Symbol> {
        let mut atoms: Vec<Atom> = self.iter().flat_map(|(m, _)| m.atoms()).collect();
        atoms.sort_unstable();
        atoms.dedup();
        let bl = basis::blocks(self.basis);
        let mut out = BTreeSet::new();
        let mut angles = BTreeSet::new();
        for a in atoms {
            match kind(a) {
                Kind::Cos | Kind::Sin => {
                    let j = atom::index(a);
                    angles.extend(start_in(&bl, j)..=j);
                }
                _ => {
                    out.insert(symbol_of(a));
                }
            }
        }
        for i in angles {
            if out.contains(&Symbol::Q(i)) || self.depends_on_q(i) {
                out.insert(Symbol::Q(i));
            }
        }
        out
    }

    /// True when the value depends on `q_i` (through `q_i`, `cos q_i` or `sin q_i`, or
    /// an absolute angle containing `q_i`).
    ///
    /// In the default basis this is read off the atoms (the normal form has no
    /// hidden cancellations). With absolute angles a value can contain atoms of `q_i`
    /// and still not depend on it (`cos φ_2 cos φ_1 + sin φ_2 sin φ_1 = cos q_2`), so
    /// there the answer is whether `∂/∂q_i` is exactly zero.
    pub fn depends_on_q(&self, i: u32) -> bool {
        let bl = basis::blocks(self.basis);
        let in_block = |a: Atom| {
            let j = atom::index(a);
            matches!(kind(a), Kind::Cos | Kind::Sin) && start_in(&bl, j) <= i && i <= j
        };
        let single = |a: Atom| matches!(kind(a), Kind::Cos | Kind::Sin) && atom::index(a) == i;
        let q = atom(Kind::Q, i);
        if self.iter().any(|(m, _)| m.atoms().any(|a| a == q)) {
            return true;
        }
        let trig = self.iter().any(|(m, _)| m.atoms().any(in_block));
        if !trig {
            return false;
        }
        if block_of(&bl, i).is_none() {
            return self.iter().any(|(m, _)| m.atoms().any(single));
        }
        !self.diff_q(i).is_zero()
    }

    /// True when the value depends on the symbol `s`.
    pub fn depends_on(&self, s: &Symbol) -> bool {
        self.symbols().contains(s)
    }
}
