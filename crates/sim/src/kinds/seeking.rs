//! Scenario pieces the extremum-seeking kinds share: the goal, the dither tones, the
//! signal filter and the formation cost of the cooperative laws, the field drawn under
//! the paths, and the agents' per-agent lists.

use std::sync::Arc;

use formation_extremum::Goal;
use formation_extremum::dither::Tone;
use formation_extremum::field::Field;
use formation_extremum::unicycle::{CostPoint, FormationCost, SeekingView, SignalFilter};
use formation_law::Certificate;
use formation_so3::nalgebra::SVector;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::field::SimField;
use super::{Backdrop, Metric, NetworkObserver, Present};
use crate::error::SimError;
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// Which extremum the agents seek.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GoalSpec {
    /// A maximum (a source).
    #[default]
    Maximize,
    /// A minimum.
    Minimize,
}

impl From<GoalSpec> for Goal {
    fn from(g: GoalSpec) -> Self {
        match g {
            GoalSpec::Maximize => Self::Maximize,
            GoalSpec::Minimize => Self::Minimize,
        }
    }
}

/// The waveform of a dither tone.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WaveformSpec {
    /// `a sin(ωt + φ)`.
    #[default]
    Sine,
    /// `a cos(ωt + φ)`.
    Cosine,
    /// `a sgn sin(ωt + φ)`.
    Square,
}

/// One dither tone `{ waveform, amplitude, frequency, phase }`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ToneSpec {
    /// The waveform (default sine).
    #[serde(default)]
    pub waveform: WaveformSpec,
    /// `a > 0` (the unit of the dithered quantity).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub amplitude: f64,
    /// `ω > 0` \[rad/s\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub frequency: f64,
    /// `φ` \[rad\] (default 0).
    #[serde(default)]
    pub phase: f64,
}

impl ToneSpec {
    /// The tone.
    ///
    /// # Errors
    /// The core's message for a bad amplitude, frequency or phase.
    pub fn build(&self) -> Result<Tone<f64>, String> {
        let tone = match self.waveform {
            WaveformSpec::Sine => Tone::sine(self.amplitude, self.frequency),
            WaveformSpec::Cosine => Tone::cosine(self.amplitude, self.frequency),
            WaveformSpec::Square => Tone::square(self.amplitude, self.frequency),
        }
        .map_err(|e| e.to_string())?;
        if self.phase == 0.0 {
            return Ok(tone);
        }
        Tone::try_new(
            self.amplitude,
            self.frequency,
            tone.phase() + self.phase,
            tone.waveform(),
        )
        .map_err(|e| e.to_string())
    }
}

/// The filter of the measured signal (`law.filter`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FilterSpec {
    /// The distributed high-pass filter (4.120) with cutoff `h` \[rad/s\].
    HighPass {
        /// `h` \[rad/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        cutoff: f64,
    },
    /// `b s/(s + b)` in place of the high-pass filter (a sensor at the centre, Fig. 4.11).
    Derivative {
        /// `b` \[rad/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        bandwidth: f64,
    },
}

impl FilterSpec {
    /// The core's filter.
    pub fn build(self) -> SignalFilter<f64> {
        match self {
            Self::HighPass { cutoff } => SignalFilter::HighPass { cutoff },
            Self::Derivative { bandwidth } => SignalFilter::Derivative { bandwidth },
        }
    }
}

/// The formation cost of the cooperative laws (`law.formation`).
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FormationSpec {
    /// No formation term.
    #[default]
    None,
    /// Keep the distance `δ ≥ 0` \[m\] to every neighbour (0: meet), weight `β ≥ 0`.
    Distance {
        /// `β` \[1/m²\].
        #[schemars(range(min = 0))]
        weight: f64,
        /// `δ` \[m\].
        #[schemars(range(min = 0))]
        distance: f64,
    },
    /// Keep each agent's offset from the formation's centre, weight `β ≥ 0`.
    Offset {
        /// `β` \[1/m²\].
        #[schemars(range(min = 0))]
        weight: f64,
        /// One offset per agent \[m\].
        offsets: Vec<Vec<f64>>,
    },
}

impl FormationSpec {
    /// Checks the offsets' count and dimension (the gains are checked by the law's
    /// builder).
    pub fn validate(&self, v: &mut Problems, n: u32, dim: usize) {
        if let Self::Offset { offsets, .. } = self {
            v.count("law.formation.offsets", offsets.len(), n);
            for (k, o) in offsets.iter().enumerate() {
                if o.len() != dim || !o.iter().all(|x| x.is_finite()) {
                    v.push(
                        &format!("law.formation.offsets[{k}]"),
                        format!("{o:?}"),
                        format!("{dim} finite coordinates"),
                    );
                }
            }
        }
    }

    /// Agent `k`'s formation cost in `ℝᴺ`.
    pub fn for_agent<const N: usize>(&self, k: u32) -> FormationCost<f64, N> {
        match self {
            Self::None => FormationCost::None,
            Self::Distance { weight, distance } => FormationCost::Distance {
                weight: *weight,
                distance: *distance,
            },
            Self::Offset { weight, offsets } => FormationCost::Offset {
                weight: *weight,
                offset: offsets.get(k as usize).map_or_else(SVector::zeros, |o| {
                    SVector::from_iterator(o.iter().copied())
                }),
            },
        }
    }

    /// Agent `k`'s offset (zero without an offset cost).
    pub fn offset<const N: usize>(&self, k: u32) -> SVector<f64, N> {
        match self.for_agent::<N>(k) {
            FormationCost::Offset { offset, .. } => offset,
            _ => SVector::zeros(),
        }
    }
}

/// Where the formation cost is evaluated (`law.cost_point`).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CostPointSpec {
    /// At the sensor point (the default).
    #[default]
    Sensor,
    /// At the centre, as (4.118) writes it.
    Centre,
}

impl From<CostPointSpec> for CostPoint {
    fn from(c: CostPointSpec) -> Self {
        match c {
            CostPointSpec::Sensor => Self::Sensor,
            CostPointSpec::Centre => Self::Centre,
        }
    }
}

/// Checks a list of agent indices (`agents.blind`) for `n` agents.
pub fn validate_indices(v: &mut Problems, path: &str, list: &[u32], n: u32) {
    for (k, i) in list.iter().enumerate() {
        if *i >= n {
            v.push(
                &format!("{path}[{k}]"),
                i,
                format!("an agent index below {n}"),
            );
        }
    }
}

/// The field drawn under a plane panel of the coordinates `axes` (a slice through the
/// extremum for a field in space), the extremum marked.
pub fn backdrop<const N: usize>(field: &SimField<N>, goal: Goal, axes: [usize; 2]) -> Backdrop {
    let (peak, _) = field.extremum(goal);
    let f = field.clone();
    let coordinate = |p: &SVector<f64, N>, i: usize| p.get(i).copied().unwrap_or(0.0);
    let mark = [coordinate(&peak, axes[0]), coordinate(&peak, axes[1])];
    Backdrop {
        map: Arc::new(move |x, y| {
            let mut p = peak;
            if let Some(c) = p.get_mut(axes[0]) {
                *c = x;
            }
            if let Some(c) = p.get_mut(axes[1]) {
                *c = y;
            }
            f.value(&p)
        }),
        mark: Some(mark),
    }
}

/// `v` as owned names.
pub fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

/// The initial graph of `scenario` for building its agents.
///
/// # Errors
/// [`SimError::Config`] for a graph that cannot be built.
pub fn graph_of(scenario: &Scenario) -> Result<Graph, SimError> {
    scenario
        .graph()
        .map_err(|e| SimError::Config(format!("graph: {e}")))
}

/// The metrics of the cooperative seeking kinds, in the order [`CooperativeObserver`]
/// writes them.
pub fn cooperative_metrics() -> Vec<Metric> {
    vec![
        Metric::new("distance", "Distance to the source maxᵢ‖rᵢ − r*‖", "[m]"),
        Metric::new(
            "centroid_distance",
            "Distance of the centroid to the source ‖r̄ − r*‖",
            "[m]",
        ),
        Metric::new("max_gap", "Longest edge maxᵢⱼ‖rᵢ − rⱼ‖", "[m]"),
        Metric::new("disagreement", "Formation error ΣΣ aᵢⱼ φᵢⱼ (4.119)", ""),
        Metric::new(
            "lyapunov",
            "Network cost Σ|f* − f(rᵢ)| + (β/2)ΣΣ aᵢⱼ φᵢⱼ",
            "",
        ),
        Metric::new("value", "Mean field value f(rᵢ)", "f"),
    ]
}

/// The observer of a network of cooperative seekers in `ℝᴺ` whose centres are their
/// first `N` state words: the metrics of [`cooperative_metrics`], the network cost and
/// formation error by the laws' certificate (each agent's own law, for the agents that
/// differ: blind, their offsets).
#[derive(Debug)]
pub struct CooperativeObserver<L, const N: usize> {
    laws: Vec<L>,
    field: SimField<N>,
    formation: FormationSpec,
    source: SVector<f64, N>,
    peak: f64,
    goal: Goal,
}

impl<L, const N: usize> CooperativeObserver<L, N> {
    /// The observer of agents under `laws` (index order) in `field`.
    pub fn new(laws: Vec<L>, field: SimField<N>, formation: FormationSpec, goal: Goal) -> Self {
        let (source, peak) = field.extremum(goal);
        Self {
            laws,
            field,
            formation,
            source,
            peak,
            goal,
        }
    }
}

impl<L, const N: usize> NetworkObserver for CooperativeObserver<L, N>
where
    L: Certificate<f64, Agent = SeekingView<f64, N>, Sums = (f64, f64)> + Send + std::fmt::Debug,
{
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let centre = |s: &AgentSample| {
            SVector::<f64, N>::from_fn(|i, _| s.state.get(i).copied().unwrap_or(f64::NAN))
        };
        let sign = self.goal.sign::<f64>();
        let centres: Vec<SVector<f64, N>> = samples.iter().map(centre).collect();
        let views: Vec<SeekingView<f64, N>> = samples
            .iter()
            .zip(&centres)
            .map(|(s, r)| SeekingView {
                point: r - self.formation.offset::<N>(s.agent),
                suboptimality: sign * (self.peak - self.field.value(r)),
            })
            .collect();
        let mut sums = (0.0, 0.0);
        let mut gap: f64 = 0.0;
        for ((s, view), r) in samples.iter().zip(&views).zip(&centres) {
            let Some(law) = self.laws.get(s.agent as usize) else {
                continue;
            };
            let heard = present
                .neighbours(s.agent)
                .filter_map(|(w, j)| views.get(j).map(|v| (w, v)));
            law.accumulate(&mut sums, view, heard);
            for (_, j) in present.neighbours(s.agent) {
                if let Some(o) = centres.get(j) {
                    gap = gap.max((r - o).norm());
                }
            }
        }
        let figures = self
            .laws
            .first()
            .map(|l| l.figures(&sums))
            .unwrap_or_default();
        #[allow(clippy::cast_precision_loss)]
        let n = centres.len().max(1) as f64;
        let centroid = centres.iter().sum::<SVector<f64, N>>() / n;
        let distance = centres
            .iter()
            .map(|r| (r - self.source).norm())
            .fold(0.0, f64::max);
        let value = centres.iter().map(|r| self.field.value(r)).sum::<f64>() / n;
        out.clear();
        out.extend_from_slice(&[
            distance,
            (centroid - self.source).norm(),
            gap,
            figures.disagreement,
            figures.lyapunov,
            value,
        ]);
    }
}
