//! One sensing agent: the single integrator `θ̇ = u` of the core, its motion, its field
//! reading, and the core's filtered estimator ([`Filtered`]) behind it.

use std::fmt::Debug;
use std::marker::PhantomData;
use std::sync::Arc;

use formation_consensus::estimation::{Filtered, FilteredEstimate, Parametrization};
use formation_consensus::linear::SingleIntegrator;
use formation_law::{AgentLaw, Neighbor, Output};
use formation_so3::nalgebra::{SVector, Vector3};

use super::super::vehicle::Model;
use super::super::{MessageSchema, any_content};
use super::estimator::Estimator;
use super::field::SourceField;
use super::motion::Motion;

/// What a sensing agent measures: its position \[m\] and the field value there \[u\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Reading<const N: usize> {
    pub(super) position: SVector<f64, N>,
    pub(super) value: f64,
}

/// The law of one sensing agent: its motion (the velocity command) beside the filtered
/// estimator `L` (the estimate rates), which share nothing but the reading.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sensor<Q, L, const N: usize, const P: usize> {
    pub(super) estimator: Filtered<f64, Q, L, N, P>,
    pub(super) motion: Motion<N>,
}

impl<Q, L, const N: usize, const P: usize> AgentLaw<f64> for Sensor<Q, L, N, P>
where
    Q: Parametrization<f64, N, P>,
    L: Estimator<P>,
{
    type State = Reading<N>;
    type Input = ();
    type Estimate = FilteredEstimate<f64, L::Estimate, P>;
    type Message = L::Message;
    type Command = SVector<f64, N>;

    #[inline]
    fn output(
        &self,
        t: f64,
        own: &Reading<N>,
        _input: &(),
        estimate: &Self::Estimate,
        neighbours: &[Neighbor<f64, L::Message>],
    ) -> Output<SVector<f64, N>, Self::Estimate> {
        let out = self
            .estimator
            .output(t, &own.position, &own.value, estimate, neighbours);
        Output {
            command: self.motion.velocity(t, &own.position),
            estimate_rate: out.estimate_rate,
        }
    }

    #[inline]
    fn broadcast(&self, own: &Reading<N>, estimate: &Self::Estimate) -> L::Message {
        self.estimator.broadcast(&own.position, estimate)
    }

    fn constrain(&self, estimate: &mut Self::Estimate) {
        self.estimator.constrain(estimate);
    }
}

/// The wire layout of the estimator `L`.
pub(super) fn schema<L: Estimator<P>, const P: usize>() -> MessageSchema {
    MessageSchema {
        kind: L::TAG,
        version: 1,
        len: u32::try_from(L::WORDS).unwrap_or(u32::MAX),
        check: any_content,
    }
}

/// The glue of a sensing agent: the field it reads and how its words look.
pub(super) struct SensingModel<Q, L, const N: usize, const P: usize> {
    pub(super) field: Arc<SourceField<N>>,
    pub(super) parametrization: Q,
    pub(super) law: PhantomData<fn() -> L>,
}

impl<Q: Debug, L, const N: usize, const P: usize> Debug for SensingModel<Q, L, N, P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SensingModel")
            .field("field", &self.field)
            .field("parametrization", &self.parametrization)
            .finish()
    }
}

/// Appends the source position and the upper triangle of `H` (row by row) that `eta`
/// describes under `q`; NaN where the estimated `H` is singular.
pub(super) fn recovered_words<Q, const N: usize, const P: usize>(
    q: &Q,
    eta: &SVector<f64, P>,
    out: &mut Vec<f64>,
) where
    Q: Parametrization<f64, N, P>,
{
    match q.recover(eta) {
        Ok(s) => {
            out.extend_from_slice(s.position.as_slice());
            for r in 0..N {
                for c in r..N {
                    out.push(s.hessian[(r, c)]);
                }
            }
        }
        Err(_) => out.extend(std::iter::repeat_n(f64::NAN, N + N * (N + 1) / 2)),
    }
}

impl<Q, L, const N: usize, const P: usize> Model for SensingModel<Q, L, N, P>
where
    Q: Parametrization<f64, N, P> + Send + Sync + Debug + 'static,
    L: Estimator<P>,
{
    type Plant = SingleIntegrator<N>;
    type Law = Sensor<Q, L, N, P>;
    type Source = ();

    #[inline]
    fn measure(&self, t: f64, x: &SVector<f64, N>) -> Reading<N> {
        Reading {
            position: *x,
            value: self.field.value(t, x),
        }
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(
        &self,
        _t: f64,
        u: &SVector<f64, N>,
        _disturbance: &Vector3<f64>,
    ) -> SVector<f64, N> {
        *u
    }

    fn schema(&self) -> MessageSchema {
        schema::<L, P>()
    }

    fn encode(
        &self,
        law: &Self::Law,
        _t: f64,
        _x: &SVector<f64, N>,
        estimate: &FilteredEstimate<f64, L::Estimate, P>,
        words: &mut [f64],
    ) {
        law.estimator.inner().encode(&estimate.inner, words);
    }

    fn decode(&self, words: &[f64]) -> L::Message {
        L::decode(words)
    }

    fn state_words(&self, _t: f64, x: &SVector<f64, N>, out: &mut Vec<f64>) {
        out.extend_from_slice(x.as_slice());
    }

    fn command_words(&self, u: &SVector<f64, N>, out: &mut Vec<f64>) {
        out.extend_from_slice(u.as_slice());
    }

    fn estimate_words(&self, estimate: &FilteredEstimate<f64, L::Estimate, P>, out: &mut Vec<f64>) {
        L::words(&estimate.inner, out);
        recovered_words(&self.parametrization, &L::eta(&estimate.inner), out);
    }
}
