//! Agent kinds: what an agent of a scenario is, one module per kind.
//!
//! A kind pairs a plant (what moves), a law (what its computer runs) and a message
//! (what it broadcasts), and owns everything about them the rest of the simulator must
//! not know: its scenario sections and their validation (by the core crates' own
//! validated constructors, so a scenario that validates always builds), the agents'
//! initial conditions, the names of its state, command and estimate words
//! ([`Layout`]), its network metrics ([`NetworkObserver`]), its plot panels and how an
//! agent appears in a recording ([`Pose`]). The runner, the transports, the recorder,
//! the summary, the plots, the command line and Python see named vectors and metrics
//! only.
//!
//! | kind | plant | laws |
//! |---|---|---|
//! | `rigid_body` | rigid body (3.4)–(3.5) | the synchronization laws of Sections 3.2–3.3 |
//! | `time_varying_inertia` | body with inertia `I(ψ)` (3.90)–(3.99) | tracking (3.108) |
//! | `single_integrator` | `ẋ = u` in ℝ³ | linear consensus `uᵢ = −k Σⱼ aᵢⱼ(xᵢ − xⱼ)` |
//! | `unicycle` | unicycle at constant speed | heading consensus at a common turning rate |
//! | `sensing` | `θ̇ = u` in ℝ² or ℝ³ on paths or an orbit law, reading a quadratic field | the source-localization estimators of Section 4.2 |
//! | `holonomic_seeker` | `ẋ = u` in ℝ² or ℝ³ | gradient, Newton and adaptive-localization extremum seeking (4.83)–(4.117) |
//! | `unicycle_seeker` | unicycle at constant speed | cooperative source seeking (4.118)–(4.120) |
//! | `spatial_seeker` | constant-speed vehicle in space | the same with two heading dithers (Fig. 4.14–4.15) |
//! | `camouflage` | chaser and evader, unicycles or in space | motion camouflage by seeking (Fig. 4.18, 4.22), (4.139), (4.142) |
//! | `lti` | linear agent `ẋ = A(ρ)x + Bu + B₁f(x) + Dω` (5.1), (5.4) | consensus (5.7), its gain given or designed by LMI |
//! | `lagrangian` | `M(r)r̈ + C(r, ṙ)ṙ = f + ω` (5.37) | two-time-scale formation (5.76), (5.65) |
//!
//! A new kind is a new module with a [`KindEntry`] listed in [`KINDS`]; its per-agent
//! dynamics are [`vehicle::Vehicle`] over its [`vehicle::Model`], so the integrator, the
//! zero-order-hold exchange and the sampling are written once.

pub mod attitude;
pub mod camouflage;
pub mod cooperative;
pub mod disturbance;
pub mod field;
pub mod holonomic_seeker;
pub mod lagrangian;
pub mod lti;
pub mod points;
pub mod rigid_body;
pub mod seeking;
pub mod sensing;
pub mod single_integrator;
pub mod spatial_seeker;
pub mod tracking;
pub mod unicycle;
pub mod unicycle_seeker;
pub mod vehicle;

use std::fmt::Debug;
use std::sync::Arc;

use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::{AgentSample, NetworkSample};
use crate::scenario::{Problems, Scenario};

/// Which word of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Word {
    /// A word of [`AgentSample::state`].
    State(usize),
    /// A word of [`AgentSample::command`].
    Command(usize),
    /// A word of [`AgentSample::estimates`].
    Estimate(usize),
}

impl Word {
    /// The word's value in `sample`, `None` if the sample is shorter.
    pub fn of(self, sample: &AgentSample) -> Option<f64> {
        match self {
            Self::State(i) => sample.state.get(i),
            Self::Command(i) => sample.command.get(i),
            Self::Estimate(i) => sample.estimates.get(i),
        }
        .copied()
    }
}

/// One network metric a kind's observer reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// Its name in recordings, summaries and Python (`"disagreement"`, `"lyapunov"`,
    /// `"rate_error"`, …).
    pub name: String,
    /// What it measures, for plot titles (with the thesis's equation).
    pub title: String,
    /// Its axis label, unit included.
    pub label: String,
}

impl Metric {
    /// A metric `name` with a plot title and an axis label.
    pub fn new(name: &str, title: &str, label: &str) -> Self {
        Self {
            name: name.to_owned(),
            title: title.to_owned(),
            label: label.to_owned(),
        }
    }
}

/// One panel of a kind's figure.
#[derive(Clone, Debug, PartialEq)]
pub enum Panel {
    /// One word against time, one line per agent.
    Agents {
        /// The panel's title.
        title: String,
        /// The y-axis label, unit included.
        label: String,
        /// The word.
        word: Word,
    },
    /// A network metric (by index into [`Layout::metrics`]) against time.
    Metric(usize),
    /// The agents' paths in a plane, one line per agent, at one scale on both axes.
    Plane {
        /// The panel's title.
        title: String,
        /// The horizontal coordinate.
        x: Word,
        /// The vertical coordinate.
        y: Word,
        /// The axis label of both coordinates, unit included.
        label: String,
    },
    /// The agents' paths in a plane of any two coordinates of one unit, each axis
    /// labelled, at one scale on both axes, over the contour lines of a map if one is
    /// given (the field their sensors read).
    Map {
        /// The panel's title.
        title: String,
        /// The horizontal coordinate.
        x: Word,
        /// The vertical coordinate.
        y: Word,
        /// The axis labels, horizontal and vertical, units included.
        labels: [String; 2],
        /// The map drawn under the paths, if any.
        backdrop: Option<Backdrop>,
    },
    /// The agents' paths in space (an oblique view), with segments drawn in dashed
    /// (a desired shape).
    Space {
        /// The panel's title.
        title: String,
        /// The first coordinate.
        x: Word,
        /// The second coordinate.
        y: Word,
        /// The third (vertical) coordinate.
        z: Word,
        /// The axis label of the coordinates, unit included.
        label: String,
        /// Segments `[from, to]` drawn in, in the coordinates of the paths.
        shape: Vec<[[f64; 3]; 2]>,
    },
}

/// A scalar map of a plane panel's two coordinates, drawn as contour lines under the
/// paths: the field the agents sense (for a field in space, a slice of it).
#[derive(Clone)]
pub struct Backdrop {
    /// `(x, y) ↦ value` in the panel's coordinates (NaN where undefined).
    pub map: Arc<dyn Fn(f64, f64) -> f64 + Send + Sync>,
    /// A point marked with a cross and kept in view (the source), if any.
    pub mark: Option<[f64; 2]>,
}

impl Debug for Backdrop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Backdrop")
            .field("mark", &self.mark)
            .finish_non_exhaustive()
    }
}

/// Two backdrops are equal when they share their map.
impl PartialEq for Backdrop {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.map, &other.map) && self.mark == other.mark
    }
}

/// The names of everything an agent kind records, and how it is plotted.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layout {
    /// Names of the state words, in order.
    pub state: Vec<String>,
    /// Names of the command words.
    pub command: Vec<String>,
    /// Names of the estimate words (empty for a law without estimates).
    pub estimates: Vec<String>,
    /// The network metrics, in the order of [`NetworkSample::values`].
    pub metrics: Vec<Metric>,
    /// The figure's panels, top to bottom.
    pub panels: Vec<Panel>,
}

impl Layout {
    /// The word named `name` (state, then command, then estimates).
    pub fn word(&self, name: &str) -> Option<Word> {
        let find = |v: &[String]| v.iter().position(|n| n == name);
        find(&self.state)
            .map(Word::State)
            .or_else(|| find(&self.command).map(Word::Command))
            .or_else(|| find(&self.estimates).map(Word::Estimate))
    }

    /// The index of the metric named `name`.
    pub fn metric(&self, name: &str) -> Option<usize> {
        self.metrics.iter().position(|m| m.name == name)
    }

    /// Names of the metrics.
    pub fn metric_names(&self) -> Vec<String> {
        self.metrics.iter().map(|m| m.name.clone()).collect()
    }
}

/// Where an agent's frame is drawn in the recording's `world` frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position \[m\].
    pub translation: [f64; 3],
    /// Orientation, a unit quaternion `(w, x, y, z)`.
    pub rotation: [f64; 4],
}

/// Why a received message of a kind's words is refused.
pub type CheckFn = fn(&[f64]) -> Result<(), &'static str>;

/// What a kind's messages look like on the wire, and the check of their content.
#[derive(Clone, Copy, Debug)]
pub struct MessageSchema {
    /// The kind's tag ([`formation_wire::StateMessage::kind`]).
    pub kind: u32,
    /// The version of its layout ([`formation_wire::StateMessage::schema`]).
    pub version: u32,
    /// Its number of words.
    pub len: u32,
    /// The check of the words' content beyond finiteness (for an attitude: a unit
    /// quaternion).
    pub check: CheckFn,
}

impl PartialEq for MessageSchema {
    fn eq(&self, other: &Self) -> bool {
        (self.kind, self.version, self.len) == (other.kind, other.version, other.len)
    }
}

/// A check that accepts every finite message.
///
/// # Errors
/// Never.
pub fn any_content(_: &[f64]) -> Result<(), &'static str> {
    Ok(())
}

/// The bounds one word of a neighbour's message must lie in ([`Envelope`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WordBound {
    /// Largest magnitude `|w|` the word can legitimately take (`f64::INFINITY`: any).
    pub max_abs: f64,
    /// Largest change of the word per step between two messages of one sender
    /// (`f64::INFINITY`: any): messages `n` steps apart may differ by `n` times this.
    pub max_step_change: f64,
}

impl WordBound {
    /// No bound.
    pub const ANY: Self = Self {
        max_abs: f64::INFINITY,
        max_step_change: f64::INFINITY,
    };

    /// A bound on the magnitude only.
    pub const fn magnitude(max_abs: f64) -> Self {
        Self {
            max_abs,
            max_step_change: f64::INFINITY,
        }
    }
}

/// Where a word breaks its kind's [`Envelope`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Breach {
    /// The word's magnitude exceeds its bound.
    Magnitude {
        /// The word's index in the message.
        word: u32,
        /// Its value.
        value: f64,
        /// The bound on `|value|`.
        bound: f64,
    },
    /// The word changed more since the sender's last accepted message than it can in
    /// that many steps.
    Jump {
        /// The word's index in the message.
        word: u32,
        /// The change.
        change: f64,
        /// The largest change possible over those steps.
        bound: f64,
    },
}

/// The bounds a received message of a kind must lie in, derived from the scenario (its
/// initial conditions, gains, speeds, duration) by the kind ([`Kind::envelope`]): a
/// finite message outside them comes from a broken or hostile neighbour and never
/// reaches the law. The bounds are generous (a margin of 10–100 over what any agent of
/// the scenario can reach), so a legitimate message never breaks them.
///
/// One [`WordBound`] per message word, in order; missing words are unbounded, and an
/// empty envelope ([`Envelope::none`], the default of every kind) bounds nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Envelope {
    /// The bounds of the words, in the message's order.
    pub words: Vec<WordBound>,
}

impl Envelope {
    /// No bound at all.
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether some word has a step-to-step bound (the receiver then keeps each
    /// sender's last accepted words).
    pub fn bounds_jumps(&self) -> bool {
        self.words.iter().any(|b| b.max_step_change < f64::INFINITY)
    }

    /// Checks `words`, given the sender's last accepted words `previous` and the number
    /// of steps `steps` between the two messages (a jump bound grows with them; at
    /// least one step is allowed).
    ///
    /// # Errors
    /// The first [`Breach`] found.
    ///
    /// # Examples
    /// ```
    /// use formation_sim::kinds::{Breach, Envelope, WordBound};
    /// let e = Envelope { words: vec![WordBound { max_abs: 10.0, max_step_change: 0.5 }] };
    /// assert_eq!(e.check(&[3.0], Some(&[2.0]), 2), Ok(()));
    /// assert!(matches!(e.check(&[11.0], None, 1), Err(Breach::Magnitude { word: 0, .. })));
    /// assert!(matches!(e.check(&[3.0], Some(&[2.0]), 1), Err(Breach::Jump { word: 0, .. })));
    /// ```
    pub fn check(&self, words: &[f64], previous: Option<&[f64]>, steps: u64) -> Result<(), Breach> {
        #[allow(clippy::cast_precision_loss)]
        let steps = steps.max(1) as f64;
        for (i, (b, &w)) in self.words.iter().zip(words).enumerate() {
            let word = u32::try_from(i).unwrap_or(u32::MAX);
            // A NaN word breaks the bound too.
            if w.is_nan() || w.abs() > b.max_abs {
                return Err(Breach::Magnitude {
                    word,
                    value: w,
                    bound: b.max_abs,
                });
            }
            if let Some(&p) = previous.and_then(|p| p.get(i)) {
                let bound = b.max_step_change * steps;
                let change = (w - p).abs();
                if change.is_nan() || change > bound {
                    return Err(Breach::Jump {
                        word,
                        change,
                        bound,
                    });
                }
            }
        }
        Ok(())
    }
}

impl core::fmt::Display for Breach {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Magnitude { word, value, bound } => write!(
                f,
                "word {word} = {value:e} lies outside the scenario's envelope |w| ≤ {bound:e}"
            ),
            Self::Jump {
                word,
                change,
                bound,
            } => write!(
                f,
                "word {word} changed by {change:e} since the last accepted message, more than the {bound:e} its sender can move"
            ),
        }
    }
}

/// The network metrics of a kind, evaluated by the observer (the global view) at each
/// sampling instant. Never read by a law.
pub trait NetworkObserver: Send + Debug {
    /// Writes one value per [`Layout::metrics`] entry into `out` (cleared first), from the
    /// samples of the agents alive at that instant (index order) on the graph of that
    /// instant (a killed agent's edges are left out).
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>);
}

/// A scenario's agent kind, validated and built: the laws' gains checked by the core,
/// every initial condition computable.
pub trait Kind: Send + Sync + Debug {
    /// The kind's name in scenarios (`"rigid_body"`).
    fn name(&self) -> &'static str;

    /// The law's name for reports, e.g. `"(3.67)+(3.73)"`.
    fn law_name(&self) -> String;

    /// Number of agents.
    fn agent_count(&self) -> u32;

    /// What the kind records.
    fn layout(&self) -> &Layout;

    /// Its messages on the wire.
    fn message_schema(&self) -> MessageSchema;

    /// Whether its law's theorem needs a connected graph.
    fn needs_connected_graph(&self) -> bool;

    /// Agent `k`'s dynamics: its plant, its law, its initial state, its disturbance and
    /// its exogenous inputs, from the scenario's common sections (seed, step).
    ///
    /// # Errors
    /// [`SimError::Config`] for an agent index out of range.
    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError>;

    /// The observer of its network metrics.
    fn observer(&self, scenario: &Scenario) -> Box<dyn NetworkObserver>;

    /// Where agent `k` is drawn in a recording at `sample`.
    fn pose(&self, k: u32, sample: &AgentSample) -> Pose;

    /// The kind of the event by which its agents end a run before its duration (their
    /// end condition, [`AgentCore::ending`]: `"captured"`), if they have one.
    fn ending(&self) -> Option<&'static str> {
        None
    }

    /// The bounds a neighbour's message must lie in for this scenario (rates,
    /// positions, estimates, step-to-step changes), enforced with the other message
    /// checks by every agent over every transport. None, by default.
    fn envelope(&self, scenario: &Scenario) -> Envelope {
        let _ = scenario;
        Envelope::none()
    }

    /// Adds to `v` every setting of the kind that cannot apply on `graph` (the graph at
    /// the key path `path`: `graph` or `topology[k].graph`), e.g. a law whose theorem is
    /// for a line graph only.
    fn check_graph(&self, _graph: &Graph, _path: &str, _v: &mut Problems) {}

    /// The fastest rate of the kind's closed loop linearised at its equilibrium on
    /// `graph`, which the integration step must resolve; `None` for a kind that does
    /// not say.
    fn fastest_rate(&self, _graph: &Graph) -> Option<Rate> {
        None
    }
}

/// The fastest rate of a linearised closed loop, and where it comes from.
#[derive(Clone, Debug, PartialEq)]
pub struct Rate {
    /// The rate \[1/s\] (the largest magnitude of an eigenvalue).
    pub rate: f64,
    /// How it is made, with the values, e.g. `μ/λ_min(J) = 5/0.5`.
    pub formula: String,
    /// The key of the gain that sets it (the other key to change than `step`).
    pub key: &'static str,
}

impl Rate {
    /// The fastest of `rates` (the first of equal ones), `None` if there is none.
    pub fn fastest(rates: impl IntoIterator<Item = Self>) -> Option<Self> {
        rates
            .into_iter()
            .fold(None, |best: Option<Self>, r| match best {
                Some(b) if b.rate >= r.rate => Some(b),
                _ => Some(r),
            })
    }
}

/// The parts of a scenario a kind reads besides its own sections.
#[derive(Clone, Copy, Debug)]
pub struct Context {
    /// Number of steps of the run.
    pub steps: u64,
    /// The step `h` \[s\].
    pub step: f64,
}

/// A kind's parser: its sections of the scenario text to the built kind.
pub type ParseFn = fn(&str, &Context) -> Result<Box<dyn Kind>, ScenarioError>;

/// A kind's sections as a JSON Schema: the schema of the type its parser reads them
/// into (an object whose properties are the kind's top-level keys).
pub type SchemaFn = fn(&mut schemars::SchemaGenerator) -> schemars::Schema;

/// The schema of `T` itself (not a reference to it), for [`KindEntry::schema`].
pub fn schema_of<T: schemars::JsonSchema>(
    generator: &mut schemars::SchemaGenerator,
) -> schemars::Schema {
    T::json_schema(generator)
}

/// One kind in the registry: its name, the top-level sections it owns, their schema and
/// its parser.
pub struct KindEntry {
    /// The value of `agents.kind` that selects it.
    pub name: &'static str,
    /// The top-level keys its sections use (besides the common ones): the properties of
    /// [`KindEntry::schema`] (a test holds the two equal).
    pub keys: &'static [&'static str],
    /// The JSON Schema of its sections, derived from the types its parser reads.
    pub schema: SchemaFn,
    /// Parses and validates its sections of the scenario text (every problem found, with
    /// its key path), giving the built kind.
    pub parse: ParseFn,
}

impl Debug for KindEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KindEntry")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// Every agent kind this build knows.
pub const KINDS: &[KindEntry] = &[
    rigid_body::ENTRY,
    tracking::ENTRY,
    single_integrator::ENTRY,
    unicycle::ENTRY,
    sensing::ENTRY,
    holonomic_seeker::ENTRY,
    unicycle_seeker::ENTRY,
    spatial_seeker::ENTRY,
    camouflage::ENTRY,
    lti::ENTRY,
    lagrangian::ENTRY,
];

/// The kind named `name`.
pub fn entry(name: &str) -> Option<&'static KindEntry> {
    KINDS.iter().find(|e| e.name == name)
}

/// The network sample at one instant: the kind's observer on the graph reduced to the
/// agents present in `samples`.
pub(crate) fn network_sample(
    observer: &mut dyn NetworkObserver,
    graph: &Graph,
    samples: &[AgentSample],
) -> NetworkSample {
    let mut values = Vec::new();
    observer.observe(graph, samples, &mut values);
    NetworkSample {
        time: samples.first().map_or(0.0, |s| s.time),
        values,
    }
}

/// The agents present at an instant and their neighbours among them: a kind's observer
/// reads neighbourhoods through it, so a killed agent's edges drop out.
#[derive(Debug)]
pub struct Present<'a> {
    graph: &'a Graph,
    /// `position[agent]` in the samples, when some agents are missing.
    position: Option<Vec<Option<usize>>>,
}

impl<'a> Present<'a> {
    /// The agents of `samples` (index order) on `graph`.
    pub fn new(graph: &'a Graph, samples: &[AgentSample]) -> Self {
        let complete = samples.len() == graph.len()
            && samples
                .iter()
                .enumerate()
                .all(|(i, s)| s.agent as usize == i);
        let position = (!complete).then(|| {
            let mut pos = vec![None; graph.len()];
            for (p, s) in samples.iter().enumerate() {
                if let Some(slot) = pos.get_mut(s.agent as usize) {
                    *slot = Some(p);
                }
            }
            pos
        });
        Self { graph, position }
    }

    /// The neighbours `(a_kj, position of j in the samples)` of the agent `agent`,
    /// in index order, among the agents present.
    pub fn neighbours(&self, agent: u32) -> impl Iterator<Item = (f64, usize)> + Clone + '_ {
        self.graph
            .neighbors(agent as usize)
            .iter()
            .filter_map(move |l| {
                let j = l.agent as usize;
                let at = match &self.position {
                    None => Some(j),
                    Some(pos) => pos.get(j).copied().flatten(),
                };
                at.map(|p| (l.weight, p))
            })
    }
}
