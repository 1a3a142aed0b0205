//! What the robot kinds share: a random 2–3 DoF robot, its exact derived model, a seed
//! for the numeric re-verification, and the robot's description on the sheet.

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
    let n = rng.random_range(2..=3);
    let spatial = rng.random_bool(0.5);
    let model = random_robot(rng, n, spatial, ctx.id);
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
