//! The sections of the kind `holonomic_seeker` as written, and the laws they build.

use formation_extremum::Goal;
use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
use formation_extremum::dither::Dither;
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::newton::NewtonSeeker;
use formation_so3::nalgebra::SVector;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::kinds::field::FieldSpec;
use crate::kinds::points::PositionSpec;
use crate::kinds::seeking::{GoalSpec, ToneSpec};

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
pub(super) struct Spec {
    pub(super) agents: Agents,
    pub(super) field: FieldSpec,
    pub(super) law: Law,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum Agents {
    HolonomicSeeker(HolonomicAgents),
}

fn two() -> usize {
    2
}

/// A group of holonomic seekers (`[agents]`, `kind = "holonomic_seeker"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HolonomicAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// 2 (the plane) or 3 (space).
    #[serde(default = "two")]
    #[schemars(range(min = 2, max = 3))]
    pub dimension: usize,
    /// Initial positions \[m\].
    pub position: PositionSpec,
    /// Initial estimates `θ̂(0)` \[m\] (default: the positions).
    #[serde(default)]
    pub estimate: Option<PositionSpec>,
}

/// One agent's dither: a tone per coordinate, each optional.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DitherSpec {
    /// The tone on `x`.
    #[serde(default)]
    pub x: Option<ToneSpec>,
    /// The tone on `y`.
    #[serde(default)]
    pub y: Option<ToneSpec>,
    /// The tone on `z` (space only).
    #[serde(default)]
    pub z: Option<ToneSpec>,
}

impl DitherSpec {
    /// The dither in `ℝᴺ`.
    ///
    /// # Errors
    /// `(coordinate, message)` for a bad tone or a coordinate beyond `N` (an empty
    /// coordinate for a problem of the whole dither).
    pub fn build<const N: usize>(&self) -> Result<Dither<f64, N>, (String, String)> {
        let mut tones = [None; N];
        for (k, (name, tone)) in [("x", self.x), ("y", self.y), ("z", self.z)]
            .into_iter()
            .enumerate()
        {
            let Some(tone) = tone else { continue };
            let Some(slot) = tones.get_mut(k) else {
                return Err((name.to_owned(), format!("no coordinate {name} in ℝ{N}")));
            };
            *slot = Some(tone.build().map_err(|e| (name.to_owned(), e))?);
        }
        Dither::try_new(tones).map_err(|e| (String::new(), e.to_string()))
    }
}

/// What the adaptive law measures.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MeasurementSpec {
    /// The squared distance `d²` to the source (the field is `‖r − r*‖²`).
    SquaredDistance,
    /// An isotropic quadratic `f* + (κ/2)‖r − r*‖²` with a known curvature `κ ≠ 0`.
    Isotropic {
        /// `κ` \[1/m²\].
        curvature: f64,
    },
}

/// The law section.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Law {
    /// Perturbation (gradient) extremum seeking.
    Gradient {
        /// `K > 0`.
        #[schemars(extend("exclusiveMinimum" = 0))]
        gain: f64,
        /// Maximize or minimize.
        #[serde(default)]
        goal: GoalSpec,
        /// The high-pass cutoff `ω_h` \[rad/s\].
        #[serde(default)]
        high_pass: Option<f64>,
        /// The low-pass cutoff `ω_l` \[rad/s\].
        #[serde(default)]
        low_pass: Option<f64>,
        /// `κ ≥ 0` \[1/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        consensus: f64,
        /// `k_p ≥ 0` \[1/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        tracking: f64,
        /// The speed limit \[m/s\].
        #[serde(default)]
        speed_limit: Option<f64>,
        /// One dither per agent, or one for all.
        dither: Vec<DitherSpec>,
    },
    /// Newton-based extremum seeking.
    Newton {
        /// `K > 0` \[1/s\], the averaged rate.
        #[schemars(extend("exclusiveMinimum" = 0))]
        gain: f64,
        /// Maximize or minimize.
        #[serde(default)]
        goal: GoalSpec,
        /// `ω_H > 0` \[rad/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        hessian_cutoff: f64,
        /// `ω_R > 0` \[1/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        riccati_rate: f64,
        /// `γ₀ > 0` of `Γ(0) = ±γ₀ I` (default 1).
        #[serde(default)]
        #[schemars(extend("exclusiveMinimum" = 0))]
        inverse_scale: Option<f64>,
        /// The high-pass cutoff \[rad/s\].
        #[serde(default)]
        high_pass: Option<f64>,
        /// `κ ≥ 0` \[1/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        consensus: f64,
        /// `k_p ≥ 0` \[1/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        tracking: f64,
        /// The speed limit \[m/s\].
        #[serde(default)]
        speed_limit: Option<f64>,
        /// One dither per agent, or one for all.
        dither: Vec<DitherSpec>,
    },
    /// Adaptive localization.
    Adaptive {
        /// `γ > 0`.
        #[schemars(extend("exclusiveMinimum" = 0))]
        adaptation: f64,
        /// `α > 0` \[rad/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        cutoff: f64,
        /// `K`, one gain per coordinate \[1/s\].
        position_gain: Vec<f64>,
        /// What is measured.
        measurement: MeasurementSpec,
        /// `κ ≥ 0` \[1/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        consensus: f64,
        /// The speed limit \[m/s\].
        #[serde(default)]
        speed_limit: Option<f64>,
        /// One velocity dither per agent (amplitudes in m/s), or one for all.
        dither: Vec<DitherSpec>,
    },
}

impl Law {
    pub(super) fn dithers(&self) -> &[DitherSpec] {
        match self {
            Self::Gradient { dither, .. }
            | Self::Newton { dither, .. }
            | Self::Adaptive { dither, .. } => dither,
        }
    }

    /// The extremum the laws look for.
    pub(super) fn goal(&self) -> Goal {
        match self {
            Self::Gradient { goal, .. } | Self::Newton { goal, .. } => (*goal).into(),
            Self::Adaptive { measurement, .. } => match measurement {
                MeasurementSpec::SquaredDistance => Goal::Minimize,
                MeasurementSpec::Isotropic { curvature } if *curvature > 0.0 => Goal::Minimize,
                MeasurementSpec::Isotropic { .. } => Goal::Maximize,
            },
        }
    }

    pub(super) fn name(&self) -> &'static str {
        match self {
            Self::Gradient { .. } => "gradient extremum seeking (4.113)-(4.117)",
            Self::Newton { .. } => "Newton extremum seeking (Remark 4.6)",
            Self::Adaptive { .. } => "adaptive localization (4.83)-(4.112)",
        }
    }
}

/// One agent's law of a `[law]` section, built by the core's builders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HolonomicLaw<const N: usize> {
    /// Perturbation extremum seeking.
    Gradient(GradientSeeker<f64, N>),
    /// Newton extremum seeking, and the scale `γ₀` of its initial inverse.
    Newton(NewtonSeeker<f64, N>, f64),
    /// Adaptive localization.
    Adaptive(AdaptiveSeeker<f64, N>),
}

fn law_key(message: &str) -> String {
    let name = message.split(' ').next().unwrap_or("");
    format!("law.{name}")
}

impl Law {
    /// Agent `k`'s law in `ℝᴺ` (its dither the `k`-th, or the only one).
    ///
    /// # Errors
    /// `(key path, message)` of the first bad parameter.
    pub fn for_agent<const N: usize>(&self, k: u32) -> Result<HolonomicLaw<N>, (String, String)> {
        build::<N>(self, k)
    }
}

/// Agent `k`'s law; `Err((key path, message))`.
#[allow(clippy::too_many_lines)] // one arm per law, each a builder call
pub(super) fn build<const N: usize>(
    law: &Law,
    k: u32,
) -> Result<HolonomicLaw<N>, (String, String)> {
    let dithers = law.dithers();
    let index = if dithers.len() == 1 { 0 } else { k as usize };
    let dither = dithers
        .get(index)
        .ok_or_else(|| {
            (
                "law.dither".to_owned(),
                "one dither per agent, or one for all".to_owned(),
            )
        })?
        .build::<N>()
        .map_err(|(c, e)| {
            let key = if c.is_empty() {
                format!("law.dither[{index}]")
            } else {
                format!("law.dither[{index}].{c}")
            };
            (key, e)
        })?;
    let err = |e: String| (law_key(&e), e);
    match law {
        Law::Gradient {
            gain,
            goal,
            high_pass,
            low_pass,
            consensus,
            tracking,
            speed_limit,
            ..
        } => {
            let mut b = GradientSeeker::builder(*gain, (*goal).into(), dither)
                .consensus(*consensus)
                .tracking(*tracking);
            if let Some(c) = high_pass {
                b = b.high_pass(*c);
            }
            if let Some(c) = low_pass {
                b = b.low_pass(*c);
            }
            if let Some(v) = speed_limit {
                b = b.speed_limit(*v);
            }
            let l = b.build().map_err(|e| err(e.to_string()))?;
            Ok(HolonomicLaw::Gradient(l))
        }
        Law::Newton {
            gain,
            goal,
            hessian_cutoff,
            riccati_rate,
            inverse_scale,
            high_pass,
            consensus,
            tracking,
            speed_limit,
            ..
        } => {
            let mut b = NewtonSeeker::builder(
                *gain,
                (*goal).into(),
                dither,
                *hessian_cutoff,
                *riccati_rate,
            )
            .consensus(*consensus)
            .tracking(*tracking);
            if let Some(c) = high_pass {
                b = b.high_pass(*c);
            }
            if let Some(v) = speed_limit {
                b = b.speed_limit(*v);
            }
            let scale = inverse_scale.unwrap_or(1.0);
            if !(scale.is_finite() && scale > 0.0) {
                return Err((
                    "law.inverse_scale".to_owned(),
                    format!("inverse_scale = {scale}, expected a finite value > 0"),
                ));
            }
            let l = b.build().map_err(|e| err(e.to_string()))?;
            Ok(HolonomicLaw::Newton(l, scale))
        }
        Law::Adaptive {
            adaptation,
            cutoff,
            position_gain,
            measurement,
            consensus,
            speed_limit,
            ..
        } => {
            if position_gain.len() != N {
                return Err((
                    "law.position_gain".to_owned(),
                    format!("{N} gains, one per coordinate"),
                ));
            }
            let m = match measurement {
                MeasurementSpec::SquaredDistance => Measurement::SquaredDistance,
                MeasurementSpec::Isotropic { curvature } => Measurement::Isotropic {
                    curvature: *curvature,
                },
            };
            let mut b = AdaptiveSeeker::builder(
                *adaptation,
                *cutoff,
                SVector::from_iterator(position_gain.iter().copied()),
                dither,
                m,
            )
            .consensus(*consensus);
            if let Some(v) = speed_limit {
                b = b.speed_limit(*v);
            }
            let l = b.build().map_err(|e| err(e.to_string()))?;
            Ok(HolonomicLaw::Adaptive(l))
        }
    }
}
