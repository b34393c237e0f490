//! The laws' states, inputs, estimates, messages and commands as flat `f64` words, in
//! the order the simulator records them.

use formation_extremum::adaptive::AdaptiveEstimate;
use formation_extremum::camouflage::{CamouflageFilter, Target};
use formation_extremum::gradient::GradientEstimate;
use formation_extremum::newton::NewtonEstimate;
use formation_extremum::spatial::SpatialState;
use formation_extremum::unicycle::{SeekingFilters, SeekingMessage, UnicycleState};
use formation_law::Circle;
use formation_so3::nalgebra::{Quaternion, SMatrix, SVector, UnitQuaternion, Vector2, Vector3};

/// A value laid out as a fixed number of words.
pub trait Words: Sized {
    /// The number of words.
    const LEN: usize;
    /// Appends the words.
    fn write(&self, out: &mut Vec<f64>);
    /// The value of exactly [`Words::LEN`] words (`None` for another length, or a value
    /// that cannot be one: a zero quaternion).
    fn read(w: &[f64]) -> Option<Self>;
}

fn exact<const L: usize>(w: &[f64]) -> Option<&[f64; L]> {
    w.try_into().ok()
}

impl Words for () {
    const LEN: usize = 0;
    fn write(&self, _out: &mut Vec<f64>) {}
    fn read(w: &[f64]) -> Option<Self> {
        w.is_empty().then_some(())
    }
}

impl Words for f64 {
    const LEN: usize = 1;
    fn write(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
    fn read(w: &[f64]) -> Option<Self> {
        exact::<1>(w).map(|[x]| *x)
    }
}

impl<const R: usize, const C: usize> Words for SMatrix<f64, R, C> {
    const LEN: usize = R * C;
    /// Row by row.
    fn write(&self, out: &mut Vec<f64>) {
        out.extend(self.transpose().iter());
    }
    fn read(w: &[f64]) -> Option<Self> {
        (w.len() == R * C).then(|| SMatrix::from_row_iterator(w.iter().copied()))
    }
}

impl Words for UnicycleState<f64> {
    const LEN: usize = 3;
    fn write(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.0.x, self.0.y, self.1.0]);
    }
    fn read(w: &[f64]) -> Option<Self> {
        exact::<3>(w).map(|[x, y, t]| (Vector2::new(*x, *y), Circle(*t)))
    }
}

impl Words for SpatialState<f64> {
    const LEN: usize = 7;
    /// The position, then the attitude `(w, x, y, z)`.
    fn write(&self, out: &mut Vec<f64>) {
        let (p, q) = self;
        out.extend_from_slice(&[p.x, p.y, p.z, q.w, q.i, q.j, q.k]);
    }
    /// The quaternion is normalized (a zero one is refused).
    fn read(w: &[f64]) -> Option<Self> {
        let [x, y, z, qw, qx, qy, qz] = *exact::<7>(w)?;
        let q = Quaternion::new(qw, qx, qy, qz);
        let n = q.norm();
        (n.is_finite() && n > 0.0)
            .then(|| (Vector3::new(x, y, z), UnitQuaternion::new_unchecked(q / n)))
    }
}

/// Reads consecutive pieces of a word slice.
struct Cursor<'a>(&'a [f64]);

impl Cursor<'_> {
    fn take<W: Words>(&mut self) -> Option<W> {
        let (head, rest) = self.0.split_at_checked(W::LEN)?;
        self.0 = rest;
        W::read(head)
    }
}

impl<const N: usize> Words for GradientEstimate<f64, N> {
    const LEN: usize = 2 * N + 1;
    fn write(&self, out: &mut Vec<f64>) {
        self.parameter.write(out);
        out.push(self.measurement);
        self.gradient.write(out);
    }
    fn read(w: &[f64]) -> Option<Self> {
        if w.len() != Self::LEN {
            return None;
        }
        let mut c = Cursor(w);
        Some(Self {
            parameter: c.take()?,
            measurement: c.take()?,
            gradient: c.take()?,
        })
    }
}

impl<const N: usize> Words for NewtonEstimate<f64, N> {
    const LEN: usize = N + 1 + 2 * N * N;
    fn write(&self, out: &mut Vec<f64>) {
        self.parameter.write(out);
        out.push(self.measurement);
        self.hessian.write(out);
        self.inverse.write(out);
    }
    fn read(w: &[f64]) -> Option<Self> {
        if w.len() != Self::LEN {
            return None;
        }
        let mut c = Cursor(w);
        Some(Self {
            parameter: c.take()?,
            measurement: c.take()?,
            hessian: c.take()?,
            inverse: c.take()?,
        })
    }
}

impl<const N: usize> Words for AdaptiveEstimate<f64, N> {
    const LEN: usize = 2 + 2 * N;
    fn write(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.measurement, self.norm]);
        self.position.write(out);
        self.source.write(out);
    }
    fn read(w: &[f64]) -> Option<Self> {
        if w.len() != Self::LEN {
            return None;
        }
        let mut c = Cursor(w);
        Some(Self {
            measurement: c.take()?,
            norm: c.take()?,
            position: c.take()?,
            source: c.take()?,
        })
    }
}

impl Words for SeekingFilters<f64> {
    const LEN: usize = 2;
    fn write(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.field, self.formation]);
    }
    fn read(w: &[f64]) -> Option<Self> {
        exact::<2>(w).map(|[field, formation]| Self {
            field: *field,
            formation: *formation,
        })
    }
}

impl Words for CamouflageFilter<f64> {
    const LEN: usize = 1;
    fn write(&self, out: &mut Vec<f64>) {
        out.push(self.cost);
    }
    fn read(w: &[f64]) -> Option<Self> {
        exact::<1>(w).map(|[cost]| Self { cost: *cost })
    }
}

impl<const N: usize> Words for SeekingMessage<f64, N> {
    const LEN: usize = N + 1;
    fn write(&self, out: &mut Vec<f64>) {
        self.point.write(out);
        out.push(self.innovation);
    }
    fn read(w: &[f64]) -> Option<Self> {
        if w.len() != Self::LEN {
            return None;
        }
        let mut c = Cursor(w);
        Some(Self {
            point: c.take()?,
            innovation: c.take()?,
        })
    }
}

impl<const N: usize> Words for Target<f64, N> {
    const LEN: usize = 2 * N;
    /// The evader's position, then its velocity.
    fn write(&self, out: &mut Vec<f64>) {
        self.position.write(out);
        self.velocity.write(out);
    }
    fn read(w: &[f64]) -> Option<Self> {
        if w.len() != Self::LEN {
            return None;
        }
        let mut c = Cursor(w);
        Some(Self {
            position: c.take::<SVector<f64, N>>()?,
            velocity: c.take()?,
        })
    }
}

/// The words of `x`.
pub fn words<W: Words>(x: &W) -> Vec<f64> {
    let mut out = Vec::with_capacity(W::LEN);
    x.write(&mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip<W: Words + PartialEq + std::fmt::Debug>(x: &W) {
        let w = words(x);
        assert_eq!(w.len(), W::LEN);
        assert_eq!(W::read(&w).as_ref(), Some(x));
        assert!(W::read(&w[..w.len().saturating_sub(1)]).is_none() || W::LEN == 0);
    }

    #[test]
    fn every_layout_reads_back_what_it_writes() {
        round_trip(&GradientEstimate::<f64, 2> {
            parameter: SVector::from([1.0, 2.0]),
            measurement: 3.0,
            gradient: SVector::from([4.0, 5.0]),
        });
        round_trip(&NewtonEstimate::<f64, 2> {
            parameter: SVector::from([1.0, 2.0]),
            measurement: 3.0,
            hessian: SMatrix::from_row_slice(&[1.0, 2.0, 3.0, 4.0]),
            inverse: SMatrix::from_row_slice(&[5.0, 6.0, 7.0, 8.0]),
        });
        round_trip(&AdaptiveEstimate::<f64, 3> {
            measurement: 1.0,
            norm: 2.0,
            position: SVector::from([3.0, 4.0, 5.0]),
            source: SVector::from([6.0, 7.0, 8.0]),
        });
        round_trip(&SeekingMessage::<f64, 3> {
            point: SVector::from([1.0, 2.0, 3.0]),
            innovation: 4.0,
        });
        round_trip(&Target::<f64, 2> {
            position: SVector::from([1.0, 2.0]),
            velocity: SVector::from([3.0, 4.0]),
        });
        round_trip(&(Vector2::new(1.0, 2.0), Circle(0.5)));
        let m = SMatrix::<f64, 2, 2>::from_row_slice(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(words(&m), vec![1.0, 2.0, 3.0, 4.0]);
        let s = SpatialState::<f64>::read(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0]).unwrap();
        assert_eq!(s.1, UnitQuaternion::identity());
        assert!(SpatialState::<f64>::read(&[0.0; 7]).is_none());
    }
}
