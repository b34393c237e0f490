//! The Lyapunov functions of the formation closed loops, as network certificates.

use formation_law::{Certificate, Figures, Real};
use nalgebra::Vector3;

use super::Reference;
use super::balanced::BalancedGains;
use super::centre::CentreGains;
use super::lagrangian::{InertiaModel, LagrangianState};

/// The energy of the law (5.76) regulating to a fixed point `R_r`:
///
/// ```text
/// V = Σᵢ ½ẋᵢᵀMᵢẋᵢ + (k₂/4ε²) Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖² + (k₄/2) Σᵢ (xᵢ − R_r)ᵀMᵢ(xᵢ − R_r)
/// V̇ = −(k₁/2ε) Σᵢ Σⱼ aᵢⱼ ‖ẋᵢ − ẋⱼ‖² − Σᵢ ẋᵢᵀ(Cᵢ + k₃Mᵢ)ẋᵢ ≤ 0
/// ```
///
/// for constant inertias `Mᵢ` and dissipative `Cᵢ ≽ 0`, with `xᵢ = rᵢ − dᵢ` and a
/// symmetric graph (with a configuration-dependent `M(r)` the term
/// `½k₄eᵀṀe` has no sign). The observer's agent is `(state, offset)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalancedEnergy<T, I> {
    /// The law's gains.
    pub gains: BalancedGains<T>,
    /// The agents' inertia (one model for all).
    pub model: I,
    /// The fixed reference point `R_r` \[m\].
    pub target: Vector3<T>,
}

/// The running sums of [`BalancedEnergy`]: kinetic, relative and tracking parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergySums<T> {
    kinetic: T,
    relative: T,
    tracking: T,
}

impl<T: Real, I: InertiaModel<T>> Certificate<T> for BalancedEnergy<T, I> {
    type Agent = (LagrangianState<T>, Vector3<T>);
    type Sums = EnergySums<T>;

    fn accumulate<'a, It>(&self, sums: &mut EnergySums<T>, own: &'a Self::Agent, neighbours: It)
    where
        It: Iterator<Item = (T, &'a Self::Agent)> + Clone,
    {
        let ((r, v), d) = own;
        let m = self.model.mass(r);
        let x = r - d;
        let e = x - self.target;
        sums.kinetic += (v.transpose() * m * v).x;
        sums.tracking += (e.transpose() * m * e).x;
        for (a, ((rj, _), dj)) in neighbours {
            sums.relative += a * (x - (rj - dj)).norm_squared();
        }
    }

    /// `lyapunov` is `V`; `disagreement` is `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²` (the shape error).
    fn figures(&self, sums: &EnergySums<T>) -> Figures<T> {
        let (_, k2, _, k4) = self.gains.gains();
        let eps = self.gains.epsilon();
        let half = T::lit(0.5);
        Figures {
            lyapunov: half * sums.kinetic
                + k2 / (T::lit(4.0) * eps * eps) * sums.relative
                + half * k4 * sums.tracking,
            disagreement: sums.relative,
        }
    }
}

/// The Lyapunov function of the law (5.65) for identical agents `M = mI`, `C = cI`
/// (damping rate `a = c/m`), on which the closed loop splits into the centre
/// `ë_R = −k e_R − c_R ė_R` (`k = k_r1`, `c_R = k_r2 + a`) and the offsets
/// `ë_Ej = −k_E e_Ej − c_E ė_Ej` (`k_E = k_e1/ε²`, `c_E = k_e2/ε + a`):
///
/// ```text
/// V = W(e_R, ė_R; k_r1, c_R) + Σⱼ W(e_Ej, ė_Ej; k_E, c_E)
/// W(x, v; k, c) = ½(k + δc)‖x‖² + δ xᵀv + ½‖v‖²,  δ = c/2
/// Ẇ = −(c/2)‖v‖² − (c k/2)‖x‖²
/// ```
///
/// (the shape of (5.90)). Sums over the agents with Welford's update of the centre,
/// so one pass suffices. The observer's agent is `(state, offset)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreEnergy<T: Real> {
    /// The law's gains.
    pub gains: CentreGains<T>,
    /// The agents' damping rate `a = c/m` \[1/s\].
    pub damping_rate: T,
    /// The reference at the instant of evaluation.
    pub reference: Reference<T>,
}

/// Running means and co-moments of the positions (less offsets) and velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreSums<T> {
    count: T,
    mean_x: Vector3<T>,
    mean_v: Vector3<T>,
    xx: T,
    xv: T,
    vv: T,
}

impl<T: Real> Default for CentreSums<T> {
    fn default() -> Self {
        Self {
            count: T::zero(),
            mean_x: Vector3::zeros(),
            mean_v: Vector3::zeros(),
            xx: T::zero(),
            xv: T::zero(),
            vv: T::zero(),
        }
    }
}

fn quadratic<T: Real>(xx: T, xv: T, vv: T, k: T, c: T) -> T {
    let half = T::lit(0.5);
    let delta = half * c;
    half * (k + delta * c) * xx + delta * xv + half * vv
}

impl<T: Real> Certificate<T> for CentreEnergy<T> {
    type Agent = (LagrangianState<T>, Vector3<T>);
    type Sums = CentreSums<T>;

    fn accumulate<'a, It>(&self, sums: &mut CentreSums<T>, own: &'a Self::Agent, _neighbours: It)
    where
        It: Iterator<Item = (T, &'a Self::Agent)> + Clone,
    {
        let ((r, v), d) = own;
        let x = r - d;
        sums.count += T::one();
        let (dx0, dv0) = (x - sums.mean_x, v - sums.mean_v);
        sums.mean_x += dx0 / sums.count;
        sums.mean_v += dv0 / sums.count;
        let (dx1, dv1) = (x - sums.mean_x, v - sums.mean_v);
        sums.xx += dx0.dot(&dx1);
        sums.vv += dv0.dot(&dv1);
        // The symmetric co-moment Σ (xᵢ − x̄)ᵀ(vᵢ − v̄).
        sums.xv += T::lit(0.5) * (dx0.dot(&dv1) + dv0.dot(&dx1));
    }

    /// `lyapunov` is `V`; `disagreement` is `Σⱼ ‖e_Ej‖²` (the shape error).
    fn figures(&self, s: &CentreSums<T>) -> Figures<T> {
        let g = &self.gains;
        let (k_r1, k_r2) = g.centre();
        let (k_e1, k_e2) = g.shape();
        let eps = g.epsilon();
        let a = self.damping_rate;
        // With Σ dⱼ = 0 the centre of the xⱼ is the centre of the rⱼ.
        let e = s.mean_x - self.reference.position;
        let ed = s.mean_v - self.reference.velocity;
        let centre = quadratic(
            e.norm_squared(),
            e.dot(&ed),
            ed.norm_squared(),
            k_r1,
            k_r2 + a,
        );
        let shape = quadratic(s.xx, s.xv, s.vv, k_e1 / (eps * eps), k_e2 / eps + a);
        Figures {
            lyapunov: centre + shape,
            disagreement: s.xx,
        }
    }
}
