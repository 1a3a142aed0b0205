//! Fixed-size spatial (6D) algebra in base-frame (world) coordinates, Featherstone (2008)
//! ch. 2: motion vectors `(ω, v_O)` and force vectors `(n_O, f)` about the base origin O.

use nalgebra::{Matrix3, Vector3};

use crate::rigid_body::steiner;

/// A spatial motion vector `(ω, v_O)`: angular velocity and the velocity of the body point
/// that coincides with the base origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    pub w: Vector3<f64>,
    pub v: Vector3<f64>,
}

/// A spatial force vector `(n_O, f)`: moment about the base origin and force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    pub n: Vector3<f64>,
    pub f: Vector3<f64>,
}

impl Motion {
    pub const ZERO: Motion = Motion {
        w: Vector3::new(0.0, 0.0, 0.0),
        v: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Motion cross product `self × m` = `(ω×ω', ω×v' + v×ω')`.
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }

    /// Force cross product `self ×* f` = `(ω×n + v×f, ω×f)`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }

    /// The power pairing `m · f = ω·n + v·f`.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }

    #[inline]
    pub fn scale(&self, s: f64) -> Motion {
        Motion {
            w: self.w * s,
            v: self.v * s,
        }
    }

    #[inline]
    pub fn add(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w + m.w,
            v: self.v + m.v,
        }
    }
}

impl Force {
    pub const ZERO: Force = Force {
        n: Vector3::new(0.0, 0.0, 0.0),
        f: Vector3::new(0.0, 0.0, 0.0),
    };

    #[inline]
    pub fn add(&self, o: &Force) -> Force {
        Force {
            n: self.n + o.n,
            f: self.f + o.f,
        }
    }
}

/// A rigid-body spatial inertia about the base origin: mass m, first moment `h = m c`
/// and the rotational inertia about O, `I_O = I_c + m S(c)ᵀ S(c)` (Steiner), all in
/// base coordinates. Sums of bodies are sums of the three parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    pub m: f64,
    pub h: Vector3<f64>,
    pub i_o: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        SpatialInertia {
            m: 0.0,
            h: Vector3::zeros(),
            i_o: Matrix3::zeros(),
        }
    }
}

impl SpatialInertia {
    /// The inertia of a body with mass `m`, CoM `c` and inertia `i_c` about its CoM
    /// (all in base coordinates); `I_O` by [`steiner`].
    #[inline]
    pub fn from_body(m: f64, c: &Vector3<f64>, i_c: &Matrix3<f64>) -> SpatialInertia {
        SpatialInertia {
            m,
            h: c * m,
            i_o: steiner(i_c, m, c),
        }
    }

    /// Momentum `I m`: `(I_O ω + h × v, m v − h × ω)`.
    #[inline]
    pub fn apply(&self, m: &Motion) -> Force {
        Force {
            n: self.i_o * m.w + self.h.cross(&m.v),
            f: m.v * self.m - self.h.cross(&m.w),
        }
    }

    /// Time derivative `İ = v ×* I − I v×` of the inertia of a body moving with the
    /// spatial velocity `v = (ω, u)` (Featherstone 2008 eq. 2.65), in the same
    /// (m, h, I_O) form: the mass is constant, `ḣ = m u + ω × h` and
    /// `İ_O = [ω]× I_O − I_O [ω]× + 2 (h·u) 1 − u hᵀ − h uᵀ` (differentiate
    /// `h = Σ m_p r_p` and `I_O = Σ m_p (|r_p|² 1 − r_p r_pᵀ)` with `ṙ_p = u + ω × r_p`).
    /// [`apply`](Self::apply) of the result is `İ x`.
    #[inline]
    pub fn rate(&self, v: &Motion) -> SpatialInertia {
        // [ω]× I_O − I_O [ω]× = A + Aᵀ with A = [ω]× I_O, since I_O is symmetric.
        let a = v.w.cross_matrix() * self.i_o - v.v * self.h.transpose();
        let mut i_o = a + a.transpose();
        let hu = 2.0 * self.h.dot(&v.v);
        i_o[(0, 0)] += hu;
        i_o[(1, 1)] += hu;
        i_o[(2, 2)] += hu;
        SpatialInertia {
            m: 0.0,
            h: v.v * self.m + v.w.cross(&self.h),
            i_o,
        }
    }

    #[inline]
    pub fn add_assign(&mut self, o: &SpatialInertia) {
        self.m += o.m;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}
