//! Dithers (probing signals) and their demodulation: one tone per coordinate at most,
//! sine or square, so that the period averages extract the gradient (and, for Newton
//! seeking, the Hessian) of a measured field.
//!
//! A [`Tone`] `S(t) = a w(ωt + φ)` (`w = sin` or the square wave `sq`) comes with its
//! demodulation signal `M(t)`, scaled so that the period average of `M S` is 1:
//! ```text
//! sine:    S = a sin(ωt + φ),   M = (2/a) sin(ωt + φ),   avg S² = a²/2
//! square:  S = a sq(ωt + φ),    M = (1/a) sq(ωt + φ),    avg S² = a²
//! ```
//! A [`Dither`] holds one optional tone per coordinate. It checks, once, that the
//! period averages separate the coordinates (`avg Mᵢ Sⱼ = δᵢⱼ Πᵢ`, (4.110), (4.116))
//! and that no three-wave resonance `ωᵢ = ωⱼ + ωₖ` biases the gradient through the
//! Hessian; [`Dither::check_hessian_estimation`] adds the stricter conditions of the
//! Hessian demodulation of Newton seeking. A network splits its dithers across agents
//! ((4.107), (4.113)): an agent may dither a few coordinates or none, and
//! [`network_excitation`] checks the condition `Σᵢ χᵢ > 0` (4.112), `Σᵢ Πᵢ > 0`
//! (4.117) that every coordinate is dithered by some agent.
//!
//! Frequencies count as equal within `10⁻⁶` of the largest one (a closer pair beats
//! more slowly than any seeking loop settles), phases as in quadrature within `10⁻⁶`.
//!
//! # NaN policy
//! Amplitudes, frequencies and phases are validated when a tone is built; the signals
//! at a non-finite time are NaN.

use core::fmt;

use formation_law::Real;
use nalgebra::{SMatrix, SVector};

use crate::ParameterError;
use crate::error::{finite, positive, to_f64};

/// The shape of a tone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Waveform {
    /// `sin(ωt + φ)`.
    Sine,
    /// The square wave `sq(ωt + φ) = +1` where `sin(ωt + φ) ≥ 0`, `−1` elsewhere.
    Square,
}

/// One probing tone `S(t) = a w(ωt + φ)`.
///
/// # Examples
/// ```
/// use formation_extremum::dither::Tone;
/// let tone = Tone::sine(0.2_f64, 60.0).unwrap();
/// let t = 0.01;
/// assert_eq!(tone.value(t), 0.2 * (0.6_f64).sin());
/// assert_eq!(tone.demodulation(t), 10.0 * (0.6_f64).sin());
/// assert!((tone.mean_square() - 0.02).abs() < 1e-17);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tone<T> {
    amplitude: T,
    frequency: T,
    phase: T,
    waveform: Waveform,
}

impl<T: Real> Tone<T> {
    /// The tone with amplitude `a > 0` (in the unit of the coordinate it probes),
    /// frequency `ω > 0` \[rad/s\] and phase `φ` \[rad\].
    ///
    /// # Errors
    /// [`ParameterError::NotPositive`] (`amplitude`, `frequency`),
    /// [`ParameterError::NotFinite`] (`phase`).
    pub fn try_new(
        amplitude: T,
        frequency: T,
        phase: T,
        waveform: Waveform,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            amplitude: positive("amplitude", amplitude)?,
            frequency: positive("frequency", frequency)?,
            phase: finite("phase", phase)?,
            waveform,
        })
    }

    /// `a sin(ωt)`.
    ///
    /// # Errors
    /// As [`Tone::try_new`].
    pub fn sine(amplitude: T, frequency: T) -> Result<Self, ParameterError> {
        Self::try_new(amplitude, frequency, T::zero(), Waveform::Sine)
    }

    /// `a cos(ωt) = a sin(ωt + π/2)`.
    ///
    /// # Errors
    /// As [`Tone::try_new`].
    pub fn cosine(amplitude: T, frequency: T) -> Result<Self, ParameterError> {
        Self::try_new(amplitude, frequency, T::frac_pi_2(), Waveform::Sine)
    }

    /// `a sq(ωt)`.
    ///
    /// # Errors
    /// As [`Tone::try_new`].
    pub fn square(amplitude: T, frequency: T) -> Result<Self, ParameterError> {
        Self::try_new(amplitude, frequency, T::zero(), Waveform::Square)
    }

    /// The amplitude `a`.
    pub fn amplitude(&self) -> T {
        self.amplitude
    }

    /// The frequency `ω` \[rad/s\].
    pub fn frequency(&self) -> T {
        self.frequency
    }

    /// The phase `φ` \[rad\].
    pub fn phase(&self) -> T {
        self.phase
    }

    /// The waveform.
    pub fn waveform(&self) -> Waveform {
        self.waveform
    }

    /// `(sin, cos)` of the tone's phase angle `ωt + φ`.
    #[inline]
    fn angle(&self, t: T) -> (T, T) {
        (self.frequency * t + self.phase).sin_cos()
    }

    #[inline]
    fn square_of(s: T) -> T {
        if s >= T::zero() { T::one() } else { -T::one() }
    }

    /// `S(t)`.
    #[inline]
    pub fn value(&self, t: T) -> T {
        let (s, _) = self.angle(t);
        match self.waveform {
            Waveform::Sine => self.amplitude * s,
            Waveform::Square => self.amplitude * Self::square_of(s),
        }
    }

    /// `Ṡ(t)`: `aω cos(ωt + φ)` for a sine; `0` for a square wave between its switches
    /// (its derivative is a train of impulses, which no vehicle follows: a law that
    /// feeds `Ṡ` forward tracks the square wave through its position feedback).
    #[inline]
    pub fn rate(&self, t: T) -> T {
        match self.waveform {
            Waveform::Sine => self.amplitude * self.frequency * self.angle(t).1,
            Waveform::Square => T::zero(),
        }
    }

    /// The demodulation signal `M(t)`: `(2/a) sin(ωt + φ)` or `(1/a) sq(ωt + φ)`, so
    /// that the period average of `M S` is 1.
    #[inline]
    pub fn demodulation(&self, t: T) -> T {
        let (s, _) = self.angle(t);
        match self.waveform {
            Waveform::Sine => s * T::lit(2.0) / self.amplitude,
            Waveform::Square => Self::square_of(s) / self.amplitude,
        }
    }

    /// `(S(t), Ṡ(t), M(t))` from one evaluation of the phase's sine and cosine.
    #[inline]
    pub fn signals(&self, t: T) -> (T, T, T) {
        let (s, c) = self.angle(t);
        match self.waveform {
            Waveform::Sine => (
                self.amplitude * s,
                self.amplitude * self.frequency * c,
                s * T::lit(2.0) / self.amplitude,
            ),
            Waveform::Square => {
                let q = Self::square_of(s);
                (self.amplitude * q, T::zero(), q / self.amplitude)
            }
        }
    }

    /// The period average of `S²` (`a²/2` for a sine, `a²` for a square wave): the
    /// tone's contribution to the excitation `χ` of (4.110).
    pub fn mean_square(&self) -> T {
        let a2 = self.amplitude * self.amplitude;
        match self.waveform {
            Waveform::Sine => a2 * T::lit(0.5),
            Waveform::Square => a2,
        }
    }
}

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

/// One optional tone per coordinate of `ℝᴺ`.
///
/// # Examples
/// The sine and cosine of (4.88), at one frequency, separate the two coordinates:
/// ```
/// use formation_extremum::dither::{Dither, Tone};
/// let d = Dither::try_new([Some(Tone::sine(0.1_f64, 20.0)?), Some(Tone::cosine(0.1, 20.0)?)])?;
/// assert_eq!(d.demodulation_gain(), nalgebra::Vector2::new(1.0, 1.0));
/// // a sine and a sine at one frequency do not
/// assert!(Dither::try_new([Some(Tone::sine(0.1_f64, 20.0)?), Some(Tone::sine(0.1, 20.0)?)]).is_err());
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dither<T, const N: usize> {
    tones: [Option<Tone<T>>; N],
}

/// Frequencies within this fraction of the largest count as equal.
const FREQUENCY_TOLERANCE: f64 = 1e-6;
/// Phase relations within this of cancelling count as cancelling.
const PHASE_TOLERANCE: f64 = 1e-6;
/// Odd harmonics of square waves checked for coincidences (their correlation is
/// `8/(π² m n)`, below 0.4 % past the 15th).
const HARMONICS: [u8; 8] = [1, 3, 5, 7, 9, 11, 13, 15];

impl<T: Real, const N: usize> Dither<T, N> {
    /// The dither with one optional tone per coordinate.
    ///
    /// # Errors
    /// [`DitherError::Correlated`] if two tones correlate over a period,
    /// [`DitherError::Resonant`] for a three-wave resonance among sine tones.
    pub fn try_new(tones: [Option<Tone<T>>; N]) -> Result<Self, DitherError> {
        let d = Self { tones };
        d.check_separation()?;
        Ok(d)
    }

    /// No tone on any coordinate (an agent that does not probe).
    pub fn none() -> Self {
        Self { tones: [None; N] }
    }

    /// One tone on one coordinate.
    ///
    /// # Errors
    /// [`DitherError::NoSuchCoordinate`] unless `coordinate < N`.
    pub fn single(coordinate: usize, tone: Tone<T>) -> Result<Self, DitherError> {
        let mut tones = [None; N];
        match tones.get_mut(coordinate) {
            Some(slot) => *slot = Some(tone),
            None => {
                return Err(DitherError::NoSuchCoordinate {
                    coordinate,
                    dimension: N,
                });
            }
        }
        Ok(Self { tones })
    }

    /// The tones, one optional per coordinate.
    pub fn tones(&self) -> &[Option<Tone<T>>; N] {
        &self.tones
    }

    fn max_frequency(&self) -> T {
        self.tones
            .iter()
            .flatten()
            .fold(T::zero(), |m, t| m.max(t.frequency))
    }

    fn check_separation(&self) -> Result<(), DitherError> {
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

    /// The probe `S(t)`, its rate `Ṡ(t)` and the demodulation `M(t)` together, one sine
    /// and cosine per tone (what a law evaluates each step).
    #[inline]
    pub fn signals(&self, t: T) -> DitherSignals<T, N> {
        let mut out = DitherSignals::<T, N> {
            probe: SVector::zeros(),
            rate: SVector::zeros(),
            demodulation: SVector::zeros(),
        };
        for (((p, r), m), tone) in out
            .probe
            .iter_mut()
            .zip(out.rate.iter_mut())
            .zip(out.demodulation.iter_mut())
            .zip(self.tones.iter())
        {
            if let Some(tone) = tone {
                (*p, *r, *m) = tone.signals(t);
            }
        }
        out
    }

    /// `S(t)`, the probe (zero on coordinates without a tone).
    #[inline]
    pub fn probe(&self, t: T) -> SVector<T, N> {
        self.map(|tone| tone.value(t))
    }

    /// `Ṡ(t)`, the probe's rate (see [`Tone::rate`]).
    #[inline]
    pub fn probe_rate(&self, t: T) -> SVector<T, N> {
        self.map(|tone| tone.rate(t))
    }

    /// `M(t)`, the gradient demodulation (zero on coordinates without a tone).
    #[inline]
    pub fn demodulation(&self, t: T) -> SVector<T, N> {
        self.map(|tone| tone.demodulation(t))
    }

    /// `M(t) y`: the demodulated measurement, whose period average is `Π ∇f` to first
    /// order in the amplitudes.
    #[inline]
    pub fn demodulate(&self, t: T, y: T) -> SVector<T, N> {
        self.demodulation(t) * y
    }

    /// `N(t)`, the Hessian demodulation of Ghaffari, Krstić and Nešić (2012):
    /// ```text
    /// Nᵢᵢ = (16/aᵢ²)(sin²(ωᵢt + φᵢ) − ½),   Nᵢⱼ = (4/(aᵢaⱼ)) sin(ωᵢt + φᵢ) sin(ωⱼt + φⱼ)
    /// ```
    /// whose period average against `y = f(θ + S)` is the Hessian of `f` at `θ` (valid
    /// once [`Dither::check_hessian_estimation`] passed; coordinates without a tone get
    /// zero rows).
    #[inline]
    pub fn hessian_demodulation(&self, t: T) -> SMatrix<T, N, N> {
        self.hessian_demodulation_of(&self.demodulation(t))
    }

    /// `N` from the gradient demodulation `M` at the same time (see
    /// [`Dither::hessian_demodulation`]): `Nᵢⱼ = Mᵢ Mⱼ` off the diagonal,
    /// `Nᵢᵢ = 4 (Mᵢ² − 2/aᵢ²)` (for sine tones).
    #[inline]
    pub fn hessian_demodulation_of(&self, m: &SVector<T, N>) -> SMatrix<T, N, N> {
        let mut out = m * m.transpose();
        for (k, tone) in self.tones.iter().enumerate() {
            if let (Some(tone), Some(d)) = (tone, out.get_mut((k, k))) {
                let a2 = tone.amplitude * tone.amplitude;
                *d = (*d - T::lit(2.0) / a2) * T::lit(4.0);
            }
        }
        out
    }

    /// The diagonal of `χ = avg S Sᵀ` (4.110): each tone's mean square, zero where there
    /// is none.
    pub fn excitation(&self) -> SVector<T, N> {
        self.map(Tone::mean_square)
    }

    /// The diagonal of `Π = avg M Sᵀ` (4.116): one where a tone is, zero elsewhere.
    pub fn demodulation_gain(&self) -> SVector<T, N> {
        self.map(|_| T::one())
    }

    #[inline]
    fn map(&self, f: impl Fn(&Tone<T>) -> T) -> SVector<T, N> {
        let mut out = SVector::<T, N>::zeros();
        for (o, t) in out.iter_mut().zip(self.tones.iter()) {
            if let Some(t) = t {
                *o = f(t);
            }
        }
        out
    }
}

/// The probe, its rate and the demodulation at one time ([`Dither::signals`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DitherSignals<T, const N: usize> {
    /// `S(t)`.
    pub probe: SVector<T, N>,
    /// `Ṡ(t)`.
    pub rate: SVector<T, N>,
    /// `M(t)`.
    pub demodulation: SVector<T, N>,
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    macro_rules! averages {
        ($name:ident, $hessian:ident, $t:ty, $tol:expr) => {
            /// Over a common period, `avg M Sᵀ = Π` (here the identity) for a sine and
            /// cosine at one frequency, and for two square waves at 10 and 20 rad/s (no odd
            /// harmonics of one on the other; 10 and 14 would meet at 70); the
            /// signals of one evaluation are those of the separate calls.
            #[test]
            fn $name() {
                let pairs = [
                    [
                        Tone::<$t>::sine(0.2, 10.0).unwrap(),
                        Tone::cosine(0.3, 10.0).unwrap(),
                    ],
                    [
                        Tone::<$t>::square(0.2, 10.0).unwrap(),
                        Tone::square(0.3, 20.0).unwrap(),
                    ],
                ];
                for [a, b] in pairs {
                    let d = Dither::try_new([Some(a), Some(b)]).unwrap();
                    let n = 7000_u16;
                    let period = core::f64::consts::PI; // common to 10 and 20 rad/s
                    let mut pi = Matrix2::<f64>::zeros();
                    for k in 0..n {
                        #[allow(clippy::cast_possible_truncation)]
                        let t = (period * (f64::from(k) + 0.5) / f64::from(n)) as $t;
                        let s = d.signals(t);
                        assert_eq!(s.probe, d.probe(t));
                        assert_eq!(s.rate, d.probe_rate(t));
                        assert_eq!(s.demodulation, d.demodulation(t));
                        pi += (s.demodulation * s.probe.transpose()).map(f64::from) / f64::from(n);
                    }
                    assert!((pi - Matrix2::identity()).amax() < $tol, "{pi}");
                }
            }

            /// Over a common period, `avg N(t) f(θ + S(t)) = H` for a quadratic with a full
            /// Hessian.
            #[test]
            fn $hessian() {
                let d = Dither::try_new([
                    Some(Tone::<$t>::sine(0.1, 5.0).unwrap()),
                    Some(Tone::sine(0.1, 7.0).unwrap()),
                ])
                .unwrap();
                d.check_hessian_estimation().unwrap();
                let h = Matrix2::new(-2.0, 0.7, 0.7, -1.0);
                let n = 20_000_u16;
                let period = 2.0 * core::f64::consts::PI; // common to 5 and 7 rad/s
                let mut avg = Matrix2::<f64>::zeros();
                for k in 0..n {
                    #[allow(clippy::cast_possible_truncation)]
                    let t = (period * f64::from(k) / f64::from(n)) as $t;
                    let s: Vector2<f64> = d.probe(t).map(f64::from) + Vector2::new(0.05, -0.02);
                    let y = 3.0 + 0.5 * s.dot(&(h * s));
                    avg += d.hessian_demodulation(t).map(f64::from) * y / f64::from(n);
                }
                assert!((avg - h).amax() < $tol * 10.0, "{avg}");
            }
        };
    }
    averages!(
        demodulation_averages_to_the_identity_f64,
        hessian_demodulation_averages_to_the_hessian_f64,
        f64,
        2e-3
    );
    averages!(
        demodulation_averages_to_the_identity_f32,
        hessian_demodulation_averages_to_the_hessian_f32,
        f32,
        2e-3
    );
}
