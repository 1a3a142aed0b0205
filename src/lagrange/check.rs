//! The identities and comparisons the derivation of a robot checks, by name.

use serde::Serialize;

/// The checks of the Lagrangian derivation of a robot (see [`super::verify`]).
/// The robot page places each one with an exhaustive `match`, so a new check cannot be
/// silently left off the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum LagrangeCheck {
    /// T = ½ q̇ᵀ M q̇ = Σ T_i.
    KineticEnergy,
    /// M = Mᵀ.
    MSymmetric,
    /// M does not depend on q₁.
    MIndependentOfQ1,
    /// m_NN is constant.
    MNNConstant,
    /// C_k = C_kᵀ.
    ChristoffelSymmetric,
    /// c_iii = 0.
    CiiiZero,
    /// c = S q̇.
    CEqualsSQd,
    /// Ṁ − 2S is skew-symmetric.
    Skew,
    /// Ṁ = d/dt M(q).
    MDot,
    /// c = S' q̇.
    AltCEqualsSQd,
    /// Ṁ − 2S' is not skew-symmetric.
    AltNotSkew,
    /// d/dt(∂L/∂q̇_k) − ∂L/∂q_k = Σ_j m_kj q̈_j + c_k + g_k for every k.
    EulerLagrange,
    /// c = S_v q̇ for the vector-format factorization of the appendix.
    VectorCEqualsSQd,
    /// q̇ᵀ(Ṁ − 2S')q̇ = 0 although Ṁ − 2S' is not skew-symmetric.
    AltEnergy,
    /// Ė = q̇ᵀ M q̈ + ½ q̇ᵀ Ṁ q̇ + q̇ᵀ g, and q̇ᵀ(Ṁ − 2S)q̇ = 0, so Ė = q̇ᵀ u.
    EnergyRate,
    /// M = Σ_i m_i J_Liᵀ J_Li + J_Aiᵀ ^0R_i ^iI_ci ^0R_iᵀ J_Ai (+ the rotors).
    JacobianForm,
    /// M is positive definite at the verification points (λ_min/λ_max > 0).
    PositiveDefinite,
    /// M against CRBA.
    NumericM,
    /// g against the Newton–Euler gravity pass.
    NumericG,
    /// C_k against the numeric Christoffel symbols.
    NumericChristoffel,
    /// c against the numeric Coriolis vector.
    NumericC,
    /// Ṁ against the numeric Ṁ.
    NumericMDot,
    /// The non-conservative terms against the numeric friction and tip force.
    NumericU,
}

impl LagrangeCheck {
    /// The stable key written to the JSON output (`checks[].key`).
    pub fn key(self) -> &'static str {
        match self {
            LagrangeCheck::KineticEnergy => "T",
            LagrangeCheck::MSymmetric => "M-symmetric",
            LagrangeCheck::MIndependentOfQ1 => "M-q1",
            LagrangeCheck::MNNConstant => "mNN",
            LagrangeCheck::ChristoffelSymmetric => "C-symmetric",
            LagrangeCheck::CiiiZero => "ciii",
            LagrangeCheck::CEqualsSQd => "c-Sqd",
            LagrangeCheck::Skew => "skew",
            LagrangeCheck::MDot => "Mdot",
            LagrangeCheck::AltCEqualsSQd => "Salt-c",
            LagrangeCheck::AltNotSkew => "Salt-skew",
            LagrangeCheck::EulerLagrange => "euler-lagrange",
            LagrangeCheck::VectorCEqualsSQd => "Svec-c",
            LagrangeCheck::AltEnergy => "Salt-energy",
            LagrangeCheck::EnergyRate => "energy-rate",
            LagrangeCheck::JacobianForm => "M-jacobians",
            LagrangeCheck::PositiveDefinite => "M-positive-definite",
            LagrangeCheck::NumericM => "numeric-M",
            LagrangeCheck::NumericG => "numeric-g",
            LagrangeCheck::NumericChristoffel => "numeric-C",
            LagrangeCheck::NumericC => "numeric-c",
            LagrangeCheck::NumericMDot => "numeric-Mdot",
            LagrangeCheck::NumericU => "numeric-u",
        }
    }
}
