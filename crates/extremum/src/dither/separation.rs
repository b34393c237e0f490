//! The period averages a dither must satisfy: the coordinates' tones separate
//! (`avg Mᵢ Sⱼ = δᵢⱼ Πᵢ`), no three-wave resonance biases the gradient, the stricter
//! conditions of the Hessian demodulation, and the network condition (4.112), (4.117).

use core::fmt;

use formation_law::Real;

use super::{Dither, Waveform};
use crate::error::to_f64;

/// A dither a constructor or a network check refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum DitherError {
    /// Two coordinates' tones correlate over a period (the same frequency out of
    /// quadrature, or a square wave's odd harmonic on the other tone's frequency), so
    /// the demodulation cannot tell the coordinates apart.
    Correlated {
        /// The first coordinate.
        first: usize,
        /// The second coordinate.
        second: usize,
        /// The first coordinate's frequency \[rad/s\].
        frequency: f64,
    },
    /// A three-wave resonance `ω_coordinate = ω_first + ω_second` with phases that do
    /// not cancel it: the gradient estimate of `coordinate` picks up the Hessian term
    /// `H_first,second`.
    Resonant {
        /// The coordinate whose gradient is biased.
        coordinate: usize,
        /// The first coordinate of the sum.
        first: usize,
        /// The second coordinate of the sum.
        second: usize,
    },
    /// An integer relation `Σ nᵢ ωᵢ = 0` with `Σ |nᵢ| ≤ 4` among the frequencies:
    /// the Hessian demodulation of Newton seeking would be biased.
    HessianResonance {
        /// The first coordinate in the relation.
        coordinate: usize,
        /// `Σ |nᵢ|`, the relation's order.
        order: u8,
    },
    /// The coordinate carries no tone where one is needed (every coordinate, for the
    /// Hessian estimate; some agent's, for the network condition (4.112), (4.117)).
    Undithered {
        /// The coordinate.
        coordinate: usize,
    },
    /// The coordinate carries a square wave where a sine is needed (the Hessian
    /// demodulation).
    NotSine {
        /// The coordinate.
        coordinate: usize,
    },
    /// The coordinate index is not below the dimension.
    NoSuchCoordinate {
        /// The coordinate index.
        coordinate: usize,
        /// The dimension.
        dimension: usize,
    },
}

impl fmt::Display for DitherError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Correlated {
                first,
                second,
                frequency,
            } => write!(
                f,
                "the tones of coordinates {first} and {second} correlate (frequency {frequency} rad/s): \
                 use distinct frequencies or sine and cosine"
            ),
            Self::Resonant {
                coordinate,
                first,
                second,
            } => write!(
                f,
                "frequency of coordinate {coordinate} = frequency {first} + frequency {second}: \
                 the Hessian biases its gradient estimate"
            ),
            Self::HessianResonance { coordinate, order } => write!(
                f,
                "frequency of coordinate {coordinate} is in an integer relation of order {order}: \
                 the Hessian estimate would be biased"
            ),
            Self::Undithered { coordinate } => {
                write!(f, "coordinate {coordinate} carries no dither")
            }
            Self::NotSine { coordinate } => {
                write!(f, "coordinate {coordinate} needs a sine tone")
            }
            Self::NoSuchCoordinate {
                coordinate,
                dimension,
            } => write!(f, "coordinate = {coordinate}, expected < {dimension}"),
        }
    }
}

impl core::error::Error for DitherError {}

/// Frequencies within this fraction of the largest count as equal.
const FREQUENCY_TOLERANCE: f64 = 1e-6;
/// Phase relations within this of cancelling count as cancelling.
const PHASE_TOLERANCE: f64 = 1e-6;
/// Odd harmonics of square waves checked for coincidences (their correlation is
/// `8/(π² m n)`, below 0.4 % past the 15th).
const HARMONICS: [u8; 8] = [1, 3, 5, 7, 9, 11, 13, 15];

impl<T: Real, const N: usize> Dither<T, N> {
    fn max_frequency(&self) -> T {
        self.tones
            .iter()
            .flatten()
            .fold(T::zero(), |m, t| m.max(t.frequency))
    }

    pub(super) fn check_separation(&self) -> Result<(), DitherError> {
        let tol = self.max_frequency() * T::lit(FREQUENCY_TOLERANCE);
        let phase_tol = T::lit(PHASE_TOLERANCE);
        for (i, a) in self.tones.iter().enumerate() {
            let Some(a) = a else { continue };
            for (j, b) in self.tones.iter().enumerate().skip(i + 1) {
                let Some(b) = b else { continue };
                let correlated = Err(DitherError::Correlated {
                    first: i,
                    second: j,
                    frequency: to_f64(a.frequency),
                });
                if (a.frequency - b.frequency).abs() <= tol {
                    if (a.phase - b.phase).cos().abs() > phase_tol {
                        return correlated;
                    }
                    continue;
                }
                let a_harmonics: &[u8] = if a.waveform == Waveform::Square {
                    &HARMONICS
                } else {
                    &HARMONICS[..1]
                };
                let b_harmonics: &[u8] = if b.waveform == Waveform::Square {
                    &HARMONICS
                } else {
                    &HARMONICS[..1]
                };
                for &m in a_harmonics {
                    for &n in b_harmonics {
                        let (m, n) = (T::lit(f64::from(m)), T::lit(f64::from(n)));
                        if (m * a.frequency - n * b.frequency).abs() <= tol * m.max(n) {
                            return correlated;
                        }
                    }
                }
            }
        }
        // Three-wave resonances among sines: avg sin A sin B sin C = −¼ sin(φ_A − φ_B − φ_C)
        // when ω_A = ω_B + ω_C.
        for (i, a) in self.tones.iter().enumerate() {
            let Some(a) = a.filter(|t| t.waveform == Waveform::Sine) else {
                continue;
            };
            for (j, b) in self.tones.iter().enumerate() {
                let Some(b) = b.filter(|t| t.waveform == Waveform::Sine && j != i) else {
                    continue;
                };
                for (k, c) in self.tones.iter().enumerate().skip(j) {
                    let Some(c) = c.filter(|t| t.waveform == Waveform::Sine && k != i) else {
                        continue;
                    };
                    if (a.frequency - b.frequency - c.frequency).abs() <= tol
                        && (a.phase - b.phase - c.phase).sin().abs() > phase_tol
                    {
                        return Err(DitherError::Resonant {
                            coordinate: i,
                            first: j,
                            second: k,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Checks the conditions of the Hessian demodulation [`Dither::hessian_demodulation`]
    /// (Newton seeking): a sine on every coordinate, and no integer relation
    /// `Σ nᵢ ωᵢ = 0` of order `Σ |nᵢ| ≤ 4` among the frequencies (distinct frequencies,
    /// `ωᵢ ≠ ωⱼ + ωₖ`, `ωᵢ ≠ 2ωⱼ`, `2ωᵢ ≠ ωⱼ + ωₖ`, `ωᵢ + ωⱼ ≠ ωₖ + ωₗ`, …). This
    /// contains the frequency conditions of Ghaffari, Krstić and Nešić (Automatica 48,
    /// 2012) and is stricter than they are (phases are not credited).
    ///
    /// # Errors
    /// [`DitherError::Undithered`], [`DitherError::NotSine`],
    /// [`DitherError::HessianResonance`].
    pub fn check_hessian_estimation(&self) -> Result<(), DitherError> {
        let mut freq = [T::zero(); N];
        for (k, (t, f)) in self.tones.iter().zip(freq.iter_mut()).enumerate() {
            match t {
                None => return Err(DitherError::Undithered { coordinate: k }),
                Some(t) if t.waveform != Waveform::Sine => {
                    return Err(DitherError::NotSine { coordinate: k });
                }
                Some(t) => *f = t.frequency,
            }
        }
        let tol = self.max_frequency() * T::lit(FREQUENCY_TOLERANCE);
        let mut n = [0_i8; N];
        match relation(&freq, &mut n, 0, 4, false, T::zero(), tol) {
            None => Ok(()),
            Some(coordinate) => {
                let order = n.iter().map(|k| k.unsigned_abs()).sum();
                Err(DitherError::HessianResonance { coordinate, order })
            }
        }
    }
}

/// Searches an integer relation `Σ nᵢ ωᵢ = 0` with `Σ |nᵢ| ≤ budget` (the first nonzero
/// `nᵢ` positive); returns the index of its first nonzero coefficient.
fn relation<T: Real, const N: usize>(
    freq: &[T; N],
    n: &mut [i8; N],
    k: usize,
    budget: i8,
    started: bool,
    sum: T,
    tol: T,
) -> Option<usize> {
    let Some(&w) = freq.get(k) else {
        let nonzero = n.iter().position(|c| *c != 0)?;
        return (sum.abs() <= tol).then_some(nonzero);
    };
    let low = if started { -budget } else { 0 };
    for c in low..=budget {
        if let Some(slot) = n.get_mut(k) {
            *slot = c;
        }
        let rest = budget - c.abs();
        if rest < 0 {
            continue;
        }
        let s = sum + w * T::lit(f64::from(c));
        if let Some(found) = relation(freq, n, k + 1, rest, started || c != 0, s, tol) {
            return Some(found);
        }
    }
    if let Some(slot) = n.get_mut(k) {
        *slot = 0;
    }
    None
}

/// Checks the network condition `Σᵢ χᵢ > 0` (4.112), `Σᵢ Πᵢ > 0` (4.117): every
/// coordinate is dithered by at least one agent.
///
/// # Errors
/// [`DitherError::Undithered`] with the first coordinate no agent dithers.
///
/// # Examples
/// Two agents in the plane, one dithering `x`, the other `y`:
/// ```
/// use formation_extremum::dither::{network_excitation, Dither, Tone};
/// let a = Dither::<f64, 2>::single(0, Tone::sine(0.1, 10.0)?)?;
/// let b = Dither::<f64, 2>::single(1, Tone::sine(0.1, 10.0)?)?;
/// assert!(network_excitation(&[a, b]).is_ok());
/// assert!(network_excitation(&[a, a]).is_err());
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
pub fn network_excitation<'a, T: Real, const N: usize>(
    dithers: impl IntoIterator<Item = &'a Dither<T, N>>,
) -> Result<(), DitherError> {
    let mut covered = [false; N];
    for d in dithers {
        for (c, t) in covered.iter_mut().zip(d.tones.iter()) {
            *c |= t.is_some();
        }
    }
    match covered.iter().position(|c| !c) {
        None => Ok(()),
        Some(coordinate) => Err(DitherError::Undithered { coordinate }),
    }
}
