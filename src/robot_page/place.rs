//! Where each check of the derivation is shown on the page.

use crate::lagrange::{LagrangeCheck, Verification};
use crate::page::CheckId;

/// The steps of the page that show checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Place {
    KineticEnergy,
    InertiaMatrix,
    Gravity,
    Christoffel,
    VelocityTerms,
    Factorization,
    MDot,
    Skew,
    AltNotSkew,
    AltC,
    NonConservative,
    Q1,
    LastDiagonal,
    Q2,
    EulerLagrange,
    JacobianForm,
    VectorForm,
    AltEnergy,
    Energy,
}

/// Where each check of the derivation is shown: where the quantity it covers is
/// printed (a check of a whole matrix once, beside the matrix). The `match` is
/// exhaustive, so a new check must be given a place.
pub(super) fn place(c: LagrangeCheck) -> Place {
    use LagrangeCheck as L;
    match c {
        L::KineticEnergy => Place::KineticEnergy,
        L::MSymmetric | L::NumericM | L::PositiveDefinite => Place::InertiaMatrix,
        L::NumericG => Place::Gravity,
        L::ChristoffelSymmetric | L::NumericChristoffel => Place::Christoffel,
        L::NumericC => Place::VelocityTerms,
        L::CEqualsSQd => Place::Factorization,
        L::MDot | L::NumericMDot => Place::MDot,
        L::Skew => Place::Skew,
        L::AltNotSkew => Place::AltNotSkew,
        L::EulerLagrange => Place::EulerLagrange,
        L::JacobianForm => Place::JacobianForm,
        L::VectorCEqualsSQd => Place::VectorForm,
        L::AltEnergy => Place::AltEnergy,
        L::EnergyRate => Place::Energy,
        L::AltCEqualsSQd => Place::AltC,
        L::NumericU => Place::NonConservative,
        L::MIndependentOfQ1 => Place::Q1,
        L::MNNConstant => Place::LastDiagonal,
        L::CiiiZero => Place::Q2,
    }
}

/// The checks of a verification, by place.
pub(super) struct Checks {
    ids: Vec<LagrangeCheck>,
}

impl Checks {
    /// The derivation's checks of `v`, in the order they were made.
    pub(super) fn of(v: &Verification) -> Checks {
        Checks {
            ids: v
                .checks
                .iter()
                .filter_map(|c| match c.id {
                    CheckId::Lagrange(l) => Some(l),
                    CheckId::Local(_) => None,
                })
                .collect(),
        }
    }

    /// The checks shown at `p`, in the order they were made.
    pub(super) fn at(&self, p: Place) -> Vec<CheckId> {
        self.ids
            .iter()
            .filter(|c| place(**c) == p)
            .map(|c| CheckId::Lagrange(*c))
            .collect()
    }

    /// The checks shown at `p`, when `last` (a check of a whole list, shown beside its
    /// last entry); none otherwise.
    pub(super) fn at_last(&self, p: Place, last: bool) -> Vec<CheckId> {
        if last { self.at(p) } else { Vec::new() }
    }
}
