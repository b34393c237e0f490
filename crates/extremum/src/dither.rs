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

use formation_law::Real;
use nalgebra::{SMatrix, SVector};

use crate::ParameterError;
use crate::error::{finite, positive};

pub use separation::{DitherError, network_excitation};

mod separation;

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
    /// `aω`, the rate's amplitude (the product the rate evaluates first).
    rate_amplitude: T,
    /// `2/a²`, the offset of the Hessian demodulation's diagonal.
    hessian_offset: T,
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
        let (amplitude, frequency) = (
            positive("amplitude", amplitude)?,
            positive("frequency", frequency)?,
        );
        Ok(Self {
            amplitude,
            frequency,
            phase: finite("phase", phase)?,
            waveform,
            rate_amplitude: amplitude * frequency,
            hessian_offset: T::lit(2.0) / (amplitude * amplitude),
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
            Waveform::Sine => self.rate_amplitude * self.angle(t).1,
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
        match self.waveform {
            Waveform::Sine => {
                // The cosine first: the square wave's arm starts with the sine, and an
                // optimizer that hoisted a sine common to both arms would leave the
                // cosine alone in this one, where it would not be evaluated together
                // with the sine (one `sincos` where the platform has it).
                let x = self.frequency * t + self.phase;
                let c = x.cos();
                let s = x.sin();
                (
                    self.amplitude * s,
                    self.rate_amplitude * c,
                    s * T::lit(2.0) / self.amplitude,
                )
            }
            Waveform::Square => {
                let q = Self::square_of((self.frequency * t + self.phase).sin());
                (self.amplitude * q, T::zero(), q / self.amplitude)
            }
        }
    }

    /// `2/a²`: the diagonal offset of the Hessian demodulation
    /// ([`Dither::hessian_demodulation_of`]).
    #[inline]
    fn hessian_offset(&self) -> T {
        self.hessian_offset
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
                *d = (*d - tone.hessian_offset()) * T::lit(4.0);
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
    macro_rules! formulas {
        ($name:ident, $t:ty) => {
            /// The signals of one evaluation are the formulas of the module's table,
            /// each from its own sine or cosine call, bit for bit (one `sincos` where
            /// the platform fuses them gives the same bits), and so is the Hessian
            /// demodulation's diagonal with its offset `2/a²` kept at construction.
            #[test]
            fn $name() {
                let tones = [
                    Tone::<$t>::sine(0.3, 50.0).unwrap(),
                    Tone::try_new(0.07, 73.0, 0.4, Waveform::Sine).unwrap(),
                    Tone::square(0.2, 20.0).unwrap(),
                    Tone::try_new(1.5, 7.0, -2.0, Waveform::Square).unwrap(),
                ];
                for tone in tones {
                    let (a, w, p) = (tone.amplitude(), tone.frequency(), tone.phase());
                    for k in 0..5000_u16 {
                        let t = <$t>::from(k) * 0.0137 - 3.0;
                        let x = w * t + p;
                        let expected = match tone.waveform() {
                            Waveform::Sine => (a * x.sin(), a * w * x.cos(), x.sin() * 2.0 / a),
                            Waveform::Square => {
                                let q = if x.sin() >= 0.0 { 1.0 } else { -1.0 };
                                (a * q, 0.0, q / a)
                            }
                        };
                        let got = tone.signals(t);
                        assert_eq!(
                            [got.0, got.1, got.2].map(<$t>::to_bits),
                            [expected.0, expected.1, expected.2].map(<$t>::to_bits),
                            "{tone:?} at t = {t}"
                        );
                        assert_eq!(tone.rate(t).to_bits(), expected.1.to_bits());
                    }
                }
                let d = Dither::try_new([Some(tones[0]), Some(tones[1])]).unwrap();
                let m = d.demodulation(0.3);
                let n = d.hessian_demodulation_of(&m);
                for (k, tone) in tones.iter().take(2).enumerate() {
                    let a2 = tone.amplitude() * tone.amplitude();
                    let expected = (m[k] * m[k] - 2.0 / a2) * 4.0;
                    assert_eq!(n[(k, k)].to_bits(), expected.to_bits());
                }
            }
        };
    }
    formulas!(signals_are_the_formulas_bit_for_bit_f64, f64);
    formulas!(signals_are_the_formulas_bit_for_bit_f32, f32);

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
