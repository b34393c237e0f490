//! The curves of Figs. 4.1–4.4: the guaranteed rate of the consensus estimator against
//! the consensus measure `x ∈ [−1, 1]` for families of `b` and `c`, as CSV on stdout,
//! then the worst case of each curve ((4.65) for the sum form, (4.68) for the max form).
//!
//! The thesis prints the figures without their parameters; the families below (the
//! consensus coefficient `a`, and `c ≥ 2b` as Section 4.2.4 notes) show their shapes:
//! Fig. 4.1 the sum form (4.62) with `b ≥ 0` (minimum at `x² < ½`), Fig. 4.2 with `b < 0`
//! (minimum at `x² > ½`), Fig. 4.3 the max form with a weak and a strong consensus term
//! (the minimum moves towards `x = ±1` as `a ∝ λ₂` grows), Fig. 4.4 a case where the
//! bound is largest at consensus, `x = ±1`. The last block is the bound of a ring of
//! four agents computed from its physical parameters.
//!
//! Run: `cargo run -p formation-consensus --example rate_bound_curves > curves.csv`.

use formation_consensus::estimation::analysis::{MaxForm, RateBound, RateBoundInputs, SumForm};

const POINTS: usize = 201;

/// One curve: figure, form, `(a, b, c)`, the points `(x, value)` and its worst point.
type Curve = (
    &'static str,
    &'static str,
    f64,
    f64,
    f64,
    Vec<(f64, f64)>,
    (f64, f64),
);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sum = |a, b, c| SumForm { a, b, c };
    let max = |a, b, c| MaxForm { a, b, c };
    let mut curves: Vec<Curve> = Vec::new();
    let mut add_sum = |fig, f: SumForm| {
        let w = f.worst();
        curves.push((fig, "sum", f.a, f.b, f.c, f.curve(POINTS), (w.x, w.value)));
    };
    for (b, c) in [(0.0, 0.5), (0.25, 0.5), (0.5, 1.0), (0.5, 2.0)] {
        add_sum("4.1", sum(1.0, b, c));
    }
    for (b, c) in [(-0.25, 0.5), (-0.5, 1.0), (-0.75, 1.5)] {
        add_sum("4.2", sum(1.0, b, c));
    }
    let bound = RateBound::try_new(RateBoundInputs {
        agents: 4,
        window: 1.0,
        alpha0: 0.5,
        beta0: 2.0,
        regressor_bound: 1.0,
        normalization_bound: 2.0,
        gain_min: 1.0,
        gain_max: 1.0,
        lambda2: 2.0,
        lambda_max: 4.0,
    })?;
    add_sum("ring4", bound.sum_form());
    let mut add_max = |fig, f: MaxForm| {
        let w = f.worst();
        curves.push((fig, "max", f.a, f.b, f.c, f.curve(POINTS), (w.x, w.value)));
    };
    for a in [0.25, 2.0] {
        for (b, c) in [(1.0, 0.5), (1.0, 2.0)] {
            add_max("4.3", max(a, b, c));
        }
    }
    add_max("4.4", max(0.2, 3.0, 0.5));
    add_max("ring4", bound.max_form());

    println!("figure,form,a,b,c,x,value");
    for (fig, form, a, b, c, points, _) in &curves {
        for (x, v) in points {
            println!("{fig},{form},{a},{b},{c},{x},{v}");
        }
    }
    println!();
    println!("figure,form,a,b,c,x_worst,value_worst");
    for (fig, form, a, b, c, _, (x, v)) in &curves {
        println!("{fig},{form},{a},{b},{c},{x},{v}");
    }
    Ok(())
}
