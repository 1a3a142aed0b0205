//! The course notes' structural questions Q1–Q3 for a random robot: which joints M(q)
//! depends on, whether Coriolis terms are present, whether joint 1 couples to joint 2.

use crate::page::Outcome;
use std::collections::BTreeSet;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::robot::draw_symbolic_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, entry_lines};
use crate::dynamics::{Data, NumericModel};
use crate::exercise::verify::{self, Quantity};
use crate::exercise::{Block, ExerciseError, Subject};
use crate::lagrange::facts;

/// The kind `structure`.
pub struct Structure;

impl ExerciseKind for Structure {
    fn id(&self) -> &'static str {
        "structure"
    }

    fn title(&self) -> &'static str {
        "Structure of the model (Q1–Q3)"
    }

    fn description(&self) -> &'static str {
        "the course notes' questions Q1-Q3 for a random robot"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let r = draw_symbolic_robot(ctx, rng)?;
        let (d, n, id, model) = (&r.d, r.n, ctx.id, &r.model);
        let deps: Vec<u32> = facts::inertia_dependencies(d).into_iter().collect();
        let (_, coriolis) = facts::nonzero_christoffel(d);
        // Q3 is decided by M⁻¹ (q̈ = M⁻¹u at rest without gravity): (M⁻¹)_21 is the
        // cofactor adj(M)_21 over det M, which for three joints can be non-zero while
        // m_12 vanishes. The sheets' robots have at most three joints.
        let coupled = facts::adjugate(&d.m).is_some_and(|adj| !adj[(1, 0)].is_zero());
        // Independent numeric check: perturb each q_i in the CRBA, evaluate the
        // numeric Christoffel symbols c_kij (i ≠ j) and m_12.
        let mut vrng = ChaCha8Rng::seed_from_u64(r.seed);
        let (mut num_deps, mut num_cor, mut num_coupled) = (BTreeSet::new(), false, false);
        for _ in 0..verify::POINTS {
            let (values, q, _, _) = verify::random_point(model, &mut vrng, false);
            let nm = NumericModel::from_model(model, &values)
                .map_err(|e| ctx.verification("Q1", e.to_string()))?;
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
            if let Some(inv) = m0.clone().try_inverse() {
                let inv_scale = inv.abs().max();
                num_coupled |= inv[(1, 0)].abs() > 1e-9 * inv_scale;
            }
        }
        let num_deps: Vec<u32> = num_deps.into_iter().collect();
        if num_deps != deps || num_cor == coriolis.is_empty() || num_coupled != coupled {
            return Err(ctx.verification(
                "Q1-Q3",
                "exact facts and the numeric algorithms disagree".into(),
            ));
        }
        ctx.record(
            ctx.id,
            "the answers to Q1–Q3 read off the exact model against the numeric $M$ and Christoffel symbols",
            Outcome::Agree {
                points: verify::POINTS,
            },
        );
        let mut statement = r.statement;
        statement.push(Block::Text(format!(
            "Without computing the whole model: (Q1) which joint variables does $M(q)$ depend on? (slot `{id}-Q1`, e.g. `q2, q3` or `none`) (Q2) are Coriolis terms ($c_{{kij}} \\neq 0$ with $i \\neq j$) present? (slot `{id}-Q2`, yes/no) (Q3) starting from rest, does a force $u_1$ at joint 1 alone accelerate joint 2 at a generic configuration, i.e. is $(M^{{-1}})_{{21}} \\neq 0$? (slot `{id}-Q3`, yes/no)"
        )));
        let solution = worked_solution(d, &deps, &coriolis, coupled);
        let slots = vec![
            ctx.joints_slot(
                "Q1",
                "joint variables M(q) depends on (e.g. q2, q3 or none)",
                deps,
                n,
            ),
            ctx.choice_slot(
                "Q2",
                "are Coriolis terms present? yes/no",
                !coriolis.is_empty(),
                n,
            ),
            ctx.choice_slot(
                "Q3",
                "does u_1 alone accelerate joint 2 ((M^-1)_21 != 0)? yes/no",
                coupled,
                n,
            ),
        ];
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots,
            subject: Subject::Robot(r.model),
        })))
    }
}

/// The worked answers: M entry by entry; Q1 from which entries contain each q_i (∂M/∂q_i ≠ 0);
/// Q2 from the Christoffel symbols c_kij with i ≠ j, each shown; Q3 from (M⁻¹)_21, through
/// −m_21/det M for two joints or the cofactor adj(M)_21 for three.
fn worked_solution(
    d: &crate::lagrange::SymbolicData,
    deps: &[u32],
    coriolis: &[facts::Symbol3],
    coupled: bool,
) -> Vec<Block> {
    let n = d.n;
    let mut out = vec![Block::Text(
        "The inertia matrix of this robot, entry by entry ($m_{ji} = m_{ij}$):".to_owned(),
    )];
    out.extend(entry_lines("m", &d.m, true));
    // Q1: where each joint variable appears.
    let mut q1 = Vec::new();
    for i in 1..=n as u32 {
        let entries: Vec<String> = (0..n)
            .flat_map(|r| (r..n).map(move |c| (r, c)))
            .filter(|&(r, c)| d.m[(r, c)].depends_on_q(i))
            .map(|(r, c)| format!("$m_{{{}{}}}$", r + 1, c + 1))
            .collect();
        q1.push(if entries.is_empty() {
            format!("$\\partial M/\\partial q_{i} = 0$")
        } else {
            format!("$q_{i}$ appears in {}", entries.join(", "))
        });
    }
    out.push(Block::Text(format!(
        "(Q1) Reading the entries: {}. So $M$ depends on {}. $q_1$ never appears: turning the whole chain about the first joint axis (or sliding it along) does not change how its links are arranged relative to each other, so the inertia it presents is the same (a general property).",
        q1.join("; "),
        if deps.is_empty() {
            "no joint variable (it is constant)".to_owned()
        } else {
            deps.iter()
                .map(|i| format!("$q_{i}$"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    )));
    // Q2: the Coriolis symbols.
    if coriolis.is_empty() {
        out.push(Block::Text(
            "(Q2) Every Christoffel symbol $c_{kij} = \\frac12\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)$ with $i \\ne j$ is zero, so no Coriolis terms: no.".to_owned(),
        ));
    } else {
        out.push(Block::Text(
            "(Q2) The Christoffel symbols $c_{kij} = \\frac12\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)$ with $i \\ne j$ that are not zero (each appears twice in $c_k$, as $c_{kij} = c_{kji}$), so yes:".to_owned(),
        ));
        for sym in coriolis {
            out.push(Block::Math(format!(
                "c_{{{}{}{}}} = {}",
                sym.k,
                sym.i,
                sym.j,
                sym.value.to_latex()
            )));
        }
    }
    // Q3: through M⁻¹.
    let adj21 = facts::adjugate(&d.m).map(|adj| adj[(1, 0)].clone());
    let formula = if n == 2 && d.m[(1, 0)].is_zero() {
        "(M^{-1})_{21} = -\\frac{m_{21}}{\\det M} = 0".to_owned()
    } else if n == 2 {
        format!(
            "(M^{{-1}})_{{21}} = -\\frac{{m_{{21}}}}{{\\det M}} = \\frac{{{}}}{{\\det M}}",
            (-d.m[(1, 0)].clone()).to_latex()
        )
    } else {
        match &adj21 {
            Some(a) => format!(
                "(M^{{-1}})_{{21}} = \\frac{{\\operatorname{{adj}}(M)_{{21}}}}{{\\det M}}, \\qquad \\operatorname{{adj}}(M)_{{21}} = -(m_{{21}} m_{{33}} - m_{{23}} m_{{31}}) = {}",
                a.to_latex()
            ),
            None => "(M^{-1})_{21} = \\operatorname{adj}(M)_{21}/\\det M".to_owned(),
        }
    };
    out.push(Block::Text(
        "(Q3) At rest ($\\dot q = 0$) and without gravity, $M(q)\\ddot q = u$, so $\\ddot q = M^{-1}(q)\\,u$ and a force $u_1$ alone gives $\\ddot q_2 = (M^{-1})_{21}u_1$:".to_owned(),
    ));
    out.push(Block::Math(formula));
    out.push(Block::Text(if coupled {
        "This is not identically zero, so yes: joint 2 accelerates (at every configuration where the numerator does not vanish).".to_owned()
    } else {
        "This is identically zero, so no: joint 2 stays at rest.".to_owned()
    }));
    out
}
