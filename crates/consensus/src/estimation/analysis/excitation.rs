//! Persistence of excitation measured on recorded regressors: the windowed Gramians of
//! (4.12) for one agent and of (4.22), (4.31) for the network.

use nalgebra::{DMatrix, SMatrix, SVector};

use super::error::ExcitationError;

/// The excitation levels of a record over the window `T₀`: for every window start `t`
/// of the record,
/// ```text
/// β₀ T₀ I ≥ ∫ₜ^{t+T₀} Σᵢ φᵢφᵢᵀ dτ ≥ α₀ T₀ I                      (4.12), (4.22), (4.31)
/// ```
/// with `α₀` the smallest and `β₀` the largest eigenvalue over all windows, divided by
/// `T₀`. For one agent, `ε₁ = α₀T₀` and `ε₂ = β₀T₀` of (4.12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excitation {
    /// `α₀` \[φ²\]: the guaranteed excitation level per unit time.
    pub alpha0: f64,
    /// `β₀` \[φ²\]: the bound on the excitation per unit time.
    pub beta0: f64,
    /// `T₀` \[s\].
    pub window: f64,
}

impl Excitation {
    /// Whether the record is persistently exciting over `T₀` (`α₀ > 0`).
    pub fn is_exciting(&self) -> bool {
        self.alpha0 > 0.0
    }
}

/// The excitation levels of one agent's regressors `φ(kh)`, sampled every `step` `h`
/// \[s\], over the window `T₀` \[s\] (a whole number of steps), the integrals by the
/// trapezoidal rule.
///
/// # Errors
/// See [`ExcitationError`]: an empty record, a non-positive step or window, a window
/// that is not a whole number of steps or longer than the record, a non-finite entry.
///
/// # Examples
/// `φ(t) = (cos t, sin t)`: over a full period the Gramian is `π I`.
/// ```
/// use formation_consensus::estimation::analysis::excitation;
/// use nalgebra::Vector2;
/// let h = std::f64::consts::PI / 500.0;
/// let phi: Vec<_> = (0..=2000).map(|k| { let t = f64::from(k) * h; Vector2::new(t.cos(), t.sin()) }).collect();
/// let e = excitation(&phi, h, 1000.0 * h)?;
/// assert!((e.alpha0 - 0.5).abs() < 1e-5 && (e.beta0 - 0.5).abs() < 1e-5);
/// # Ok::<(), formation_consensus::estimation::analysis::ExcitationError>(())
/// ```
pub fn excitation<const P: usize>(
    regressors: &[SVector<f64, P>],
    step: f64,
    window: f64,
) -> Result<Excitation, ExcitationError> {
    collective_excitation(&[regressors], step, window)
}

/// The collective excitation levels (4.22), (4.31) of a network: the windowed Gramian of
/// `Σᵢ φᵢφᵢᵀ` over the agents' records (all sampled at the same instants).
///
/// # Errors
/// As [`excitation`], and [`ExcitationError::LengthMismatch`] when the agents' records
/// differ in length.
///
/// # Examples
/// Two agents, each excited along one axis only: neither alone, both together.
/// ```
/// use formation_consensus::estimation::analysis::{collective_excitation, excitation};
/// use nalgebra::Vector2;
/// let a: Vec<_> = (0..=100).map(|_| Vector2::new(1.0, 0.0)).collect();
/// let b: Vec<_> = (0..=100).map(|_| Vector2::new(0.0, 2.0)).collect();
/// assert!(!excitation(&a, 0.1, 1.0)?.is_exciting());
/// let both = collective_excitation(&[a, b], 0.1, 1.0)?;
/// assert!((both.alpha0 - 1.0).abs() < 1e-12 && (both.beta0 - 4.0).abs() < 1e-12);
/// # Ok::<(), formation_consensus::estimation::analysis::ExcitationError>(())
/// ```
pub fn collective_excitation<S, const P: usize>(
    agents: &[S],
    step: f64,
    window: f64,
) -> Result<Excitation, ExcitationError>
where
    S: AsRef<[SVector<f64, P>]>,
{
    if !(step.is_finite() && step > 0.0) {
        return Err(ExcitationError::NotPositive {
            name: "step",
            value: step,
        });
    }
    if !(window.is_finite() && window > 0.0) {
        return Err(ExcitationError::NotPositive {
            name: "window",
            value: window,
        });
    }
    let samples = agents.first().map_or(0, |a| a.as_ref().len());
    if samples == 0 || P == 0 {
        return Err(ExcitationError::Empty);
    }
    for (agent, a) in agents.iter().enumerate() {
        let a = a.as_ref();
        if a.len() != samples {
            return Err(ExcitationError::LengthMismatch {
                agent,
                samples: a.len(),
                expected: samples,
            });
        }
        for (sample, phi) in a.iter().enumerate() {
            if let Some((index, &value)) = phi.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(ExcitationError::NotFinite {
                    agent,
                    sample,
                    index,
                    value,
                });
            }
        }
    }
    let ratio = window / step;
    let width = ratio.round();
    if width < 1.0 || (ratio - width).abs() > 1e-9 * ratio.max(1.0) {
        return Err(ExcitationError::WindowNotMultipleOfStep { window, step });
    }
    let intervals = samples - 1;
    let record = step * super::count(intervals);
    // width ≥ 1 and finite; a window beyond the record is refused before the cast matters
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let width = width as usize;
    if width > intervals {
        return Err(ExcitationError::WindowLongerThanRecord { window, record });
    }
    // prefix[k] = ∫₀^{kh} Σᵢ φᵢφᵢᵀ by the trapezoidal rule
    let outer = |k: usize| -> SMatrix<f64, P, P> {
        agents
            .iter()
            .filter_map(|a| a.as_ref().get(k))
            .fold(SMatrix::zeros(), |m, phi| m + phi * phi.transpose())
    };
    let mut prefix = Vec::with_capacity(samples);
    let mut acc = SMatrix::<f64, P, P>::zeros();
    let mut last = outer(0);
    prefix.push(acc);
    for k in 1..samples {
        let next = outer(k);
        acc += (last + next) * (0.5 * step);
        prefix.push(acc);
        last = next;
    }
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for (start, end) in prefix.iter().zip(prefix.iter().skip(width)) {
        let g = end - start;
        let eig = DMatrix::from_column_slice(P, P, g.as_slice()).symmetric_eigenvalues();
        lo = lo.min(eig.min());
        hi = hi.max(eig.max());
    }
    let t0 = step * super::count(width);
    Ok(Excitation {
        alpha0: lo.max(0.0) / t0,
        beta0: hi / t0,
        window: t0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn bad_records_are_refused_naming_the_value() {
        let a = vec![Vector2::new(1.0, 0.0); 11];
        assert_eq!(
            excitation(&a, 0.1, 0.25).unwrap_err(),
            ExcitationError::WindowNotMultipleOfStep {
                window: 0.25,
                step: 0.1
            }
        );
        assert!(matches!(
            excitation(&a, 0.1, 2.0).unwrap_err(),
            ExcitationError::WindowLongerThanRecord { .. }
        ));
        assert!(matches!(
            excitation(&a, -0.1, 1.0).unwrap_err(),
            ExcitationError::NotPositive { name: "step", .. }
        ));
        let mut b = a.clone();
        b[4] = Vector2::new(0.0, f64::NAN);
        let e = collective_excitation(&[a.clone(), b], 0.1, 0.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "agent 1, sample 4: regressor φ[1] = NaN, expected a finite value"
        );
        let e = collective_excitation(&[a.clone(), a[..5].to_vec()], 0.1, 0.5).unwrap_err();
        assert!(matches!(
            e,
            ExcitationError::LengthMismatch {
                agent: 1,
                samples: 5,
                expected: 11
            }
        ));
        let empty: [Vec<Vector2<f64>>; 0] = [];
        assert_eq!(
            collective_excitation(&empty, 0.1, 0.5).unwrap_err(),
            ExcitationError::Empty
        );
    }

    #[test]
    fn a_switching_regressor_is_exciting_only_over_windows_that_see_both_phases() {
        // φ = e₁ on [0, 1), e₂ on [1, 2), repeated: a window of 0.5 s can miss e₂.
        let h = 0.01;
        let phi: Vec<_> = (0..=400)
            .map(|k| {
                if (k / 100) % 2 == 0 {
                    Vector2::new(1.0, 0.0)
                } else {
                    Vector2::new(0.0, 1.0)
                }
            })
            .collect();
        assert!(!excitation(&phi, h, 0.5).unwrap().is_exciting());
        let e = excitation(&phi, h, 2.0).unwrap();
        assert!(e.alpha0 > 0.45 && e.beta0 < 0.55, "{e:?}");
    }
}
