//! Code export of the verified model: M(q), c(q, q̇), g(q), u = M q̈ + c + g and the
//! forward dynamics q̈ = M⁻¹(u − c − g) as straight-line C, Python (NumPy), Rust or
//! MATLAB/Octave code.
//!
//! The exact model of [`crate::lagrange`] (its polynomials in `cos`, `sin` of the joint
//! or absolute angles, the velocities and the parameters) becomes one expression DAG
//! ([`dag`]): each polynomial is factored by greedy Horner steps, equal sub-expressions
//! are one node across every exported function, each cosine and sine of an angle is one
//! node, u is built from the nodes of M, c and g, and forward dynamics from an unrolled
//! Cholesky factorization of the nodes of M. The DAG is then evaluated at random states
//! and compared with the numeric algorithms ([`crate::dynamics::crba`],
//! [`crate::dynamics::coriolis_vector`], [`crate::dynamics::gravity`],
//! [`crate::dynamics::rnea`], [`crate::dynamics::forward_dynamics`]); a difference above
//! the tolerance is an error, never output. The emitters ([`emit`]) only print the DAG.

pub mod batch;
pub mod dag;
pub mod emit;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::dynamics::{self, Data, NumericModel};
use crate::lagrange::{DeriveError, DeriveOptions, SymbolicData, derive};
use crate::regressor::{Parametrization, RegressorError};
use crate::robot::{JointKind, Model, ModelError};
use crate::symbolic::{AngleBasis, AtomName, Budget, Expr};
use dag::{Dag, Horner, Input, NodeId, OpCount, Poly};

/// A quantity that can be exported (the `--what` names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// The inertia matrix M(q), N × N.
    M,
    /// The velocity terms c(q, q̇) = q̇ᵀ C_k q̇ per joint.
    C,
    /// The gravity terms g(q).
    G,
    /// c(q, q̇) + g(q) in one function (the torque at rest acceleration).
    Cg,
    /// Inverse dynamics u = M(q) q̈ + c(q, q̇) + g(q).
    U,
    /// Forward dynamics q̈ = M(q)⁻¹ (u − c − g), by Cholesky.
    Fd,
    /// The Christoffel matrices C_k(q), entry (i, j) = c_kij, N × N × N.
    Christoffel,
    /// The factorization matrix S(q, q̇), s_kj = Σ_i c_kij q̇_i (Ṁ − 2S skew), N × N.
    S,
    /// The regressor Y(q, q̇, q̈) of the minimal parametrization u = Y a, N × P.
    Y,
    /// The P coefficients a of the regressor (exported with Y).
    A,
}

impl Quantity {
    /// Every quantity, in the order of the generated files.
    pub const ALL: [Quantity; 10] = [
        Quantity::M,
        Quantity::C,
        Quantity::G,
        Quantity::Cg,
        Quantity::U,
        Quantity::Fd,
        Quantity::Christoffel,
        Quantity::S,
        Quantity::Y,
        Quantity::A,
    ];

    /// The quantities exported by default (`cg` only on request).
    pub const DEFAULT: [Quantity; 5] = [
        Quantity::M,
        Quantity::C,
        Quantity::G,
        Quantity::U,
        Quantity::Fd,
    ];

    /// The name of the quantity and of its generated function (`M`, `c`, `g`, `u`, `fd`).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::M => "M",
            Quantity::C => "c",
            Quantity::G => "g",
            Quantity::Cg => "cg",
            Quantity::U => "u",
            Quantity::Fd => "fd",
            Quantity::Christoffel => "Ck",
            Quantity::S => "S",
            Quantity::Y => "Y",
            Quantity::A => "a",
        }
    }

    /// The name of the generated Rust function (snake case: `m`, `ck`, `s`, `y`, `a`).
    pub fn rust_name(self) -> String {
        self.name().to_lowercase()
    }

    /// The arguments of the generated function, in order (`p` last with `--params`).
    pub fn args(self) -> &'static [Arg] {
        match self {
            Quantity::M | Quantity::G | Quantity::Christoffel => &[Arg::Q],
            Quantity::C | Quantity::Cg | Quantity::S => &[Arg::Q, Arg::Qd],
            Quantity::U | Quantity::Y => &[Arg::Q, Arg::Qd, Arg::Qdd],
            Quantity::A => &[],
            Quantity::Fd => &[Arg::Q, Arg::Qd, Arg::Tau],
        }
    }

    /// What the function computes, for its doc comment.
    pub fn describe(self) -> &'static str {
        match self {
            Quantity::M => "the inertia matrix M(q), N x N, row-major",
            Quantity::C => "the velocity terms c(q, qd) (Coriolis and centrifugal)",
            Quantity::G => "the gravity terms g(q)",
            Quantity::Cg => "c(q, qd) + g(q), the generalized force at zero acceleration",
            Quantity::U => "inverse dynamics u = M(q) qdd + c(q, qd) + g(q)",
            Quantity::Fd => {
                "forward dynamics qdd = M(q)^-1 (tau - c(q, qd) - g(q)), by Cholesky (NaN if M is not positive definite)"
            }
            Quantity::Christoffel => {
                "the Christoffel matrices C_k(q), c_kij = (dm_kj/dq_i + dm_ki/dq_j - dm_ij/dq_k) / 2, so c_k = qd^T C_k qd; N x N x N, row-major: c_kij at index (k N + i) N + j (k, i, j from 0)"
            }
            Quantity::S => {
                "the factorization matrix S(q, qd), s_kj = sum_i c_kij qd_i, so c = S qd and Mdot - 2 S is skew-symmetric; N x N, row-major"
            }
            Quantity::Y => {
                "the regressor Y(q, qd, qdd) of the minimal parametrization u = Y a; N x P, row-major (P coefficients, see a)"
            }
            Quantity::A => {
                "the P coefficients a of the regressor, u = Y(q, qd, qdd) a (products of the robot's parameters)"
            }
        }
    }

    /// Parses a `--what` name (`C` is the Christoffel matrices, as `Ck`).
    pub fn parse(s: &str) -> Option<Quantity> {
        if s == "C" {
            return Some(Quantity::Christoffel);
        }
        Quantity::ALL.into_iter().find(|q| q.name() == s)
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An argument of a generated function: a vector of N joint values (or of the
/// parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arg {
    Q,
    Qd,
    Qdd,
    Tau,
    P,
}

impl Arg {
    pub fn name(self) -> &'static str {
        match self {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::P => "p",
        }
    }
}

/// One generated function: its quantity and output nodes (row-major for M).
#[derive(Debug, Clone)]
pub struct Function {
    pub quantity: Quantity,
    pub outputs: Vec<NodeId>,
    /// Operations after common sub-expression elimination.
    pub ops: OpCount,
}

/// What the export checked before anything was written.
#[derive(Debug, Clone)]
pub struct ExportCheck {
    /// Random states of the comparison.
    pub points: usize,
    pub seed: u64,
    /// Largest relative difference per quantity (see [`TOLERANCE`]).
    pub max_rel: BTreeMap<Quantity, f64>,
}

impl ExportCheck {
    /// One sentence for the header of the generated code.
    pub fn sentence(&self) -> String {
        let worst = self.max_rel.values().copied().fold(0.0, f64::max);
        let names: Vec<&str> = self
            .max_rel
            .keys()
            .map(|q| match q {
                Quantity::M => "M against CRBA",
                Quantity::C => "c against Newton-Euler",
                Quantity::G => "g against the gravity pass",
                Quantity::Cg => "c + g against Newton-Euler",
                Quantity::U => "u against RNEA",
                Quantity::Fd => "fd against CRBA + Cholesky forward dynamics",
                Quantity::Christoffel => "C_k against the Christoffel symbols of the CRBA partials",
                Quantity::S => "S against the factorization matrix from them",
                Quantity::Y => "Y a against RNEA",
                Quantity::A => "a against the exact coefficients",
            })
            .collect();
        format!(
            "this code's expression graph was evaluated at {} random states (seed {}) and compared with dynbook's numeric algorithms ({}); largest relative difference {:.1e}, tolerance {:.0e}",
            self.points,
            self.seed,
            names.join(", "),
            worst,
            TOLERANCE
        )
    }
}

/// A verified export: the DAG and its functions.
#[derive(Debug, Clone)]
pub struct Export {
    /// The robot's name (from the file) and the identifier used in the code.
    pub robot: String,
    pub ident: String,
    pub source: String,
    pub n: usize,
    pub kinds: Vec<JointKind>,
    /// With `--params`: the parameter names in argument order; empty otherwise.
    pub params: Vec<String>,
    /// The numbers the parameters had in the file (the check used them).
    pub param_values: Vec<f64>,
    /// With Y: the number P of regressor coefficients, and their values for the file's
    /// numbers (exact, rounded once); 0 and empty otherwise.
    pub coefficients: usize,
    pub coefficient_values: Vec<f64>,
    pub dag: Dag,
    pub functions: Vec<Function>,
    /// The operations of all functions together (each shared node once).
    pub total_ops: OpCount,
    pub check: ExportCheck,
}

/// Errors of the export.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Derive(#[from] DeriveError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Regressor(#[from] RegressorError),
    #[error("{file}: parameter {name}: {rule}")]
    Param {
        file: String,
        name: String,
        rule: String,
    },
    #[error(
        "{file}: the generated {quantity} differs from dynbook's numeric algorithms at state {state} (entry {entry}: {got:e} against {expected:e}, relative difference {rel:.2e} above {tol:.0e}); nothing was written"
    )]
    Mismatch {
        file: String,
        quantity: Quantity,
        state: usize,
        entry: usize,
        got: f64,
        expected: f64,
        rel: f64,
        tol: f64,
    },
}

/// Options of [`export`].
#[derive(Debug, Clone)]
pub struct ExportOptions {
    /// The quantities to export (each once, in [`Quantity::ALL`] order).
    pub what: Vec<Quantity>,
    /// Keep the parameters symbolic: they become an argument `p`.
    pub params: bool,
    /// Random states of the check, and their seed.
    pub points: usize,
    pub seed: u64,
    /// Identifier prefix of the generated names (default: from the file name).
    pub ident: Option<String>,
    /// The angles the trigonometric values are computed of.
    pub angles: Angles,
}

/// Which angles the cosines and sines of the generated code are of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Angles {
    /// The cheaper of the two below by operation count after CSE (the default).
    #[default]
    Auto,
    /// `cos q_i`, `sin q_i` only: the angle sums of planar sub-chains expanded by the
    /// addition formulas.
    Joint,
    /// The derivation's basis: `cos(q_a + ⋯ + q_j)` of a planar sub-chain computed
    /// directly from the sum of the angles.
    Absolute,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            what: Quantity::DEFAULT.to_vec(),
            params: false,
            points: 20,
            seed: 1,
            ident: None,
            angles: Angles::Auto,
        }
    }
}

/// Relative tolerance of the check of the DAG against the numeric algorithms, on the
/// scale of the quantity (the largest entry of M; for c, g and u together the largest
/// generalized force; for q̈ the largest acceleration). Both sides are f64
/// computations of the same exact value: the DAG sums the expanded polynomial (a few
/// hundred to a few thousand operations, each with a relative error of 2^-53 ≈ 1.1e-16
/// of its terms, which are at most a few hundred times the result for the shipped
/// robots), the recursive algorithms take O(N) matrix products. Their measured
/// difference is below 1e-13 for every shipped robot; 1e-9 leaves four decades of
/// margin while a wrong coefficient, a missing or an extra term changes the result by
/// far more (every term of a physical model contributes at least ~1e-6 of the scale
/// at a random state).
pub const TOLERANCE: f64 = 1e-9;

/// The identifier of a robot for the generated names: the file stem, lowercased, with
/// every character outside `[a-z0-9_]` replaced by `_` (and a leading `r` when it would
/// start with a digit).
pub fn identifier(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            let c = c.to_ascii_lowercase();
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'r');
    }
    s
}

/// Derives, builds, and verifies the export of `model`. With Y among the quantities the
/// minimal parametrization of [`crate::regressor::regressor`] (exact, checked) is found
/// from the symbolic derivation; a is then the coefficients at the file's numbers
/// (without `--params`) or polynomials in `p`.
pub fn export(model: &Model, opts: &ExportOptions) -> Result<Export, ExportError> {
    let mut opts = opts.clone();
    if opts.what.contains(&Quantity::Y) && !opts.what.contains(&Quantity::A) {
        opts.what.push(Quantity::A);
    }
    let derived = derive(
        model,
        DeriveOptions {
            numeric: !opts.params,
            points: 2,
            ..DeriveOptions::default()
        },
    )?;
    let par = if opts.what.contains(&Quantity::Y) || opts.what.contains(&Quantity::A) {
        let symbolic = if opts.params {
            None
        } else {
            Some(derive(
                model,
                DeriveOptions {
                    numeric: false,
                    points: 2,
                    ..DeriveOptions::default()
                },
            )?)
        };
        let d = symbolic.as_ref().unwrap_or(&derived);
        Some(crate::regressor::regressor(d, &model.source, Budget::current())?.parametrization)
    } else {
        None
    };
    let numeric = model.numeric(&BTreeMap::new())?;
    let mut ex = build_with(model, &derived.data, par.as_ref(), &opts)?;
    ex.check = verify(&ex, &numeric, opts.points, opts.seed)?;
    Ok(ex)
}

/// The dimensions of the output of `q` (row-major): M N × N, C_k N × N × N, S N × N,
/// Y N × P, a P, the others N.
pub fn dims(ex: &Export, q: Quantity) -> Vec<usize> {
    let n = ex.n;
    match q {
        Quantity::M | Quantity::S => vec![n, n],
        Quantity::Christoffel => vec![n, n, n],
        Quantity::Y => vec![n, ex.coefficients],
        Quantity::A => vec![ex.coefficients],
        Quantity::C | Quantity::G | Quantity::Cg | Quantity::U | Quantity::Fd => vec![n],
    }
}

/// The parameter names of the exact model's outputs, sorted.
fn param_names(data: &SymbolicData, par: Option<&Parametrization>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let a = par.map(|p| p.a.as_slice()).unwrap_or(&[]);
    for e in data
        .m
        .iter()
        .chain(data.c.iter())
        .chain(data.g.iter())
        .chain(a)
    {
        for (m, _) in e.monomials_in_basis() {
            for (a, _) in m.0 {
                if let AtomName::Param(p) = a {
                    out.insert(p);
                }
            }
        }
    }
    out
}

/// Builds the DAG and the functions of `opts.what` from the exact model `data` (not
/// yet verified: [`export`] verifies, tests call this on a deliberately wrong model).
///
/// The polynomials are read twice, once in the derivation's angle basis (absolute
/// angles of planar sub-chains, see [`crate::symbolic::AngleBasis`]) and once over
/// `cos q_i`, `sin q_i`; the DAG with fewer operations is kept (the joint angles win
/// for short planar chains, where `cos q_2` is one atom but `cos φ_1 cos φ_2 + sin φ_1
/// sin φ_2` four products; the absolute angles for long ones).
pub fn build(
    model: &Model,
    data: &SymbolicData,
    opts: &ExportOptions,
) -> Result<Export, ExportError> {
    build_with(model, data, None, opts)
}

/// [`build`] with the parametrization `par` of the regressor (needed for Y and a).
pub fn build_with(
    model: &Model,
    data: &SymbolicData,
    par: Option<&Parametrization>,
    opts: &ExportOptions,
) -> Result<Export, ExportError> {
    match opts.angles {
        Angles::Joint => build_in(model, data, par, opts, true),
        Angles::Absolute => build_in(model, data, par, opts, false),
        Angles::Auto => {
            let own = build_in(model, data, par, opts, false)?;
            let joint = build_in(model, data, par, opts, true)?;
            Ok(if joint.total_ops.total() <= own.total_ops.total() {
                joint
            } else {
                own
            })
        }
    }
}

fn build_in(
    model: &Model,
    data: &SymbolicData,
    par: Option<&Parametrization>,
    opts: &ExportOptions,
    joint_angles: bool,
) -> Result<Export, ExportError> {
    let n = data.n;
    let params: Vec<String> = param_names(data, par.filter(|_| opts.params))
        .into_iter()
        .collect();
    let wants_regressor = opts.what.contains(&Quantity::Y) || opts.what.contains(&Quantity::A);
    let par = match par {
        Some(p) => Some(p),
        None if wants_regressor => {
            return Err(ExportError::Param {
                file: model.source.clone(),
                name: "Y".to_owned(),
                rule: "the regressor needs the parametrization (crate::export::export finds it)"
                    .to_owned(),
            });
        }
        None => None,
    };
    let coefficient_values = match par {
        Some(p) => crate::regressor::values(&p.a, model)?,
        None => Vec::new(),
    };
    let mut param_values = Vec::with_capacity(params.len());
    if !params.is_empty() {
        let values = model.symbol_values(&BTreeMap::new())?;
        for p in &params {
            match values.get(p) {
                Some(v) => param_values.push(*v),
                None => {
                    return Err(ExportError::Param {
                        file: model.source.clone(),
                        name: p.clone(),
                        rule: "has no number in [values], which the check of the export needs"
                            .to_owned(),
                    });
                }
            }
        }
    }
    let mut dag = Dag::new();
    let param_index: BTreeMap<&str, usize> = params
        .iter()
        .enumerate()
        .map(|(k, p)| (p.as_str(), k))
        .collect();
    // Velocities and accelerations are factored out first.
    let first: Vec<NodeId> = (0..n)
        .flat_map(|i| [Input::Qd(i), Input::Qdd(i)])
        .map(|i| dag.input(i))
        .collect();
    // Every value in one basis (the regressor comes from another derivation, whose
    // basis may differ), so that each angle has one cosine and one sine.
    let target = if joint_angles {
        AngleBasis::joint_angles()
    } else {
        data.m[(0, 0)].basis()
    };
    let polys = |e: &Expr, dag: &mut Dag| -> Poly {
        let converted;
        let e = if e.basis() != target {
            converted = e.to_basis(&target);
            &converted
        } else {
            e
        };
        let blocks = e.basis().blocks();
        let start = |j: u32| -> u32 {
            blocks
                .iter()
                .find(|&&(a, b)| a <= j && j <= b)
                .map_or(j, |&(a, _)| a)
        };
        let mut p: Poly = Vec::new();
        for (m, c) in e.monomials_in_basis() {
            let mut f: Vec<(NodeId, u32)> =
                m.0.iter()
                    .map(|(a, k)| {
                        let id = match a {
                            AtomName::Param(name) => {
                                dag.input(Input::Param(param_index[name.as_str()]))
                            }
                            AtomName::Q(i) => dag.input(Input::Q(*i as usize - 1)),
                            AtomName::Qd(i) => dag.input(Input::Qd(*i as usize - 1)),
                            AtomName::Qdd(i) => dag.input(Input::Qdd(*i as usize - 1)),
                            AtomName::Cos(j) | AtomName::Sin(j) => {
                                // The angle of the atom: q_j, or φ_j = q_a + ⋯ + q_j in a block.
                                let mut angle = dag.input(Input::Q(start(*j) as usize - 1));
                                for i in start(*j) + 1..=*j {
                                    let qi = dag.input(Input::Q(i as usize - 1));
                                    angle = dag.add(angle, qi);
                                }
                                if matches!(a, AtomName::Cos(_)) {
                                    dag.cos(angle)
                                } else {
                                    dag.sin(angle)
                                }
                            }
                        };
                        (id, *k)
                    })
                    .collect();
            f.sort();
            p.push((f, c));
        }
        p.sort();
        p
    };
    let m_polys: Vec<Poly> = data.m.iter().map(|e| polys(e, &mut dag)).collect();
    let c_polys: Vec<Poly> = data.c.iter().map(|e| polys(e, &mut dag)).collect();
    let g_polys: Vec<Poly> = data.g.iter().map(|e| polys(e, &mut dag)).collect();
    let wants = |q: Quantity| opts.what.contains(&q);
    // C_k row-major [k][i][j] and S row-major, only when asked for (N³ polynomials).
    let ck_polys: Vec<Poly> = if wants(Quantity::Christoffel) {
        let mut v = Vec::with_capacity(n * n * n);
        for ck in &data.christoffel {
            for i in 0..n {
                for j in 0..n {
                    v.push(polys(&ck[(i, j)], &mut dag));
                }
            }
        }
        v
    } else {
        Vec::new()
    };
    let s_polys: Vec<Poly> = if wants(Quantity::S) {
        (0..n * n)
            .map(|k| polys(&data.s[(k / n, k % n)], &mut dag))
            .collect()
    } else {
        Vec::new()
    };
    let (y_polys, a_polys): (Vec<Poly>, Vec<Poly>) = match par {
        Some(p) => {
            let cols = p.a.len();
            let y = (0..n * cols)
                .map(|k| polys(&p.y[(k / cols, k % cols)], &mut dag))
                .collect();
            let a = if params.is_empty() {
                Vec::new()
            } else {
                p.a.iter().map(|e| polys(e, &mut dag)).collect()
            };
            (y, a)
        }
        None => (Vec::new(), Vec::new()),
    };
    let mut h = Horner::new(&mut dag, &first);
    // nalgebra stores column-major; M is symmetric, and equal polynomials are one node.
    let m_nodes: Vec<NodeId> = m_polys.iter().map(|p| h.build(p)).collect();
    let m = DMatrix::from_column_slice(n, n, &m_nodes);
    let c: Vec<NodeId> = c_polys.iter().map(|p| h.build(p)).collect();
    let g: Vec<NodeId> = g_polys.iter().map(|p| h.build(p)).collect();
    let ck: Vec<NodeId> = ck_polys.iter().map(|p| h.build(p)).collect();
    let s_nodes: Vec<NodeId> = s_polys.iter().map(|p| h.build(p)).collect();
    let y: Vec<NodeId> = y_polys.iter().map(|p| h.build(p)).collect();
    let mut a: Vec<NodeId> = a_polys.iter().map(|p| h.build(p)).collect();
    drop(h);
    if params.is_empty() {
        // Without --params the coefficients are numbers: exact, rounded once.
        a = coefficient_values.iter().map(|&x| dag.konst(x)).collect();
    }
    let m_rows: Vec<NodeId> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)])
        .collect();

    let mut functions = Vec::new();
    for &q in &Quantity::ALL {
        if !opts.what.contains(&q) {
            continue;
        }
        let outputs = match q {
            Quantity::M => m_rows.clone(),
            Quantity::C => c.clone(),
            Quantity::G => g.clone(),
            Quantity::Cg => (0..n).map(|i| dag.add(c[i], g[i])).collect(),
            Quantity::U => (0..n)
                .map(|i| {
                    let terms: Vec<NodeId> = (0..n)
                        .map(|j| {
                            let a = dag.input(Input::Qdd(j));
                            dag.mul(m[(i, j)], a)
                        })
                        .collect();
                    let s = dag.sum(&terms);
                    let s = dag.add(s, c[i]);
                    dag.add(s, g[i])
                })
                .collect(),
            Quantity::Fd => forward_dynamics(&mut dag, &m, &c, &g),
            Quantity::Christoffel => ck.clone(),
            Quantity::S => s_nodes.clone(),
            Quantity::Y => y.clone(),
            Quantity::A => a.clone(),
        };
        let ops = dag.count(&outputs);
        functions.push(Function {
            quantity: q,
            outputs,
            ops,
        });
    }
    let all: Vec<NodeId> = functions
        .iter()
        .flat_map(|f| f.outputs.iter().copied())
        .collect();
    let total_ops = dag.count(&all);
    let stem = std::path::Path::new(&model.source)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| model.name.clone());
    Ok(Export {
        robot: model.name.clone(),
        ident: identifier(opts.ident.as_deref().unwrap_or(&stem)),
        source: model.source.clone(),
        n,
        kinds: data.kinds.clone(),
        params,
        param_values,
        coefficients: par.map_or(0, |p| p.a.len()),
        coefficient_values,
        dag,
        functions,
        total_ops,
        check: ExportCheck {
            points: 0,
            seed: opts.seed,
            max_rel: BTreeMap::new(),
        },
    })
}

/// q̈ = M⁻¹ (τ − c − g) as nodes: M = L Lᵀ (Cholesky, L lower triangular), then
/// L y = τ − c − g and Lᵀ q̈ = y (Featherstone 2008 §6.1, unrolled).
#[allow(clippy::needless_range_loop)] // the index formulas of the factorization
fn forward_dynamics(dag: &mut Dag, m: &DMatrix<NodeId>, c: &[NodeId], g: &[NodeId]) -> Vec<NodeId> {
    let n = c.len();
    let mut l = vec![vec![0usize; n]; n];
    // The reciprocals 1 / L_jj: N divisions, the rest products.
    let mut r = vec![0usize; n];
    let one = dag.konst(1.0);
    for j in 0..n {
        let mut d = m[(j, j)];
        for &ljk in &l[j][..j] {
            let sq = dag.mul(ljk, ljk);
            d = dag.sub(d, sq);
        }
        let d = dag.sqrt(d);
        l[j][j] = d;
        r[j] = dag.div(one, d);
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for (&lik, &ljk) in l[i][..j].iter().zip(&l[j][..j]) {
                let p = dag.mul(lik, ljk);
                s = dag.sub(s, p);
            }
            l[i][j] = dag.mul(s, r[j]);
        }
    }
    let mut y = vec![0usize; n];
    for i in 0..n {
        let tau = dag.input(Input::Tau(i));
        let mut s = dag.sub(tau, c[i]);
        s = dag.sub(s, g[i]);
        for k in 0..i {
            let p = dag.mul(l[i][k], y[k]);
            s = dag.sub(s, p);
        }
        y[i] = dag.mul(s, r[i]);
    }
    let mut x = vec![0usize; n];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            let p = dag.mul(l[k][i], x[k]);
            s = dag.sub(s, p);
        }
        x[i] = dag.mul(s, r[i]);
    }
    x
}

/// A random state of the check: q, q̇, q̈ and τ (τ = u at a random q̈ of its own).
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

fn random_states(model: &NumericModel, points: usize, seed: u64) -> Vec<State> {
    let n = model.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut data = Data::new(model);
    (0..points)
        .map(|_| {
            let q: Vec<f64> = model
                .joints
                .iter()
                .map(|j| match j.kind {
                    JointKind::Revolute => {
                        rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
                    }
                    JointKind::Prismatic => rng.random_range(-1.0..1.0),
                })
                .collect();
            let mut r = |_: usize| rng.random_range(-2.0..2.0);
            let qd: Vec<f64> = (0..n).map(&mut r).collect();
            let qdd: Vec<f64> = (0..n).map(&mut r).collect();
            let acc: Vec<f64> = (0..n).map(&mut r).collect();
            let tau = dynamics::rnea(model, &mut data, &q, &qd, &acc)
                .iter()
                .copied()
                .collect();
            State { q, qd, qdd, tau }
        })
        .collect()
}

/// Evaluates the export's DAG at `points` random states and compares every function
/// with the numeric algorithms (see [`TOLERANCE`]).
pub fn verify(
    ex: &Export,
    model: &NumericModel,
    points: usize,
    seed: u64,
) -> Result<ExportCheck, ExportError> {
    let mut data = Data::new(model);
    let mut max_rel: BTreeMap<Quantity, f64> = BTreeMap::new();
    for (s, st) in random_states(model, points, seed).iter().enumerate() {
        let values = ex.dag.eval(&|i| match i {
            Input::Q(k) => st.q[k],
            Input::Qd(k) => st.qd[k],
            Input::Qdd(k) => st.qdd[k],
            Input::Tau(k) => st.tau[k],
            Input::Param(k) => ex.param_values[k],
        });
        let m: Vec<f64> = {
            let m = dynamics::crba(model, &mut data, &st.q);
            (0..ex.n)
                .flat_map(|i| (0..ex.n).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)])
                .collect()
        };
        let c: Vec<f64> = dynamics::coriolis_vector(model, &mut data, &st.q, &st.qd)
            .iter()
            .copied()
            .collect();
        let g: Vec<f64> = dynamics::gravity(model, &mut data, &st.q)
            .iter()
            .copied()
            .collect();
        let cg: Vec<f64> = c.iter().zip(&g).map(|(a, b)| a + b).collect();
        let u: Vec<f64> = dynamics::rnea(model, &mut data, &st.q, &st.qd, &st.qdd)
            .iter()
            .copied()
            .collect();
        let fd: Vec<f64> =
            match dynamics::forward_dynamics(model, &mut data, &st.q, &st.qd, &st.tau) {
                Ok(x) => x.iter().copied().collect(),
                Err(_) => vec![f64::NAN; ex.n],
            };
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let force_scale = amax(&c).max(amax(&g)).max(amax(&u));
        let wants = |q: Quantity| ex.functions.iter().any(|f| f.quantity == q);
        let n = ex.n;
        let ck: Vec<f64> = if wants(Quantity::Christoffel) {
            let cs = dynamics::christoffel(model, &mut data, &st.q);
            (0..n * n * n)
                .map(|k| cs[k / (n * n)][((k / n) % n, k % n)])
                .collect()
        } else {
            Vec::new()
        };
        let sm: Vec<f64> = if wants(Quantity::S) {
            let sm = dynamics::factorization_matrix(model, &mut data, &st.q, &st.qd);
            (0..n * n).map(|k| sm[(k / n, k % n)]).collect()
        } else {
            Vec::new()
        };
        for f in &ex.functions {
            // Y is checked through Y a (its coefficients from the DAG's a, or the exact
            // values when a is not exported), each a_j against its exact value.
            let (expected, got, scale): (Vec<f64>, Vec<f64>, Vec<f64>) = match f.quantity {
                Quantity::Y => {
                    let p = ex.coefficients;
                    let a: Vec<f64> = match ex.functions.iter().find(|f| f.quantity == Quantity::A)
                    {
                        Some(fa) => fa.outputs.iter().map(|&id| values[id]).collect(),
                        None => ex.coefficient_values.clone(),
                    };
                    let ya: Vec<f64> = (0..n)
                        .map(|k| (0..p).map(|j| values[f.outputs[k * p + j]] * a[j]).sum())
                        .collect();
                    (u.clone(), ya, vec![force_scale; n])
                }
                Quantity::A => {
                    let want = &ex.coefficient_values;
                    let top = amax(want);
                    // Each coefficient on its own scale (masses and inertias differ by
                    // decades); an exact zero on the largest one's.
                    let sc = want
                        .iter()
                        .map(|w| if *w == 0.0 { top } else { w.abs() })
                        .collect();
                    (
                        want.clone(),
                        f.outputs.iter().map(|&id| values[id]).collect(),
                        sc,
                    )
                }
                q => {
                    let (e, sc) = match q {
                        Quantity::M => (&m, amax(&m)),
                        Quantity::C => (&c, force_scale),
                        Quantity::G => (&g, force_scale),
                        Quantity::Cg => (&cg, force_scale),
                        Quantity::U => (&u, force_scale),
                        Quantity::Fd => (&fd, amax(&fd)),
                        Quantity::Christoffel => (&ck, amax(&ck)),
                        Quantity::S => (&sm, amax(&sm)),
                        Quantity::Y | Quantity::A => unreachable!("handled above"),
                    };
                    (
                        e.clone(),
                        f.outputs.iter().map(|&id| values[id]).collect(),
                        vec![sc; e.len()],
                    )
                }
            };
            let worst = max_rel.entry(f.quantity).or_insert(0.0);
            for (entry, ((&got, &want), &scale)) in
                got.iter().zip(expected.iter()).zip(&scale).enumerate()
            {
                // A quantity that is zero at the state (C_k of one joint, S at rest) is
                // compared exactly: the DAG of a zero polynomial is the constant 0.
                let rel = if scale == 0.0 {
                    if got == want { 0.0 } else { f64::INFINITY }
                } else {
                    (got - want).abs() / scale
                };
                // NaN (a failed factorization) is a mismatch too.
                if rel.is_nan() || rel > TOLERANCE {
                    return Err(ExportError::Mismatch {
                        file: ex.source.clone(),
                        quantity: f.quantity,
                        state: s + 1,
                        entry,
                        got,
                        expected: want,
                        rel,
                        tol: TOLERANCE,
                    });
                }
                *worst = worst.max(rel);
            }
        }
    }
    Ok(ExportCheck {
        points,
        seed,
        max_rel,
    })
}
