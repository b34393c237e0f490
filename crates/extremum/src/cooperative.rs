//! The cooperative source-seeking loop (4.118)–(4.120) the planar and the spatial
//! vehicles share: the measured signal, the formation cost, the distributed high-pass
//! filter and the demodulated turning rate.

use core::fmt;

use formation_law::{Neighbor, Real};
use nalgebra::SVector;

use crate::ParameterError;
use crate::error::{all_finite, non_negative, positive};
use crate::seeker::Goal;
use crate::space::linear_space;

/// The formation cost an agent adds to its reading, from its neighbours' messages
/// (4.118)–(4.119) and its extension to formations.
///
/// With `p` the point the cost is evaluated at (the sensor point, or the centre, see
/// [`CostPoint`]) and `mⱼ` neighbour `j`'s broadcast point:
/// ```text
/// None:                    0
/// Distance { β, δ }:       −β Σⱼ aᵢⱼ (‖p − mⱼ‖ − δ)²          mⱼ = rⱼ
/// Offset { β, o }:         −β Σⱼ aᵢⱼ ‖(p − o) − mⱼ‖²          mⱼ = rⱼ − oⱼ
/// ```
/// `δ = 0` (or all offsets zero) is the rendezvous cost `−β Σⱼ aᵢⱼ ‖p − rⱼ‖²` of (4.118).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FormationCost<T, const N: usize> {
    /// No formation term.
    None,
    /// Keep the distance `δ ≥ 0` \[m\] to every neighbour, weight `β ≥ 0` \[1/m²\].
    Distance {
        /// `β`.
        weight: T,
        /// `δ` \[m\].
        distance: T,
    },
    /// Keep the offset `o` \[m\] from the formation's centre (each agent its own; the
    /// frame is shared), weight `β ≥ 0` \[1/m²\].
    Offset {
        /// `β`.
        weight: T,
        /// This agent's offset `o` \[m\].
        offset: SVector<T, N>,
    },
}

/// Where the formation cost is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CostPoint {
    /// At the sensor point `r + q e` ahead of the centre, which the heading dither moves
    /// by `±q a`: the formation gradient is demodulated like the field's (the default).
    /// The distance held is then between the sensor point and the neighbours' centres,
    /// so the centres' distance differs from `δ` by up to `q` (about `−0.1 m` for
    /// `δ = 1 m`, `q = 0.1 m` in the runs of Section 4.5).
    Sensor,
    /// At the centre `r`, as (4.118) writes it: the dither moves it only by `±U a/ω`,
    /// so the formation gradient is `ωq/U` times weaker (60 for the values of
    /// Section 4.5), unless the derivative filter is used.
    Centre,
}

/// How the measured signal is filtered before demodulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SignalFilter<T> {
    /// The distributed high-pass filter (4.120) with cutoff `h > 0` \[rad/s\]:
    /// `ξᵢ = Jᵢ − wᵢ`, `ẇᵢ = h ξᵢ + Σⱼ aᵢⱼ (ξᵢ − ξⱼ)`, i.e. `ξ = (s + h + L)⁻¹ s J`.
    HighPass {
        /// `h` \[rad/s\].
        cutoff: T,
    },
    /// A derivative in place of the high-pass filter, for a sensor at the centre
    /// (Fig. 4.11): `ξ = b s/(s + b) J ≈ J̇` below the bandwidth `b > 0` \[rad/s\] (a pure
    /// derivative is not realizable); no consensus term.
    Derivative {
        /// `b` \[rad/s\].
        bandwidth: T,
    },
}

/// A cooperative source-seeking law's builder refused its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SourceSeekingError {
    /// A scalar parameter.
    Parameter(ParameterError),
    /// Two heading dithers share a frequency (the spatial vehicle needs two distinct
    /// ones to tell its two turning directions apart).
    SameFrequency {
        /// The frequency \[rad/s\].
        frequency: f64,
    },
}

impl fmt::Display for SourceSeekingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::SameFrequency { frequency } => write!(
                f,
                "both heading dithers at {frequency} rad/s, expected two distinct frequencies"
            ),
        }
    }
}

impl core::error::Error for SourceSeekingError {}

impl From<ParameterError> for SourceSeekingError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

/// The filter states of one agent: the field signal's and the formation cost's
/// low-passed parts (`wᵢ = eᵢ + f^ext` of (4.120), split in two).
///
/// The field part runs through the distributed filter (4.120), and its innovation is
/// what the agent broadcasts; the formation part through the same filter without the
/// consensus term: a neighbour's formation innovation depends on that neighbour's own
/// neighbours' messages of the same exchange, which no single agent's message can
/// carry. With no formation cost (`β = 0`, the averaged analysis (4.127)) the two are
/// the thesis's filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeekingFilters<T> {
    /// The low-passed field reading.
    pub field: T,
    /// The low-passed formation cost.
    pub formation: T,
}
linear_space!(SeekingFilters<T> { field, formation });

/// What a cooperative source-seeking agent broadcasts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeekingMessage<T, const N: usize> {
    /// Its formation point: the centre `rⱼ`, minus its offset for
    /// [`FormationCost::Offset`] \[m\].
    pub point: SVector<T, N>,
    /// Its field innovation `ξⱼ` (zero without a reading).
    pub innovation: T,
}

/// The parameters shared by the planar and the spatial law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Core<T, const N: usize> {
    pub steering: T,
    pub damping: T,
    pub goal: Goal,
    pub filter: SignalFilter<T>,
    pub offset: T,
    pub sighted: bool,
    pub formation: FormationCost<T, N>,
    pub cost_point: CostPoint,
}

/// The signals of one evaluation.
pub(crate) struct Signals<T> {
    /// `ξ`, signed for the goal (maximized).
    pub xi: T,
    pub rates: SeekingFilters<T>,
}

impl<T: Real, const N: usize> Core<T, N> {
    pub fn validate(self) -> Result<Self, SourceSeekingError> {
        positive("steering", self.steering)?;
        non_negative("damping", self.damping)?;
        non_negative("sensor_offset", self.offset)?;
        match self.filter {
            SignalFilter::HighPass { cutoff } => {
                positive("high_pass", cutoff)?;
            }
            SignalFilter::Derivative { bandwidth } => {
                positive("bandwidth", bandwidth)?;
            }
        }
        match &self.formation {
            FormationCost::None => {}
            FormationCost::Distance { weight, distance } => {
                non_negative("formation_weight", *weight)?;
                non_negative("formation_distance", *distance)?;
            }
            FormationCost::Offset { weight, offset } => {
                non_negative("formation_weight", *weight)?;
                all_finite("formation_offset", offset)?;
            }
        }
        Ok(self)
    }

    /// The offset `o` this agent subtracts from its formation point.
    #[inline]
    fn own_offset(&self) -> SVector<T, N> {
        match &self.formation {
            FormationCost::Offset { offset, .. } => *offset,
            _ => SVector::zeros(),
        }
    }

    /// The message from the centre and the field innovation.
    #[inline]
    pub fn message(&self, centre: &SVector<T, N>, innovation: T) -> SeekingMessage<T, N> {
        SeekingMessage {
            point: centre - self.own_offset(),
            innovation,
        }
    }

    /// The field innovation `ξᶠ` of a reading and the field filter's state: zero for a
    /// blind agent and for a non-finite reading.
    #[inline]
    pub fn field_innovation(&self, reading: T, state: T) -> T {
        if !(self.sighted && reading.is_finite()) {
            return T::zero();
        }
        match self.filter {
            SignalFilter::HighPass { .. } => reading - state,
            SignalFilter::Derivative { bandwidth } => (reading - state) * bandwidth,
        }
    }

    /// The formation cost `J^F` at the point `p`.
    #[inline]
    fn formation_cost(
        &self,
        p: &SVector<T, N>,
        neighbours: &[Neighbor<T, SeekingMessage<T, N>>],
    ) -> T {
        match &self.formation {
            FormationCost::None => T::zero(),
            FormationCost::Distance { weight, distance } => {
                let mut sum = T::zero();
                for n in neighbours {
                    let e = (p - n.message.point).norm() - *distance;
                    sum += n.weight * e * e;
                }
                -*weight * sum
            }
            FormationCost::Offset { weight, offset } => {
                let own = p - offset;
                let mut sum = T::zero();
                for n in neighbours {
                    sum += n.weight * (own - n.message.point).norm_squared();
                }
                -*weight * sum
            }
        }
    }

    /// The formation cost's terms for an observer: `Σⱼ aᵢⱼ φᵢⱼ` between formation
    /// points (the centre minus the offset, as broadcast).
    pub fn formation_error<'a, I>(&self, own: &SVector<T, N>, neighbours: I) -> T
    where
        I: Iterator<Item = (T, &'a SVector<T, N>)>,
        T: 'a,
    {
        let mut sum = T::zero();
        for (a, other) in neighbours {
            let d = own - other;
            sum += a * match &self.formation {
                FormationCost::Distance { distance, .. } => {
                    let e = d.norm() - *distance;
                    e * e
                }
                _ => d.norm_squared(),
            };
        }
        sum
    }

    /// `β` (zero without a formation cost).
    pub fn formation_weight(&self) -> T {
        match &self.formation {
            FormationCost::None => T::zero(),
            FormationCost::Distance { weight, .. } | FormationCost::Offset { weight, .. } => {
                *weight
            }
        }
    }

    /// The initial filter states: at rest on the reading and on the formation cost.
    pub fn at_rest(
        &self,
        centre: &SVector<T, N>,
        sensor: &SVector<T, N>,
        reading: T,
        neighbours: &[Neighbor<T, SeekingMessage<T, N>>],
    ) -> SeekingFilters<T> {
        let point = match self.cost_point {
            CostPoint::Sensor => sensor,
            CostPoint::Centre => centre,
        };
        SeekingFilters {
            field: if self.sighted && reading.is_finite() {
                reading
            } else {
                T::zero()
            },
            formation: self.formation_cost(point, neighbours),
        }
    }

    /// `ξ`, the innovations and the filters' rates.
    ///
    /// The field part runs through the distributed filter (4.120) and is what the
    /// agent broadcasts; the formation part through the same filter without the
    /// consensus term. (Its neighbours' formation innovations would need their own
    /// neighbours' messages of the same exchange: a message is made from what one
    /// agent knows.)
    #[inline]
    pub fn signals(
        &self,
        centre: &SVector<T, N>,
        sensor: &SVector<T, N>,
        reading: T,
        filters: &SeekingFilters<T>,
        neighbours: &[Neighbor<T, SeekingMessage<T, N>>],
    ) -> Signals<T> {
        let field = self.field_innovation(reading, filters.field);
        let point = match self.cost_point {
            CostPoint::Sensor => sensor,
            CostPoint::Centre => centre,
        };
        let cost = self.formation_cost(point, neighbours);
        let (formation, field_rate, formation_rate) = match self.filter {
            SignalFilter::HighPass { cutoff } => {
                let formation = cost - filters.formation;
                let mut field_rate = T::zero();
                if self.sighted && reading.is_finite() {
                    field_rate = cutoff * field;
                    for n in neighbours {
                        field_rate += n.weight * (field - n.message.innovation);
                    }
                }
                (formation, field_rate, cutoff * formation)
            }
            SignalFilter::Derivative { bandwidth } => {
                let formation = (cost - filters.formation) * bandwidth;
                (formation, field, formation)
            }
        };
        Signals {
            xi: self.goal.sign::<T>() * field + formation,
            rates: SeekingFilters {
                field: field_rate,
                formation: formation_rate,
            },
        }
    }

    /// The turning rate of one heading dither `a sin(ωt)`:
    /// `aω cos(ωt) + (c − d ξ) ξ sin(ωt)` (4.118).
    #[inline]
    pub fn turn(&self, amplitude: T, frequency: T, t: T, xi: T) -> T {
        let (s, c) = (frequency * t).sin_cos();
        amplitude * frequency * c + (self.steering - self.damping * xi) * xi * s
    }
}

/// What an observer knows of one agent of a source-seeking network: its formation
/// point (centre minus offset) and how far below the optimum its field value is,
/// `f* − f(rᵢ) ≥ 0` (or `f(rᵢ) − f*` for a minimum).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeekingView<T, const N: usize> {
    /// The centre minus the agent's formation offset \[m\].
    pub point: SVector<T, N>,
    /// The field's suboptimality at the centre.
    pub suboptimality: T,
}

/// Running sums of the network cost: `Σᵢ (f* − f(rᵢ))` and `Σᵢ Σⱼ aᵢⱼ φᵢⱼ`.
pub type SeekingSums<T> = (T, T);

/// Implements `Certificate` over [`SeekingView`]s: the network cost
/// `Σᵢ (f* − f(rᵢ)) + (β/2) Σᵢ Σⱼ aᵢⱼ φᵢⱼ` the loop climbs on average, and the formation
/// error `Σᵢ Σⱼ aᵢⱼ φᵢⱼ` as the disagreement.
macro_rules! seeking_certificate {
    ($ty:ident, $n:literal) => {
        impl<T: formation_law::Real> formation_law::Certificate<T> for $ty<T> {
            type Agent = $crate::cooperative::SeekingView<T, $n>;
            type Sums = $crate::cooperative::SeekingSums<T>;

            fn accumulate<'a, I>(&self, sums: &mut Self::Sums, own: &'a Self::Agent, neighbours: I)
            where
                I: Iterator<Item = (T, &'a Self::Agent)> + Clone,
            {
                sums.0 += own.suboptimality;
                sums.1 += self
                    .core
                    .formation_error(&own.point, neighbours.map(|(a, v)| (a, &v.point)));
            }

            fn figures(&self, sums: &Self::Sums) -> formation_law::Figures<T> {
                formation_law::Figures {
                    lyapunov: sums.0 + self.core.formation_weight() * sums.1 * T::lit(0.5),
                    disagreement: sums.1,
                }
            }
        }
    };
}
pub(crate) use seeking_certificate;
