//! What the robot kinds share: a random 2–3 DoF robot (physical, with independent
//! joints), its exact derived model, a seed for the numeric re-verification, and the
//! robot's description on the sheet.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{Ctx, params_of};
use crate::exercise::robot::{describe, random_robot};
use crate::exercise::{Block, ExerciseError};
use crate::lagrange::{DeriveOptions, SymbolicData, derive};
use crate::robot::Model;
use crate::symbolic::Expr;

/// A random robot (2 or 3 joints, planar or spatial) and its derived model; `numeric`
/// asks the derivation for its numeric self-check as well.
pub fn draw_robot(
    ctx: &Ctx,
    rng: &mut ChaCha8Rng,
    numeric: bool,
) -> Result<(Model, SymbolicData), ExerciseError> {
    let model = draw_physical_robot(ctx, rng)?;
    let verify_seed: u64 = rng.random();
    let derived = derive(
        &model,
        DeriveOptions {
            numeric,
            points: 2,
            seed: verify_seed,
            ..Default::default()
        },
    )
    .map_err(|source| ExerciseError::Derive {
        exercise: ctx.id.to_owned(),
        source,
    })?;
    Ok((model, derived.data))
}

/// Robots drawn per exercise before giving up on one whose joints are independent.
const MAX_ROBOT_DRAWS: usize = 40;

/// Draws random robots ([`random_robot`]: 2 or 3 joints, planar or spatial) from `rng`
/// until one has independent joints ([`dependent_joint`]), at most [`MAX_ROBOT_DRAWS`]
/// times; the same seed redraws the same way. Every robot first passes the validator of
/// robot files ([`Model::numeric`]: masses, physical inertias); a draw that fails it is a
/// bug of the generator and an error, never a sheet.
pub fn draw_physical_robot(ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Model, ExerciseError> {
    let mut reason = String::new();
    for _ in 0..MAX_ROBOT_DRAWS {
        let n = rng.random_range(2..=3);
        let spatial = rng.random_bool(0.5);
        let model = random_robot(rng, n, spatial, ctx.id);
        let numeric = model
            .numeric(&Default::default())
            .map_err(|e| ExerciseError::Derive {
                exercise: ctx.id.to_owned(),
                source: e.into(),
            })?;
        match dependent_joint(&numeric) {
            None => return Ok(model),
            Some(why) => reason = why,
        }
    }
    Err(ExerciseError::Degenerate {
        exercise: ctx.id.to_owned(),
        kind: ctx.kind.id(),
        tries: MAX_ROBOT_DRAWS,
        reason,
    })
}

/// Why a robot is degenerate, if it is: the first joint whose motion is a linear
/// combination of the motions of the joints before it, at every configuration (two
/// coaxial revolute joints, two parallel prismatic joints, ...), so that the robot has
/// fewer degrees of freedom than joints and its model repeats itself (m_12 = m_22 for
/// coaxial joints 1 and 2).
///
/// Method: the joint twists S_i = (z_i, p_i × z_i) (revolute) or (0, z_i) (prismatic) in
/// the base frame ([`crate::dynamics::kinematics`]) at two fixed configurations away from
/// multiples of π/2; joint j is dependent when the 6 × j matrix [S_1 … S_j] has rank < j
/// at both (a structural dependence holds everywhere, a singular configuration only on
/// a set of measure zero). The rank cut is 1e-9 × the largest singular value: the
/// twists have entries of order 1 (unit axes, lengths of at most 1 m), a structural
/// dependence leaves a singular value at rounding level (~1e-16), and two distinct axes
/// of a drawn robot (5 cm apart or more, or at π/2) leave one above 1e-2.
pub fn dependent_joint(model: &crate::robot::NumericModel) -> Option<String> {
    use crate::dynamics::{Data, kinematics};
    let n = model.dof();
    let rank_deficient_at = |q: &[f64], j: usize| {
        let mut data = Data::new(model);
        kinematics(model, &mut data, q);
        let s = nalgebra::DMatrix::from_fn(6, j, |r, c| {
            let m = &data.motion[c];
            if r < 3 { m.w[r] } else { m.v[r - 3] }
        });
        let sv = s.singular_values();
        let max = sv.max();
        sv.iter().filter(|&&x| x > 1e-9 * max).count() < j
    };
    let qa: Vec<f64> = (0..n).map(|i| 0.7 + 0.45 * i as f64).collect();
    let qb: Vec<f64> = (0..n).map(|i| -1.1 + 0.8 * i as f64).collect();
    (2..=n)
        .find(|&j| rank_deficient_at(&qa, j) && rank_deficient_at(&qb, j))
        .map(|j| {
            format!(
                "the motion of joint {j} is a combination of those of joints 1 to {} (coaxial or parallel joints)",
                j - 1
            )
        })
}

/// A drawn robot with what the symbolic robot kinds need.
pub struct RobotDraw {
    pub model: Model,
    pub d: SymbolicData,
    /// Number of joints.
    pub n: usize,
    /// Seed of the numeric re-verification of the key.
    pub seed: u64,
    /// The parameters M(q) and g(q) use (the symbols an answer may use).
    pub symbols: Vec<String>,
    /// The robot's description (DH table, links, gravity), symbolic.
    pub statement: Vec<Block>,
}

/// Draws a robot ([`draw_robot`], symbolic) and then the verification seed.
pub fn draw_symbolic_robot(ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<RobotDraw, ExerciseError> {
    let (model, d) = draw_robot(ctx, rng, false)?;
    let seed: u64 = rng.random();
    let all: Vec<&Expr> = d.m.iter().chain(d.g.iter()).collect();
    let symbols = params_of(all);
    let statement = describe(&model, false).map_err(|e| ExerciseError::Derive {
        exercise: ctx.id.to_owned(),
        source: e.into(),
    })?;
    Ok(RobotDraw {
        n: d.n,
        model,
        d,
        seed,
        symbols,
        statement,
    })
}
