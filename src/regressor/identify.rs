//! Least-squares identification of the base parameters from measured samples
//! (q, q̇, q̈, u): β̂ = argmin ‖W̄_B β − ū‖ over the stacked regressor W̄_B.

use nalgebra::{DMatrix, DVector};

use super::numeric::BaseParameters;
use crate::dynamics::Data;
use crate::robot::NumericModel;
use crate::sim::TimeSeries;

/// Errors of the identification.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    #[error("{file}: {rule}")]
    Data { file: String, rule: String },
    #[error(
        "{file}: the stacked regressor is rank deficient ({rank} of {p}): the data does not excite every base parameter"
    )]
    Unexcited { file: String, rank: usize, p: usize },
}

/// Samples of one trajectory, one entry per sample, each of N values.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
    pub u: Vec<Vec<f64>>,
}

/// Reads samples from CSV text (`file` names it in errors): a header `t,...` with the
/// columns `q1..qN`, `qd1..qdN`, `u1..uN` and optionally `qdd1..qddN` (any order, other
/// columns ignored, e.g. `T,U,E` of `dynbook simulate`). Without `qdd` columns, q̈ is
/// the central difference of q̇ over t (one-sided at the ends).
pub fn read_samples(text: &str, file: &str, n: usize) -> Result<Samples, IdentifyError> {
    let ts = TimeSeries::from_csv(text, file).map_err(|e| IdentifyError::Data {
        file: file.to_owned(),
        rule: e.to_string(),
    })?;
    let col = |name: String| -> Result<Option<Vec<f64>>, IdentifyError> {
        Ok(ts
            .names
            .iter()
            .position(|x| *x == name)
            .map(|j| ts.column(j)))
    };
    let need = |prefix: &str| -> Result<Vec<Vec<f64>>, IdentifyError> {
        (1..=n)
            .map(|i| {
                col(format!("{prefix}{i}"))?.ok_or_else(|| IdentifyError::Data {
                    file: file.to_owned(),
                    rule: format!("no column {prefix}{i} (the robot has {n} joints)"),
                })
            })
            .collect()
    };
    let (q, qd, u) = (need("q")?, need("qd")?, need("u")?);
    let m = ts.t.len();
    let qdd = if col("qdd1".to_owned())?.is_some() {
        need("qdd")?
    } else {
        if m < 2 {
            return Err(IdentifyError::Data {
                file: file.to_owned(),
                rule: "at least two samples are needed to differentiate qd (or give qdd columns)"
                    .to_owned(),
            });
        }
        let mut qdd = Vec::with_capacity(n);
        for (k, v) in qd.iter().enumerate() {
            let mut col = Vec::with_capacity(m);
            for i in 0..m {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(m - 1));
                let x = (v[b] - v[a]) / (ts.t[b] - ts.t[a]);
                if !x.is_finite() {
                    return Err(IdentifyError::Data {
                        file: file.to_owned(),
                        rule: format!(
                            "sample {} (t = {}): the central difference of qd{} is not finite (a time step too small for the values; give qdd columns)",
                            i + 1,
                            ts.t[i],
                            k + 1
                        ),
                    });
                }
                col.push(x);
            }
            qdd.push(col);
        }
        qdd
    };
    let by_sample = |cols: &Vec<Vec<f64>>| -> Vec<Vec<f64>> {
        (0..m)
            .map(|s| cols.iter().map(|c| c[s]).collect())
            .collect()
    };
    Ok(Samples {
        q: by_sample(&q),
        qd: by_sample(&qd),
        qdd: by_sample(&qdd),
        u: by_sample(&u),
    })
}

/// The estimate and how well the data determines it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Estimate {
    /// β̂, one value per base parameter.
    pub beta: Vec<f64>,
    /// σ_max / σ_min of the stacked regressor (after scaling each column to unit norm).
    pub condition: f64,
    /// ‖W̄_B β̂ − ū‖ / √(rows): the RMS torque residual.
    pub residual_rms: f64,
    /// ‖W̄_B β̂ − ū‖ / ‖ū‖.
    pub relative_residual: f64,
    pub samples: usize,
}

/// β̂ = argmin ‖W̄_B β − ū‖₂ (Gautier's least squares) over the stacked regressor W̄_B
/// (rows: the N joints of each sample; built by [`super::numeric::newton_euler_regressor`]),
/// with the columns scaled to unit norm (so that the condition number measures the
/// excitation, not the units), by the Householder QR W̄_B = Q R: R β̂ = (Qᵀū)_{1..p}, the
/// residual norm is ‖(Qᵀū)_{p+1..}‖ and the condition number is that of R (σ of the p × p
/// R, the same as W̄_B's). Golub & Van Loan, *Matrix Computations* §5.3. Sizes: every
/// sample has N values.
pub fn identify(
    model: &NumericModel,
    base: &BaseParameters,
    samples: &Samples,
    file: &str,
) -> Result<Estimate, IdentifyError> {
    let n = model.dof();
    let p = base.base.len();
    let m = samples.q.len();
    let rows = m * n;
    let entries = rows.saturating_mul(p);
    if entries > super::numeric::MAX_STACKED_ENTRIES {
        return Err(IdentifyError::Data {
            file: file.to_owned(),
            rule: format!(
                "{m} samples of {n} joints and {p} base parameters need a regressor of {entries} entries, above the limit of {} (use fewer samples)",
                super::numeric::MAX_STACKED_ENTRIES
            ),
        });
    }
    let mut a = DMatrix::zeros(rows, p);
    let mut b = DVector::zeros(rows);
    let mut data = Data::new(model);
    for s in 0..m {
        let w = base.regressor_with(
            model,
            &mut data,
            &samples.q[s],
            &samples.qd[s],
            &samples.qdd[s],
        );
        a.rows_mut(s * n, n).copy_from(&w);
        for k in 0..n {
            b[s * n + k] = samples.u[s][k];
        }
    }
    // Values too large for the dynamics (1e308 in a column) overflow to infinity or
    // NaN; a least-squares solve on them would loop or give null estimates.
    if let Some(row) =
        (0..rows).find(|&r| !b[r].is_finite() || a.row(r).iter().any(|x| !x.is_finite()))
    {
        return Err(IdentifyError::Data {
            file: file.to_owned(),
            rule: format!(
                "sample {} (joint {}): the regressor or the torque is not finite (values too large)",
                row / n + 1,
                row % n + 1
            ),
        });
    }
    if b.norm() > f64::MAX.sqrt() || (0..p).any(|j| a.column(j).norm() > f64::MAX.sqrt()) {
        return Err(IdentifyError::Data {
            file: file.to_owned(),
            rule: "the torques or the regressor are too large to be solved in floating point (above 1e154)".to_owned(),
        });
    }
    if b.amax() == 0.0 {
        return Err(IdentifyError::Data {
            file: file.to_owned(),
            rule: "every torque u is zero: a free motion fits beta = 0 (and every multiple of \
                   the true beta) exactly, so it determines nothing; record an excited motion"
                .to_owned(),
        });
    }
    let scale: Vec<f64> = (0..p)
        .map(|j| {
            let c = a.column(j).norm();
            if c > 0.0 { c } else { 1.0 }
        })
        .collect();
    for (j, sc) in scale.iter().enumerate() {
        a.column_mut(j).scale_mut(1.0 / sc);
    }
    let unexcited = |rank| IdentifyError::Unexcited {
        file: file.to_owned(),
        rank,
        p,
    };
    if rows < p {
        let sv = a.singular_values();
        return Err(unexcited(
            sv.iter().filter(|&&x| x > 1e-12 * sv.max()).count(),
        ));
    }
    let qr = a.qr();
    let r = qr.r();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let sv = r.singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    if smin.is_nan() || smin <= 1e-12 * smax {
        return Err(unexcited(sv.iter().filter(|&&x| x > 1e-12 * smax).count()));
    }
    let x = r
        .solve_upper_triangular(&qtb.rows(0, p).into_owned())
        .ok_or_else(|| unexcited(p.saturating_sub(1)))?;
    let beta: Vec<f64> = (0..p).map(|j| x[j] / scale[j]).collect();
    let residual = qtb.rows(p, rows - p).norm();
    let est = Estimate {
        beta,
        condition: smax / smin,
        residual_rms: residual / (rows.max(1) as f64).sqrt(),
        relative_residual: residual / b.norm().max(f64::MIN_POSITIVE),
        samples: m,
    };
    // Never a null in the JSON: an estimate that overflowed is an error.
    if !(est.beta.iter().all(|x| x.is_finite())
        && est.condition.is_finite()
        && est.residual_rms.is_finite()
        && est.relative_residual.is_finite())
    {
        return Err(IdentifyError::Data {
            file: file.to_owned(),
            rule:
                "the least-squares estimate is not finite (values too large or too small to solve)"
                    .to_owned(),
        });
    }
    Ok(est)
}
