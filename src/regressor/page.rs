//! The page of a linear parametrization: each coefficient with its regressor column, the
//! link parameters it groups, and the parameters that never enter the model.

use std::collections::{BTreeMap, BTreeSet};

use super::Regressor;
use crate::lagrange::Derived;
use crate::page::{Block, Check, CheckId, Display, Page, Prose, tex};
use crate::robot::Model;
use crate::symbolic::{Expr, Monomial, Symbol};

/// Longest LaTeX of one printed expression; longer ones are replaced by a pointer to the
/// JSON output (as on the derivation pages).
const MAX_PRINT: usize = 4000;

fn latex(e: &Expr) -> String {
    let t = e.to_latex();
    if t.len() > MAX_PRINT {
        tex::too_long(e.n_terms())
    } else {
        t
    }
}

fn sym_latex(name: &str) -> String {
    Expr::try_param(name)
        .map(|e| e.to_latex())
        .unwrap_or_else(|_| tex::text(name))
}

fn params_of(e: &Expr) -> BTreeSet<String> {
    e.symbols()
        .into_iter()
        .filter_map(|s| match s {
            Symbol::Param(n) => Some(n),
            _ => None,
        })
        .collect()
}

/// Where each parameter of the robot enters: "link i", "the kinematics", "gravity",
/// "the motor of joint k".
fn roles(derived: &Derived) -> BTreeMap<String, BTreeSet<String>> {
    let chain = &derived.robot.chain;
    let mut out: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut add = |e: &Expr, role: String| {
        for p in params_of(e) {
            out.entry(p).or_default().insert(role.clone());
        }
    };
    for (i, l) in chain.links.iter().enumerate() {
        let role = format!("link {}", i + 1);
        add(&l.mass, role.clone());
        for e in l.com.iter().chain(l.inertia.iter()) {
            add(e, role.clone());
        }
    }
    for j in &chain.joints {
        for e in [&j.a, &j.d] {
            add(e, "the kinematics".to_owned());
        }
    }
    for e in chain.gravity.iter() {
        add(e, "gravity".to_owned());
    }
    for (k, m) in chain.motors.iter().enumerate() {
        if let Some((i_m, n_r)) = m {
            add(i_m, format!("the motor of joint {}", k + 1));
            add(n_r, format!("the motor of joint {}", k + 1));
        }
    }
    out
}

fn state_latex(s: &Monomial) -> String {
    if s.0.is_empty() {
        "1".to_owned()
    } else {
        s.to_expr().to_latex()
    }
}

/// The page of `r`, the parametrization of `derived` (the robot `model`).
pub fn page(model: &Model, derived: &Derived, r: &Regressor) -> Page {
    let par = &r.parametrization;
    let (n, p) = (par.tau.len(), par.a.len());
    let mut page = Page::new(
        "regressor",
        Prose::plain("Linear parametrization: ").then(Prose::user(&model.name)),
        Prose::trusted(&format!(
            "The dynamic model $u = M(q)\\ddot q + c(q,\\dot q) + g(q)$ is linear in a set of \
             dynamic coefficients: $u = Y(q,\\dot q,\\ddot q)\\,a$. Here $a$ has the minimal \
             number $p = {p}$ of entries, polynomials in the robot file's parameters, and the \
             regressor $Y$ ({n} × {p}) depends only on $q$, $\\dot q$, $\\ddot q$."
        )),
    );
    page.section(
        "How the coefficients are found",
        Some(
            "Expand every entry $u_k$ into terms and split each term into a product of \
             parameters (masses, lengths, inertias, $g_0$) and a function of the state \
             (a monomial in $q_i$, $\\cos q_i$, $\\sin q_i$, $\\dot q_i$, $\\ddot q_i$). \
             These state monomials are linearly independent functions, so the coefficient \
             of each one in $u_k$ is a polynomial in the parameters that the model fixes. \
             Going through them in a fixed order (joint $k$, then terms with $\\ddot q$, \
             with $\\dot q$ only, then gravity terms), each coefficient that is not a \
             rational combination of the previous ones becomes a new $a_j$; exact \
             elimination over the rationals gives every other one as a combination of the \
             $a_j$, and these combinations are the entries of $Y$.",
        ),
    );
    let roles = roles(derived);
    page.section("The dynamic coefficients", None);
    for (j, (aj, pv)) in par.a.iter().zip(&par.pivots).enumerate() {
        let col = tex::pmatrix(n, 1, |k, _| latex(&par.y[(k, j)]));
        let scale = if pv.scale == num_rational::BigRational::from_integer(1.into()) {
            String::new()
        } else {
            format!(
                ", divided by ${}$",
                Expr::rational(pv.scale.clone()).to_latex()
            )
        };
        let mut groups: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for name in params_of(aj) {
            for role in roles.get(&name).into_iter().flatten() {
                groups
                    .entry(role.clone())
                    .or_default()
                    .push(format!("${}$", sym_latex(&name)));
            }
        }
        let grouped: Vec<String> = groups
            .iter()
            .map(|(role, names)| format!("{role} ({})", names.join(", ")))
            .collect();
        let why = format!(
            "$a_{{{jj}}}$ is the coefficient of ${}$ in $u_{{{}}}${scale}. It groups the \
             parameters of {}; it multiplies the column $Y_{{\\cdot {jj}}}$ of the regressor.",
            state_latex(&pv.state),
            pv.joint,
            if grouped.is_empty() {
                "no named parameter (a number)".to_owned()
            } else {
                grouped.join("; ")
            },
            jj = j + 1,
        );
        // a_j broken at top-level signs when long, and its column on a row of its own.
        let lhs = format!("a_{{{}}}", j + 1);
        let eq =
            crate::page::layout::fit(&crate::page::Display::tex(format!("{lhs} = {}", latex(aj))));
        let mut rows = if eq.aligned {
            eq.rows
        } else {
            vec![format!("{lhs} = {{}} & {}", latex(aj))]
        };
        rows.push(format!("Y_{{\\cdot {}}} = {{}} & {col}", j + 1));
        page.step(crate::page::Display::tex_rows(rows), why);
    }
    // Parameters of the file that no coefficient contains.
    let used: BTreeSet<String> = par.a.iter().flat_map(params_of).collect();
    let mut absent: Vec<Prose> = Vec::new();
    for (name, rs) in &roles {
        if !used.contains(name) {
            absent.push(Prose::trusted(&format!(
                "${}$ (of {}) does not appear in $u$ at all.",
                sym_latex(name),
                rs.iter().cloned().collect::<Vec<_>>().join(", ")
            )));
        }
    }
    // Inertia entries that the angular velocity never reaches.
    const AXES: [&str; 3] = ["x", "y", "z"];
    for (i, l) in derived.data.links.iter().enumerate() {
        let zero: Vec<&str> = (0..3)
            .filter(|&r| l.omega_local[r].is_zero())
            .map(|r| AXES[r])
            .collect();
        if !zero.is_empty() && zero.len() < 3 {
            let entries: Vec<String> = (0..3)
                .flat_map(|r| (r..3).map(move |c| (r, c)))
                .filter(|&(r, c)| zero.contains(&AXES[r]) || zero.contains(&AXES[c]))
                .map(|(r, c)| format!("$I_{{c{},{}{}}}$", i + 1, AXES[r], AXES[c]))
                .collect();
            absent.push(Prose::trusted(&format!(
                "Link {i1}: its angular velocity in its own frame, ${{}}^{i1}\\omega_{i1}$, has \
                 no {} component, so in $T_{i1} = \\tfrac12 {{}}^{i1}\\omega_{i1}^T I_{{c{i1}}} \
                 {{}}^{i1}\\omega_{i1}$ the inertia entries {} are multiplied by zero and \
                 never enter the model, whatever their values.",
                zero.join(", "),
                entries.join(", "),
                i1 = i + 1,
            )));
        } else if zero.len() == 3 {
            absent.push(Prose::trusted(&format!(
                "Link {i1} only translates (${{}}^{i1}\\omega_{i1} = 0$): its inertia tensor \
                 never enters the model; only its mass does.",
                i1 = i + 1
            )));
        }
    }
    page.section(
        "Parameters that do not appear",
        Some(
            "A parameter is absent from every $a_j$ when the model does not depend on it; \
             the others appear only in the groups above, which is why they cannot be \
             identified one by one from measured torques.",
        ),
    );
    if absent.is_empty() {
        page.push(Block::Prose {
            text: Prose::trusted("Every parameter of the robot file enters some coefficient."),
        });
    } else {
        page.push(Block::List { items: absent });
    }
    page.section("Checks", None);
    let checks = [
        "$Y a = M\\ddot q + c + g$ entry by entry, as exact polynomials".to_owned(),
        format!(
            "the {p} columns of $Y$ are linearly independent functions (exact rank {} over the \
             state monomials)",
            r.proof.rank_y
        ),
        format!(
            "the {p} coefficients are linearly independent polynomials (exact rank {}), so no \
             parametrization has fewer than {p} coefficients and every $a_j$ is needed",
            r.proof.rank_a
        ),
    ];
    let mut ids = Vec::new();
    for what in &checks {
        let id = CheckId::Local(page.checks.len() as u32);
        page.checks.push(Check::exact(id, what));
        ids.push(id);
    }
    page.push(Block::Verified { checks: ids });
    page
}

/// The relative error of `estimate` against `truth`, against the largest |β| when the
/// true value is (numerically) zero; the text says which.
fn relative_error(estimate: f64, truth: f64, scale: f64) -> String {
    let err = (estimate - truth).abs();
    if truth.abs() > 1e-9 * scale {
        format!("${}$", tex::sci(err / truth.abs()))
    } else {
        format!("${}$ (of $\\max_j|\\beta_j|$)", tex::sci(err / scale))
    }
}

/// The worked identification experiment `e` on the robot named `robot` (from a user
/// file, escaped): the base parameters with their grouping relations, the truth, the
/// estimates without and with noise and their relative errors, the condition number
/// and the residuals. The noise-free estimate is checked against the truth to 1e-9 of
/// max |β| (a failed check is an error, never a page).
pub fn identification_page(
    robot: &str,
    e: &super::example::Experiment,
    seed: u64,
    noise: f64,
) -> Result<Page, crate::page::PageError> {
    use super::example::{HARMONICS, OMEGA_F};
    let bp = &e.base;
    let p = bp.base.len();
    let mut page = Page::new(
        "identify",
        Prose::plain("Identification: ").then(Prose::user(robot)),
        Prose::trusted(&format!(
            "The torques are linear in the base parameters, $u = W_B(q,\\dot q,\\ddot q)\\,\\beta$, \
             so measured samples of $(q, \\dot q, \\ddot q, u)$ give $\\beta$ by least squares: \
             $\\hat\\beta = \\arg\\min_\\beta \\|\\bar W_B \\beta - \\bar u\\|$ over the stacked \
             regressor $\\bar W_B$. Here the measurement is simulated: {} samples of an \
             excitation trajectory, the torques computed by inverse dynamics, then Gaussian \
             noise added (seed {seed}). This robot has $p = {p}$ base parameters.",
            e.samples
        )),
    );
    page.section(
        "The experiment",
        Some(
            "Each joint follows a finite Fourier series (Swevers et al., 1997), periodic so \
             that one period excites the robot evenly:",
        ),
    );
    page.step(
        Display::tex(format!(
            "q_i(t) = q_{{i0}} + \\sum_{{l=1}}^{{{HARMONICS}}} \\frac{{a_{{il}} \\sin(l\\omega_f t) - \
             b_{{il}} \\cos(l\\omega_f t)}}{{l\\,\\omega_f}}, \\quad \\omega_f = {}\\,\\mathrm{{rad/s}}",
            tex::num(OMEGA_F)
        )),
        "The coefficients $a_{il}$, $b_{il}$, $q_{i0}$ are drawn from the seeded generator; \
         $\\dot q$ and $\\ddot q$ are the exact derivatives, sampled evenly over one period.",
    );
    page.step(
        Display::tex(format!(
            "u_s = M(q_s)\\ddot q_s + c(q_s,\\dot q_s) + g(q_s) + \\varepsilon_s, \\quad \
             \\varepsilon_s \\sim \\mathcal N(0, \\sigma^2), \\quad \\sigma = {}\\cdot \
             \\mathrm{{RMS}}(u) = {}",
            tex::num(noise),
            tex::num(e.noisy.sigma)
        )),
        "The torques by the recursive Newton–Euler algorithm; the noise is independent \
         on every joint and sample. The run without noise uses $\\varepsilon_s = 0$.",
    );
    page.section(
        "Base parameters",
        Some(
            "The base parameters are the combinations of the standard ones (per link $m$, \
             $m r_x, m r_y, m r_z$ and the inertia about the link frame, written mx2, Izz2, \
             ... below) that the torques determine, found by QR of the regressor stacked \
             at random states:",
        ),
    );
    let relations: Vec<Prose> = bp
        .relations_text()
        .iter()
        .map(|r| Prose::plain(r))
        .collect();
    page.push(Block::List { items: relations });
    let scale = bp.beta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    page.section("Estimates", None);
    let rows: Vec<Vec<Prose>> = (0..p)
        .map(|j| {
            let (t, c, n) = (
                bp.beta[j],
                e.clean.estimate.beta[j],
                e.noisy.estimate.beta[j],
            );
            vec![
                Prose::trusted(&format!("$\\beta_{{{}}}$", j + 1)),
                Prose::trusted(&format!("${}$", tex::num(t))),
                Prose::trusted(&format!("${}$", tex::num(c))),
                Prose::trusted(&relative_error(c, t, scale)),
                Prose::trusted(&format!("${}$", tex::num(n))),
                Prose::trusted(&relative_error(n, t, scale)),
            ]
        })
        .collect();
    page.push(Block::Table {
        table: crate::page::Table {
            header: [
                "base parameter",
                "truth",
                "no noise",
                "rel. error",
                "with noise",
                "rel. error",
            ]
            .iter()
            .map(|h| Prose::plain(h))
            .collect(),
            rows,
        },
    });
    let quality = |label: &str, r: &super::example::Run| {
        vec![
            Prose::plain(label),
            Prose::trusted(&format!("${}$", tex::num(r.sigma))),
            Prose::trusted(&format!("${}$", tex::num(r.estimate.condition))),
            Prose::trusted(&format!("${}$", tex::sci(r.estimate.residual_rms))),
            Prose::trusted(&format!("${}$", tex::sci(r.estimate.relative_residual))),
        ]
    };
    page.push(Block::Table {
        table: crate::page::Table {
            header: [
                "run",
                "noise σ",
                "condition number",
                "residual RMS",
                "relative residual",
            ]
            .iter()
            .map(|h| Prose::plain(h))
            .collect(),
            rows: vec![
                quality("no noise", &e.clean),
                quality("with noise", &e.noisy),
            ],
        },
    });
    page.push(Block::Prose {
        text: Prose::trusted(
            "The condition number is that of $\\bar W_B$ with its columns scaled to unit \
             norm: the estimate error is at most about the condition number times the \
             relative noise. Without noise the residual is rounding; with noise the residual \
             RMS is close to $\\sigma$, the part of the noise no choice of $\\beta$ can fit.",
        ),
    });
    page.section("Checks", None);
    page.checked_step(
        Display::tex("\\hat\\beta_{\\text{no noise}} = \\beta"),
        "Noise-free samples recover the base parameters up to rounding.",
        crate::page::Comparison::new(
            "the noise-free estimate equals the true base parameters to $10^{-9}$ of \
             $\\max_j|\\beta_j|$",
            &e.clean.estimate.beta,
            &bp.beta,
            scale,
            1e-9,
        ),
    )?;
    Ok(page)
}
