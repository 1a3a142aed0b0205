//! Drawing and verifying the variants of each kind.

use std::collections::BTreeSet;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::robot::{decimal_text, describe, hundredths_expr, random_robot};
use super::verify::{self, Quantity};
use super::{
    Block, Entry, Exercise, ExerciseError, Expected, KeySlot, Kind, NUMBER_REL_TOL, SYMBOLIC_TOL,
    Sheet,
};
use crate::dynamics::{Data, NumericModel};
use crate::lagrange::{DeriveOptions, SymbolicData, derive, facts};
use crate::rigid_body::{
    Axis, Body, Primitive, cuboid_inertia, hollow_cylinder_inertia, koenig_kinetic_energy,
    solid_cylinder_inertia, sphere_inertia, steiner,
};
use crate::robot::Model;
use crate::symbolic::{Expr, Symbol, is_skew_symmetric};

/// Largest number of exercises on one sheet.
pub const MAX_COUNT: usize = 200;

/// Draws per exercise before giving up on finding a non-degenerate, new variant.
const MAX_TRIES: usize = 40;

/// Generates a verified sheet of `count` exercises; kind `i` of the sheet is
/// `kinds[i % kinds.len()]` (all kinds when `kinds` is empty).
pub fn generate(seed: u64, count: usize, kinds: &[Kind]) -> Result<Sheet, ExerciseError> {
    if count == 0 || count > MAX_COUNT {
        return Err(ExerciseError::Count {
            count,
            max: MAX_COUNT,
        });
    }
    let kinds: Vec<Kind> = if kinds.is_empty() {
        Kind::ALL.to_vec()
    } else {
        kinds.to_vec()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut seen = BTreeSet::new();
    let mut exercises = Vec::new();
    for i in 0..count {
        let kind = kinds[i % kinds.len()];
        let id = format!("e{}", i + 1);
        let mut last = String::new();
        let mut found = None;
        for _ in 0..MAX_TRIES {
            match draw(kind, &id, &mut rng)? {
                Ok(ex) => {
                    let fingerprint = format!("{:?}{:?}", ex.kind, ex.statement);
                    if seen.insert(fingerprint) {
                        found = Some(ex);
                        break;
                    }
                    last = "duplicate of an earlier exercise".to_owned();
                }
                Err(reason) => last = reason,
            }
        }
        let ex = found.ok_or_else(|| ExerciseError::Degenerate {
            exercise: id.clone(),
            kind: kind.id(),
            tries: MAX_TRIES,
            reason: last,
        })?;
        exercises.push(ex);
    }
    Ok(Sheet { seed, exercises })
}

/// One draw: `Ok(Err(reason))` for a degenerate variant (redrawn by the caller).
type Draw = Result<Result<Exercise, String>, ExerciseError>;

fn draw(kind: Kind, id: &str, rng: &mut ChaCha8Rng) -> Draw {
    match kind {
        Kind::PrimitiveInertia => rigid(kind, id, rng),
        Kind::Steiner => rigid(kind, id, rng),
        Kind::Koenig => rigid(kind, id, rng),
        Kind::InertiaMatrix
        | Kind::Christoffel
        | Kind::Gravity
        | Kind::Factorization
        | Kind::Structure => robot_exercise(kind, id, rng),
        Kind::NumericInstance => numeric_instance(id, rng),
    }
}

// ---------------------------------------------------------------- slots

fn params_of<'a>(exprs: impl IntoIterator<Item = &'a Expr>) -> Vec<String> {
    let mut names = BTreeSet::new();
    for e in exprs {
        for s in e.symbols() {
            if let Symbol::Param(name) = s {
                names.insert(name);
            }
        }
    }
    names.into_iter().collect()
}

fn matrix_slot(
    id: String,
    kind: Kind,
    prompt: &str,
    m: &DMatrix<Expr>,
    symbols: &[String],
    dof: usize,
) -> KeySlot {
    let entries = (0..m.nrows())
        .map(|r| {
            (0..m.ncols())
                .map(|c| Entry {
                    text: m[(r, c)].to_text(),
                    latex: m[(r, c)].to_latex(),
                })
                .collect()
        })
        .collect();
    KeySlot {
        id,
        kind: kind.id().to_owned(),
        prompt: prompt.to_owned(),
        expected: Expected::Matrix {
            rows: m.nrows(),
            cols: m.ncols(),
            entries,
        },
        tolerance: SYMBOLIC_TOL,
        symbols: symbols.to_vec(),
        dof,
    }
}

/// Fixed-point text of a numeric key (6 decimals: well below the 0.1 % tolerance).
fn number_text(v: f64) -> String {
    let t = format!("{v:.6}");
    if t == "-0.000000" {
        "0.000000".to_owned()
    } else {
        t
    }
}

fn number_slot(id: String, kind: Kind, prompt: &str, value: f64, exact: Option<&Expr>) -> KeySlot {
    let text = match exact {
        Some(e) => e.to_text(),
        None => number_text(value),
    };
    let latex = match exact {
        Some(e) => e.to_latex(),
        None => number_text(value),
    };
    KeySlot {
        id,
        kind: kind.id().to_owned(),
        prompt: prompt.to_owned(),
        expected: Expected::Number { value, text, latex },
        // Absolute tolerance from the relative one; the floor keeps zero answers gradable.
        tolerance: NUMBER_REL_TOL * value.abs().max(1e-3),
        symbols: Vec::new(),
        dof: 0,
    }
}

fn choice_slot(id: String, kind: Kind, prompt: &str, yes: bool, dof: usize) -> KeySlot {
    KeySlot {
        id,
        kind: kind.id().to_owned(),
        prompt: prompt.to_owned(),
        expected: Expected::Choice {
            value: if yes { "yes" } else { "no" }.to_owned(),
            options: vec!["yes".to_owned(), "no".to_owned()],
        },
        tolerance: 0.0,
        symbols: Vec::new(),
        dof,
    }
}

fn joints_text(joints: &[u32]) -> String {
    if joints.is_empty() {
        "none".to_owned()
    } else {
        joints
            .iter()
            .map(|i| format!("q{i}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn verification(id: &str, kind: Kind, slot: &str, detail: String) -> ExerciseError {
    ExerciseError::Verification {
        exercise: id.to_owned(),
        kind: kind.id(),
        slot: slot.to_owned(),
        detail,
    }
}

/// The entries of a slot's key parsed back from their text (row-major), after checking
/// they equal `m` exactly.
fn parsed_entries(
    id: &str,
    kind: Kind,
    slot: &KeySlot,
    m: &DMatrix<Expr>,
) -> Result<Vec<Vec<Expr>>, ExerciseError> {
    let Expected::Matrix { entries, .. } = &slot.expected else {
        return Err(verification(id, kind, &slot.id, "not a matrix slot".into()));
    };
    let mut out = Vec::new();
    for (r, row) in entries.iter().enumerate() {
        let mut v = Vec::new();
        for (c, e) in row.iter().enumerate() {
            verify::roundtrip(&e.text, &m[(r, c)])
                .map_err(|d| verification(id, kind, &slot.id, d))?;
            v.push(crate::symbolic::parse(&e.text).unwrap_or_else(|_| Expr::zero()));
        }
        out.push(v);
    }
    Ok(out)
}

fn check(
    id: &str,
    kind: Kind,
    model: &Model,
    slot: &KeySlot,
    m: &DMatrix<Expr>,
    what: Quantity,
    seed: u64,
) -> Result<(), ExerciseError> {
    let entries = parsed_entries(id, kind, slot, m)?;
    verify::check_robot(model, what, &entries, seed)
        .map_err(|d| verification(id, kind, &slot.id, d))
}

fn column(v: &DVector<Expr>) -> DMatrix<Expr> {
    DMatrix::from_fn(v.len(), 1, |r, _| v[r].clone())
}

// ---------------------------------------------------------------- layout helpers

fn pmatrix(m: &DMatrix<Expr>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|r| {
            (0..m.ncols())
                .map(|c| m[(r, c)].to_latex())
                .collect::<Vec<_>>()
                .join(" & ")
        })
        .collect();
    format!(
        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// The entries of a symmetric matrix (upper triangle) or of a vector, one per equation.
fn entry_lines(name: &str, m: &DMatrix<Expr>, symmetric: bool) -> Vec<Block> {
    let mut out = Vec::new();
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            if symmetric && c < r {
                continue;
            }
            let sub = if m.ncols() == 1 {
                format!("{}", r + 1)
            } else {
                format!("{}{}", r + 1, c + 1)
            };
            out.push(Block::Math(format!(
                "{name}_{{{sub}}} = {}",
                m[(r, c)].to_latex()
            )));
        }
    }
    out
}

// ---------------------------------------------------------------- rigid bodies

/// A random primitive with dimensions in hundredths (multiples of 0.05 m), its exact
/// diagonal inertia about the CoM, and a description.
fn random_body(rng: &mut ChaCha8Rng) -> (Body, [Expr; 3], String) {
    let shape = rng.random_range(0..4);
    let mass_k = 50 * rng.random_range(1..=10); // 0.5 .. 5 kg
    let mut dim = |lo: i64, hi: i64| 5 * rng.random_range(lo..=hi);
    let m = hundredths_expr(mass_k);
    let e = |k: i64| hundredths_expr(k);
    let (prim, diag, text) = match shape {
        0 => {
            let (a, b, c) = (dim(2, 20), dim(2, 20), dim(2, 20));
            let (ea, eb, ec) = (e(a), e(b), e(c));
            (
                Primitive::Parallelepiped {
                    a: a as f64 / 100.0,
                    b: b as f64 / 100.0,
                    c: c as f64 / 100.0,
                },
                diagonal(cuboid_inertia(m.clone(), [ea, eb, ec])),
                format!(
                    "a homogeneous solid parallelepiped with sides $a = {}$ m along $x$, $b = {}$ m along $y$, $c = {}$ m along $z$",
                    decimal_text(a),
                    decimal_text(b),
                    decimal_text(c)
                ),
            )
        }
        1 => {
            let (h, r) = (dim(2, 20), dim(1, 8));
            let (eh, er) = (e(h), e(r));
            (
                Primitive::SolidCylinder {
                    h: h as f64 / 100.0,
                    r: r as f64 / 100.0,
                },
                diagonal(solid_cylinder_inertia(m.clone(), er, eh, Axis::X)),
                format!(
                    "a homogeneous solid cylinder with its axis along $x$, length $h = {}$ m and radius $r = {}$ m",
                    decimal_text(h),
                    decimal_text(r)
                ),
            )
        }
        2 => {
            let h = dim(2, 20);
            let a = dim(2, 8);
            let b = dim(1, a / 5 - 1);
            let (eh, ea, eb) = (e(h), e(a), e(b));
            (
                Primitive::HollowCylinder {
                    h: h as f64 / 100.0,
                    a: a as f64 / 100.0,
                    b: b as f64 / 100.0,
                },
                diagonal(hollow_cylinder_inertia(m.clone(), ea, eb, eh, Axis::X)),
                format!(
                    "a homogeneous hollow cylinder with its axis along $x$, length $h = {}$ m, outer radius $a = {}$ m and inner radius $b = {}$ m",
                    decimal_text(h),
                    decimal_text(a),
                    decimal_text(b)
                ),
            )
        }
        _ => {
            let r = dim(1, 10);
            let i = sphere_inertia(m.clone(), e(r));
            (
                Primitive::SolidSphere {
                    r: r as f64 / 100.0,
                },
                diagonal(i),
                format!(
                    "a homogeneous solid sphere of radius $r = {}$ m",
                    decimal_text(r)
                ),
            )
        }
    };
    let body = Body {
        mass: mass_k as f64 / 100.0,
        shape: prim,
    };
    let text = format!("{text} and mass $m = {}$ kg", decimal_text(mass_k));
    (body, diag, text)
}

/// The diagonal of a (diagonal) inertia matrix in the body frame.
fn diagonal(i: Matrix3<Expr>) -> [Expr; 3] {
    [0, 1, 2].map(|k| i[(k, k)].clone())
}

fn nice_vector(rng: &mut ChaCha8Rng, lo: i64, hi: i64) -> ([i64; 3], Vector3<Expr>) {
    let k = [0, 1, 2].map(|_| 5 * rng.random_range(lo..=hi));
    (
        k,
        Vector3::new(
            hundredths_expr(k[0]),
            hundredths_expr(k[1]),
            hundredths_expr(k[2]),
        ),
    )
}

fn vec_tex(k: &[i64; 3]) -> String {
    format!(
        "({}, {}, {})",
        decimal_text(k[0]),
        decimal_text(k[1]),
        decimal_text(k[2])
    )
}

fn to_f64(m: &Matrix3<Expr>) -> Matrix3<f64> {
    m.map(|e| {
        e.eval(&crate::symbolic::Point::new(&[], &[], &[]))
            .unwrap_or(f64::NAN)
    })
}

fn rigid(kind: Kind, id: &str, rng: &mut ChaCha8Rng) -> Draw {
    let (body, diag, text) = random_body(rng);
    let i_c = Matrix3::from_fn(|r, c| {
        if r == c {
            diag[r].clone()
        } else {
            Expr::zero()
        }
    });
    let mass = hundredths_expr((body.mass * 100.0).round() as i64);
    let dyn_m = |m: &Matrix3<Expr>| DMatrix::from_fn(3, 3, |r, c| m[(r, c)].clone());
    match kind {
        Kind::PrimitiveInertia => {
            let slot = matrix_slot(
                format!("{id}-I_c"),
                kind,
                "inertia matrix I_c about the CoM in the body frame (3x3)",
                &dyn_m(&i_c),
                &[],
                0,
            );
            parsed_entries(id, kind, &slot, &dyn_m(&i_c))?;
            verify::check_inertia(&body, &Vector3::zeros(), &to_f64(&i_c))
                .map_err(|d| verification(id, kind, &slot.id, d))?;
            Ok(Ok(Exercise {
                id: id.to_owned(),
                kind,
                title: "Inertia matrix of a primitive body".to_owned(),
                statement: vec![Block::Text(format!(
                    "Consider {text}. Give its inertia matrix $I_c$ about the centre of mass, in the body frame whose axes are the axes of symmetry (answer slot `{}`, a 3×3 matrix in kg m²).",
                    slot.id
                ))],
                solution: vec![
                    Block::Text("By symmetry the products of inertia vanish; the moments follow from the table of body inertia matrices in the course notes:".to_owned()),
                    Block::Math(format!("I_c = {}", pmatrix(&dyn_m(&i_c)))),
                ],
                slots: vec![slot],
                robot: None,
                body: Some(body),
                at: None,
            }))
        }
        Kind::Steiner => {
            let (k, r) = nice_vector(rng, -10, 10);
            if k.iter().filter(|x| **x != 0).count() < 2 {
                return Ok(Err(
                    "the shift has fewer than two non-zero components".into()
                ));
            }
            let i_o = steiner(&i_c, mass.clone(), &r);
            let slot = matrix_slot(
                format!("{id}-I_O"),
                kind,
                "inertia matrix about the point O (3x3)",
                &dyn_m(&i_o),
                &[],
                0,
            );
            parsed_entries(id, kind, &slot, &dyn_m(&i_o))?;
            let shift = Vector3::new(k[0] as f64, k[1] as f64, k[2] as f64) / 100.0;
            verify::check_inertia(&body, &shift, &to_f64(&i_o))
                .map_err(|d| verification(id, kind, &slot.id, d))?;
            Ok(Ok(Exercise {
                id: id.to_owned(),
                kind,
                title: "The Steiner theorem".to_owned(),
                statement: vec![Block::Text(format!(
                    "Consider {text}. Its centre of mass lies at $r = {}$ m from a point $O$, in axes parallel to the body axes. Give the inertia matrix $I_O$ about $O$ in these axes (slot `{}`, 3×3, kg m²).",
                    vec_tex(&k),
                    slot.id
                ))],
                solution: vec![
                    Block::Math(format!("I_c = {}", pmatrix(&dyn_m(&i_c)))),
                    Block::Text("By Steiner, $I_O = I_c + m\\,(r^T r\\,E - r\\,r^T) = I_c + m\\,S^T(r) S(r)$:".to_owned()),
                    Block::Math(format!("I_O = {}", pmatrix(&dyn_m(&i_o)))),
                ],
                slots: vec![slot],
                robot: None,
                body: Some(body),
                at: None,
            }))
        }
        _ => {
            let (kv, v_c) = nice_vector(rng, -20, 20);
            let (kw, omega) = nice_vector(rng, -40, 40);
            if kw.iter().all(|x| *x == 0) || kv.iter().all(|x| *x == 0) {
                return Ok(Err("zero velocity".into()));
            }
            let t = koenig_kinetic_energy(mass.clone(), &v_c, &omega, &i_c);
            let tv = t
                .eval(&crate::symbolic::Point::new(&[], &[], &[]))
                .unwrap_or(f64::NAN);
            let slot = number_slot(
                format!("{id}-T"),
                kind,
                "kinetic energy T in J",
                tv,
                Some(&t),
            );
            verify::roundtrip(&t.to_text(), &t).map_err(|d| verification(id, kind, &slot.id, d))?;
            let f = |k: &[i64; 3]| Vector3::new(k[0] as f64, k[1] as f64, k[2] as f64) / 100.0;
            verify::check_kinetic(&body, &f(&kv), &f(&kw), tv)
                .map_err(|d| verification(id, kind, &slot.id, d))?;
            Ok(Ok(Exercise {
                id: id.to_owned(),
                kind,
                title: "Kinetic energy by König".to_owned(),
                statement: vec![Block::Text(format!(
                    "Consider {text}. Its centre of mass moves with $v_c = {}$ m/s and it rotates with $\\omega = {}$ rad/s, both in the body frame. Give its kinetic energy $T$ (slot `{}`, in J, 0.1 % tolerance).",
                    vec_tex(&kv),
                    vec_tex(&kw),
                    slot.id
                ))],
                solution: vec![
                    Block::Math(format!("I_c = {}", pmatrix(&dyn_m(&i_c)))),
                    Block::Text("By König, $T = \\frac12 m\\,v_c^T v_c + \\frac12 \\omega^T I_c\\,\\omega$:".to_owned()),
                    Block::Math(format!("T = {} \\approx {}\\ \\mathrm{{J}}", t.to_latex(), number_text(tv))),
                ],
                slots: vec![slot],
                robot: None,
                body: Some(body),
                at: None,
            }))
        }
    }
}

// ---------------------------------------------------------------- robots

fn draw_robot(
    id: &str,
    rng: &mut ChaCha8Rng,
    numeric: bool,
) -> Result<(Model, SymbolicData, bool), ExerciseError> {
    let n = rng.random_range(2..=3);
    let spatial = rng.random_bool(0.5);
    let model = random_robot(rng, n, spatial, id);
    let verify_seed: u64 = rng.random();
    let derived = derive(
        &model,
        DeriveOptions {
            numeric,
            points: 2,
            seed: verify_seed,
        },
    )
    .map_err(|source| ExerciseError::Derive {
        exercise: id.to_owned(),
        source,
    })?;
    Ok((model, derived.data, spatial))
}

fn robot_exercise(kind: Kind, id: &str, rng: &mut ChaCha8Rng) -> Draw {
    let (model, d, _) = draw_robot(id, rng, false)?;
    let n = d.n;
    let seed: u64 = rng.random();
    let all: Vec<&Expr> = d.m.iter().chain(d.g.iter()).collect();
    let symbols = params_of(all);
    let mut statement = describe(&model, false);
    let mut solution = Vec::new();
    let mut slots = Vec::new();
    let title;
    match kind {
        Kind::InertiaMatrix => {
            if d.m.iter().all(Expr::is_constant) || d.m[(0, 1)].is_zero() {
                return Ok(Err("M is constant or has no coupling m_12".into()));
            }
            title = "The inertia matrix $M(q)$".to_owned();
            let slot = matrix_slot(
                format!("{id}-M"),
                kind,
                "inertia matrix M(q), full n x n",
                &d.m,
                &symbols,
                n,
            );
            check(id, kind, &model, &slot, &d.m, Quantity::M, seed)?;
            statement.push(Block::Text(format!(
                "Compute the kinetic energy $T$ by König and give the inertia matrix $M(q)$ ({n}×{n}, slot `{}`).",
                slot.id
            )));
            solution.push(Block::Math(format!("T = {}", d.t.to_latex())));
            solution.push(Block::Text(
                "From $T = \\frac12 \\dot q^T M(q) \\dot q$:".to_owned(),
            ));
            solution.extend(entry_lines("m", &d.m, true));
            slots.push(slot);
        }
        Kind::Christoffel => {
            if d.c.iter().all(Expr::is_zero) {
                return Ok(Err("c(q, qd) is zero".into()));
            }
            title = "Christoffel matrices $C_k$ and $c(q,\\dot q)$".to_owned();
            statement.push(Block::Text(format!(
                "Its inertia matrix is given below. Give the Christoffel matrices $C_k(q)$, $k = 1, \\dots, {n}$ (slots `{id}-C1` … `{id}-C{n}`, with entries $c_{{kij}}$) and the vector $c(q,\\dot q)$ (slot `{id}-c`)."
            )));
            statement.extend(entry_lines("m", &d.m, true));
            solution.push(Block::Text("$c_{kij} = \\frac12 \\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)$, $c_k = \\dot q^T C_k(q) \\dot q$.".to_owned()));
            for k in 0..n {
                let slot = matrix_slot(
                    format!("{id}-C{}", k + 1),
                    kind,
                    &format!("Christoffel matrix C_{} (n x n)", k + 1),
                    &d.christoffel[k],
                    &symbols,
                    n,
                );
                check(
                    id,
                    kind,
                    &model,
                    &slot,
                    &d.christoffel[k],
                    Quantity::C(k),
                    seed,
                )?;
                solution.push(Block::Math(format!(
                    "C_{} = {}",
                    k + 1,
                    pmatrix(&d.christoffel[k])
                )));
                slots.push(slot);
            }
            let c = column(&d.c);
            let slot = matrix_slot(
                format!("{id}-c"),
                kind,
                "vector c(q, qd) (n x 1)",
                &c,
                &symbols,
                n,
            );
            check(id, kind, &model, &slot, &c, Quantity::Coriolis, seed)?;
            solution.extend(entry_lines("c", &c, false));
            slots.push(slot);
        }
        Kind::Gravity => {
            if d.g.iter().all(Expr::is_zero) {
                return Ok(Err("g(q) is zero".into()));
            }
            title = "The gravity vector $g(q)$".to_owned();
            let g = column(&d.g);
            let slot = matrix_slot(
                format!("{id}-g"),
                kind,
                "gravity vector g(q) (n x 1)",
                &g,
                &symbols,
                n,
            );
            check(id, kind, &model, &slot, &g, Quantity::G, seed)?;
            statement.push(Block::Text(format!(
                "Compute the potential energy $U(q)$ and give the gravity vector $g(q) = (\\partial U / \\partial q)^T$ (slot `{}`, {n}×1).",
                slot.id
            )));
            solution.push(Block::Math(format!("U = {}", d.u.to_latex())));
            solution.extend(entry_lines("g", &g, false));
            slots.push(slot);
        }
        Kind::Factorization => {
            if d.c.iter().all(Expr::is_zero) {
                return Ok(Err("c(q, qd) is zero".into()));
            }
            let qd = DVector::from_fn(n, |i, _| Expr::qd(i as u32 + 1));
            let variant = rng.random_range(0..3);
            let (s, origin) = match (variant, &d.s_alt) {
                (1, Some(alt)) => (
                    alt.clone(),
                    "another factorization $S'$ (valid, but $\\dot M - 2S'$ is not skew-symmetric)",
                ),
                (2, _) => (
                    d.s.transpose(),
                    "the transpose $S^T$ of the Christoffel factorization",
                ),
                _ => (
                    d.s.clone(),
                    "the factorization from the Christoffel symbols, $s_{kj} = \\dot q^T c_{kj}$",
                ),
            };
            if variant == 2 && d.s.transpose() == d.s {
                return Ok(Err("S is symmetric: its transpose is no new case".into()));
            }
            let valid = &s * &qd == d.c;
            let skew = is_skew_symmetric(&(&d.mdot - &s * Expr::int(2)));
            // Independent check: S q̇ against the numeric Coriolis vector, Ṁ − 2S against
            // the numeric Ṁ, at random points.
            let mut vrng = ChaCha8Rng::seed_from_u64(seed);
            let (mut num_valid, mut num_skew) = (true, true);
            for _ in 0..verify::POINTS {
                let (values, q, qdv, point) = verify::random_point(&model, &mut vrng, false);
                let nm = NumericModel::from_model(&model, &values)
                    .map_err(|e| verification(id, kind, "S", e.to_string()))?;
                let mut data = Data::new(&nm);
                let c = verify::numeric(&nm, &mut data, Quantity::Coriolis, &q, &qdv);
                let mdot = verify::numeric(&nm, &mut data, Quantity::MDot, &q, &qdv);
                let sn = s.map(|e| e.eval(&point).unwrap_or(f64::NAN));
                let scale = 1.0
                    + s.iter()
                        .map(|e| e.eval_magnitude(&point).unwrap_or(0.0))
                        .fold(0.0, f64::max)
                        * (1.0 + qdv.iter().map(|x| x.abs()).sum::<f64>());
                let sq = &sn * DVector::from_column_slice(&qdv);
                if (0..n).any(|i| (sq[i] - c[(i, 0)]).abs() > verify::VERIFY_TOL * scale) {
                    num_valid = false;
                }
                let nmat = &mdot - &sn * 2.0;
                if (&nmat + nmat.transpose()).abs().max() > verify::VERIFY_TOL * scale * 4.0 {
                    num_skew = false;
                }
            }
            if valid != num_valid || skew != num_skew {
                return Err(verification(
                    id,
                    kind,
                    "S",
                    format!(
                        "exact (valid {valid}, skew {skew}) and numeric (valid {num_valid}, skew {num_skew}) disagree"
                    ),
                ));
            }
            title = "Is this a factorization?".to_owned();
            statement.push(Block::Text("Its inertia matrix is".to_owned()));
            statement.extend(entry_lines("m", &d.m, true));
            statement.push(Block::Text(
                "and a student proposes the matrix $S(q,\\dot q)$ with entries".to_owned(),
            ));
            statement.extend(entry_lines("s", &s, false));
            statement.push(Block::Text(format!(
                "(a) Is $S$ a valid factorization, i.e. $c(q,\\dot q) = S(q,\\dot q)\\,\\dot q$? (slot `{id}-valid`, yes/no) (b) Is $\\dot M - 2S$ skew-symmetric? (slot `{id}-skew`, yes/no)"
            )));
            solution.push(Block::Text(format!("The matrix is {origin}.")));
            solution.extend(entry_lines("c", &column(&d.c), false));
            solution.push(Block::Text(format!(
                "(a) {}: $S\\dot q$ {} $c$. (b) {}.",
                if valid { "yes" } else { "no" },
                if valid { "equals" } else { "differs from" },
                if skew {
                    "yes, $\\dot M - 2S$ is skew-symmetric"
                } else {
                    "no, $\\dot M - 2S$ is not skew-symmetric"
                }
            )));
            slots.push(choice_slot(
                format!("{id}-valid"),
                kind,
                "is S a valid factorization (c = S qd)? yes/no",
                valid,
                n,
            ));
            slots.push(choice_slot(
                format!("{id}-skew"),
                kind,
                "is Mdot - 2S skew-symmetric? yes/no",
                skew,
                n,
            ));
        }
        _ => {
            // Structure: Q1–Q3 of the course notes.
            let deps: Vec<u32> = facts::inertia_dependencies(&d).into_iter().collect();
            let (_, coriolis) = facts::nonzero_christoffel(&d);
            let coupled = !d.m[(0, 1)].is_zero();
            // Independent numeric check: perturb each q_i in the CRBA, evaluate the
            // numeric Christoffel symbols c_kij (i ≠ j) and m_12.
            let mut vrng = ChaCha8Rng::seed_from_u64(seed);
            let (mut num_deps, mut num_cor, mut num_coupled) = (BTreeSet::new(), false, false);
            for _ in 0..verify::POINTS {
                let (values, q, _, _) = verify::random_point(&model, &mut vrng, false);
                let nm = NumericModel::from_model(&model, &values)
                    .map_err(|e| verification(id, kind, "Q1", e.to_string()))?;
                let mut data = Data::new(&nm);
                let m0 = verify::numeric(&nm, &mut data, Quantity::M, &q, &[]);
                let scale = 1.0 + m0.abs().max();
                for i in 0..n {
                    let mut q2 = q.clone();
                    q2[i] += 0.7;
                    let m1 = verify::numeric(&nm, &mut data, Quantity::M, &q2, &[]);
                    if (&m1 - &m0).abs().max() > 1e-9 * scale {
                        num_deps.insert(i as u32 + 1);
                    }
                }
                for k in 0..n {
                    let ck = verify::numeric(&nm, &mut data, Quantity::C(k), &q, &[]);
                    for i in 0..n {
                        for j in 0..n {
                            if i != j && ck[(i, j)].abs() > 1e-9 * scale {
                                num_cor = true;
                            }
                        }
                    }
                }
                num_coupled |= m0[(0, 1)].abs() > 1e-9 * scale;
            }
            let num_deps: Vec<u32> = num_deps.into_iter().collect();
            if num_deps != deps || num_cor == coriolis.is_empty() || num_coupled != coupled {
                return Err(verification(
                    id,
                    kind,
                    "Q1-Q3",
                    "exact facts and the numeric algorithms disagree".into(),
                ));
            }
            title = "Structure of the model (Q1–Q3)".to_owned();
            statement.push(Block::Text(format!(
                "Without computing the whole model: (Q1) which joint variables does $M(q)$ depend on? (slot `{id}-Q1`, e.g. `q2, q3` or `none`) (Q2) are Coriolis terms ($c_{{kij}} \\neq 0$ with $i \\neq j$) present? (slot `{id}-Q2`, yes/no) (Q3) starting from rest, does a force $u_1$ at joint 1 alone accelerate joint 2 at a generic configuration, i.e. is $m_{{12}} \\neq 0$? (slot `{id}-Q3`, yes/no)"
            )));
            solution.extend(entry_lines("m", &d.m, true));
            solution.push(Block::Text(format!(
                "(Q1) {}; $q_1$ never appears, a general property (the base rotation does not change the inertia seen by the chain). (Q2) {}. (Q3) {}.",
                if deps.is_empty() { "none".to_owned() } else { deps.iter().map(|i| format!("$q_{i}$")).collect::<Vec<_>>().join(", ") },
                if coriolis.is_empty() { "no".to_owned() } else { format!("yes: {}", coriolis.iter().map(|s| format!("$c_{{{}{}{}}}$", s.k, s.i, s.j)).collect::<Vec<_>>().join(", ")) },
                if coupled { "yes, $m_{12} \\neq 0$ couples the joints" } else { "no, $m_{12} = 0$" }
            )));
            slots.push(KeySlot {
                id: format!("{id}-Q1"),
                kind: kind.id().to_owned(),
                prompt: "joint variables M(q) depends on (e.g. q2, q3 or none)".to_owned(),
                expected: Expected::Joints {
                    text: joints_text(&deps),
                    joints: deps,
                },
                tolerance: 0.0,
                symbols: Vec::new(),
                dof: n,
            });
            slots.push(choice_slot(
                format!("{id}-Q2"),
                kind,
                "are Coriolis terms present? yes/no",
                !coriolis.is_empty(),
                n,
            ));
            slots.push(choice_slot(
                format!("{id}-Q3"),
                kind,
                "does u_1 alone accelerate joint 2 (m_12 != 0)? yes/no",
                coupled,
                n,
            ));
        }
    }
    Ok(Ok(Exercise {
        id: id.to_owned(),
        kind,
        title,
        statement,
        solution,
        slots,
        robot: Some(model),
        body: None,
        at: None,
    }))
}

fn numeric_instance(id: &str, rng: &mut ChaCha8Rng) -> Draw {
    let kind = Kind::NumericInstance;
    let (model, d, _) = draw_robot(id, rng, true)?;
    let n = d.n;
    if d.m.iter().all(Expr::is_constant) || d.c.iter().all(Expr::is_zero) {
        return Ok(Err("M is constant or c is zero".into()));
    }
    let kq: Vec<i64> = (0..n).map(|_| 10 * rng.random_range(-15..=15)).collect();
    let kqd: Vec<i64> = (0..n).map(|_| 10 * rng.random_range(-10..=10)).collect();
    let q: Vec<f64> = kq.iter().map(|k| *k as f64 / 100.0).collect();
    let qd: Vec<f64> = kqd.iter().map(|k| *k as f64 / 100.0).collect();
    let point = crate::symbolic::Point::new(&q, &qd, &vec![0.0; n]);
    let values: std::collections::BTreeMap<String, f64> = model
        .values
        .iter()
        .filter_map(|(k, v)| v.constant().map(|x| (k.clone(), x)))
        .collect();
    let nm = NumericModel::from_model(&model, &values)
        .map_err(|e| verification(id, kind, "model", e.to_string()))?;
    let mut data = Data::new(&nm);
    let mut slots = Vec::new();
    let mut solution = Vec::new();
    let groups = [
        ("m", Quantity::M, d.m.clone(), true),
        ("c", Quantity::Coriolis, column(&d.c), false),
        ("g", Quantity::G, column(&d.g), false),
    ];
    for (name, what, m, sym) in groups {
        let num = verify::numeric(&nm, &mut data, what, &q, &qd);
        for r in 0..m.nrows() {
            for c in 0..m.ncols() {
                if sym && c < r {
                    continue;
                }
                let sub = if m.ncols() == 1 {
                    format!("{}", r + 1)
                } else {
                    format!("{}{}", r + 1, c + 1)
                };
                let slot_id = format!("{id}-{name}{sub}");
                let v = m[(r, c)]
                    .eval(&point)
                    .map_err(|e| verification(id, kind, &slot_id, e.to_string()))?;
                let scale = 1.0 + m[(r, c)].eval_magnitude(&point).unwrap_or(v.abs());
                if (v - num[(r, c)]).abs() > verify::VERIFY_TOL * scale {
                    return Err(verification(
                        id,
                        kind,
                        &slot_id,
                        format!("exact {v} vs numeric {}", num[(r, c)]),
                    ));
                }
                solution.push(Block::Math(format!(
                    "{name}_{{{sub}}} = {} \\approx {}",
                    m[(r, c)].to_latex(),
                    number_text(v)
                )));
                slots.push(number_slot(
                    slot_id,
                    kind,
                    &format!("{name}_{sub} at the given q, qd"),
                    v,
                    None,
                ));
            }
        }
    }
    let mut statement = describe(&model, true);
    let list = |k: &[i64]| {
        k.iter()
            .map(|x| decimal_text(*x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    statement.push(Block::Text(format!(
        "With $g_0 = 9.81$ m/s², evaluate at $q = ({})$ (rad or m) and $\\dot q = ({})$ the entries $m_{{ij}}$ ($i \\le j$) of $M(q)$, the vector $c(q,\\dot q)$ and $g(q)$ (slots `{id}-m11`, `{id}-m12`, …, `{id}-c1`, …, `{id}-g1`, …; 0.1 % tolerance).",
        list(&kq),
        list(&kqd)
    )));
    Ok(Ok(Exercise {
        id: id.to_owned(),
        kind,
        title: "A numeric instance".to_owned(),
        statement,
        solution,
        slots,
        robot: Some(model),
        body: None,
        at: Some((q, qd)),
    }))
}
