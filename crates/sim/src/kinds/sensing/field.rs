//! The field of a `[source]` section, validated: the quadratic field (4.1), (4.3) of
//! the core, with its source moving by a drift (4.78).

use formation_consensus::estimation::{Parametrization, QuadraticField};
use formation_so3::nalgebra::{SMatrix, SVector};

use super::motion::point;
use super::spec::{DriftSpec, SourceSpec};
use crate::scenario::Problems;

/// How the source moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Drift<const N: usize> {
    None,
    Linear(SVector<f64, N>),
    Circle { speed: f64, omega: f64 },
}

/// The field the agents measure: `F(θ, t) = (θ − θ*(t))ᵀH(θ − θ*(t)) + c₁`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct SourceField<const N: usize> {
    /// The field at `t = 0` (validated by the core).
    pub(super) field: QuadraticField<f64, N>,
    pub(super) drift: Drift<N>,
}

impl<const N: usize> SourceField<N> {
    /// `θ*(t)` \[m\].
    pub(super) fn source(&self, t: f64) -> SVector<f64, N> {
        let s0 = *self.field.source();
        match self.drift {
            Drift::None => s0,
            Drift::Linear(v) => s0 + v * t,
            Drift::Circle { speed, omega } => {
                let (s, c) = (omega * t).sin_cos();
                let r = speed / omega;
                let mut moved = s0;
                if let Some(x) = moved.get_mut(0) {
                    *x += r * s;
                }
                if let Some(y) = moved.get_mut(1) {
                    *y += r * (1.0 - c);
                }
                moved
            }
        }
    }

    /// `F(θ, t)` \[u\].
    #[inline]
    pub(super) fn value(&self, t: f64, theta: &SVector<f64, N>) -> f64 {
        let d = theta - self.source(t);
        d.dot(&(self.field.hessian() * d)) + self.field.offset()
    }

    /// `H` \[u/m²\].
    pub(super) fn hessian(&self) -> &SMatrix<f64, N, N> {
        self.field.hessian()
    }

    /// The true parameters `η(t)` under `q` (NaN if `q` cannot describe the field,
    /// which validation rules out).
    pub(super) fn parameters<Q, const P: usize>(&self, q: &Q, t: f64) -> SVector<f64, P>
    where
        Q: Parametrization<f64, N, P>,
    {
        self.field
            .with_source(self.source(t))
            .ok()
            .and_then(|f| q.parameters(&f).ok())
            .unwrap_or_else(|| SVector::from_element(f64::NAN))
    }
}

/// Validates `[source]` for the dimension `N`.
pub(super) fn source_field<const N: usize>(
    v: &mut Problems,
    spec: &SourceSpec,
) -> Option<SourceField<N>> {
    let position = point::<N>(v, "source.position", &spec.position);
    let rows_ok = spec.hessian.len() == N && spec.hessian.iter().all(|r| r.len() == N);
    if !rows_ok {
        v.push(
            "source.hessian",
            format!("{:?}", spec.hessian),
            format!("{N} rows of {N} numbers"),
        );
    }
    let drift = match &spec.drift {
        DriftSpec::None => Some(Drift::None),
        DriftSpec::Linear { velocity } => {
            point::<N>(v, "source.drift.velocity", velocity).map(Drift::Linear)
        }
        DriftSpec::Circle { speed, omega } => {
            v.non_negative("source.drift.speed", *speed, "a speed ≥ 0 in m/s");
            if !(omega.is_finite() && *omega != 0.0) {
                v.push(
                    "source.drift.omega",
                    omega,
                    "a finite, non-zero frequency in rad/s",
                );
            }
            Some(Drift::Circle {
                speed: *speed,
                omega: *omega,
            })
        }
    };
    let (Some(position), true, Some(drift)) = (position, rows_ok, drift) else {
        return None;
    };
    let h = SMatrix::<f64, N, N>::from_fn(|r, c| {
        spec.hessian
            .get(r)
            .and_then(|row| row.get(c))
            .copied()
            .unwrap_or(0.0)
    });
    match QuadraticField::try_new(h, position, spec.offset) {
        Ok(field) => Some(SourceField { field, drift }),
        Err(e) => {
            let key = match e {
                formation_consensus::estimation::FieldError::NotFinite {
                    name: "offset", ..
                } => "source.offset",
                _ => "source.hessian",
            };
            v.push(key, format!("{:?}", spec.hessian), e.to_string());
            None
        }
    }
}
