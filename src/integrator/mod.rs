//! Adaptive explicit Runge-Kutta integration: Dormand-Prince 5(4) with PI step control and
//! dense output, on fixed-size stack vectors (no allocation per step).

mod controller;
mod tableau;

use nalgebra::SVector;

use controller::PiController;

use crate::error::StopCause;

/// A first-order system `y' = f(t, y)` of fixed size `N`.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side at `(t, y)`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// The right-hand side at a trial step's end `(t, y)`, its last stage: the state the
    /// step, once accepted, hands its observer. [`OdeSystem::rhs`] unless the system keeps
    /// what it computed there for the observer.
    #[inline]
    fn rhs_at_step_end(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        self.rhs(t, y)
    }
}

/// Step-size limits and the step budget.
#[derive(Debug, Clone, Copy)]
pub struct StepLimits {
    /// First trial step (s).
    pub initial: f64,
    /// Largest step (s).
    pub max: f64,
    /// A step that must shrink below this has collapsed (s).
    pub min: f64,
    /// Accepted plus rejected steps before giving up.
    pub max_steps: u64,
}

/// Mixed error tolerances: component `i` is held to `atol[i] + rtol |y_i|`.
#[derive(Debug, Clone, Copy)]
pub struct Tolerances<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: SVector<f64, N>,
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Steps accepted.
    pub accepted: u64,
    /// Steps rejected by the error test.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
}

/// One accepted step, with its continuous extension for output between its ends.
pub struct Step<'a, const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step.
    pub t1: f64,
    /// State at the end of the step.
    pub y1: &'a SVector<f64, N>,
    dense: &'a [SVector<f64, N>; 5],
}

impl<const N: usize> Step<'_, N> {
    /// The state at `t` within `[t0, t1]` by the order-4 continuous extension (Hairer's
    /// `contd5`), so output times are independent of the step sizes.
    pub fn interpolate(&self, t: f64) -> SVector<f64, N> {
        contd5(self.dense, self.t0, self.t1, t)
    }

    /// The step's continuous extension as an owned copy, to look back into once the
    /// integration has moved on.
    pub fn dense(&self) -> Dense<N> {
        Dense {
            t0: self.t0,
            t1: self.t1,
            coefficients: *self.dense,
        }
    }
}

/// The continuous extension of one accepted step, kept after the step.
#[derive(Debug, Clone, Copy)]
pub struct Dense<const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step.
    pub t1: f64,
    coefficients: [SVector<f64, N>; 5],
}

impl<const N: usize> Dense<N> {
    /// The state at `t` within `[t0, t1]`, as [`Step::interpolate`].
    pub fn interpolate(&self, t: f64) -> SVector<f64, N> {
        contd5(&self.coefficients, self.t0, self.t1, t)
    }
}

/// Hairer's order-4 continuous extension of DOPRI5 over the step `[t0, t1]` at `t`.
fn contd5<const N: usize>(
    dense: &[SVector<f64, N>; 5],
    t0: f64,
    t1: f64,
    t: f64,
) -> SVector<f64, N> {
    let s = (t - t0) / (t1 - t0);
    let s1 = 1.0 - s;
    let [r1, r2, r3, r4, r5] = dense;
    r1 + (r2 + (r3 + (r4 + r5 * s1) * s) * s1) * s
}

/// What an observer of the steps asks of the integration after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Take the next step.
    Continue,
    /// End the run here, at the step just taken: the observer has its answer.
    Stop,
}

impl From<()> for Flow {
    fn from(_: ()) -> Flow {
        Flow::Continue
    }
}

/// Integrates `system` from `(t0, y0)` to `t_end`, calling `observe` after every accepted
/// step; `observe` may stop the run by returning its cause, or end it early at the step just
/// taken with [`Flow::Stop`]. Returns the state where the run ended and the counters.
pub fn integrate<const N: usize, S, O, F>(
    system: &S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    limits: StepLimits,
    tolerances: &Tolerances<N>,
    mut observe: O,
) -> Result<(SVector<f64, N>, Stats), StopCause>
where
    S: OdeSystem<N>,
    O: FnMut(&Step<'_, N>) -> Result<F, StopCause>,
    F: Into<Flow>,
{
    use tableau::{A, C, D, E};

    let mut stats = Stats::default();
    let mut controller = PiController::default();
    let mut t = t0;
    let mut y = y0;
    let mut h = limits.initial.clamp(limits.min, limits.max).min(t_end - t0);
    let mut k = [SVector::<f64, N>::zeros(); 7];
    k[0] = system.rhs(t, &y);
    stats.rhs_evaluations += 1;
    let mut dense = [SVector::<f64, N>::zeros(); 5];

    while t < t_end {
        if stats.accepted + stats.rejected >= limits.max_steps {
            return Err(StopCause::StepBudget {
                t,
                max_steps: limits.max_steps,
                h,
            });
        }
        let last = t + h >= t_end;
        if last {
            h = t_end - t;
        }
        // Row 7 of A is B: the last stage's argument is the new solution.
        let mut y_new = y;
        for i in 1..7 {
            let mut yi = y;
            for (j, kj) in k.iter().enumerate().take(i) {
                if A[i][j] != 0.0 {
                    yi += kj * (h * A[i][j]);
                }
            }
            k[i] = if i < 6 {
                system.rhs(t + C[i] * h, &yi)
            } else {
                system.rhs_at_step_end(t + h, &yi)
            };
            y_new = yi;
        }
        stats.rhs_evaluations += 6;
        let mut err = SVector::<f64, N>::zeros();
        for i in 0..7 {
            if E[i] != 0.0 {
                err += k[i] * (h * E[i]);
            }
        }
        let mut sum = 0.0;
        for i in 0..N {
            let scale = tolerances.atol[i] + tolerances.rtol * y[i].abs().max(y_new[i].abs());
            let r = err[i] / scale;
            sum += r * r;
        }
        let error = (sum / N as f64).sqrt();
        let (accept, h_next) = controller.propose(error, h);
        if accept {
            let ydiff = y_new - y;
            let bspl = k[0] * h - ydiff;
            dense[0] = y;
            dense[1] = ydiff;
            dense[2] = bspl;
            dense[3] = ydiff - k[6] * h - bspl;
            let mut r5 = SVector::<f64, N>::zeros();
            for i in 0..7 {
                if D[i] != 0.0 {
                    r5 += k[i] * (h * D[i]);
                }
            }
            dense[4] = r5;
            let t_new = if last { t_end } else { t + h };
            stats.accepted += 1;
            let flow = observe(&Step {
                t0: t,
                t1: t_new,
                y1: &y_new,
                dense: &dense,
            })?
            .into();
            t = t_new;
            y = y_new;
            if flow == Flow::Stop {
                break;
            }
            k[0] = k[6];
        } else {
            stats.rejected += 1;
        }
        h = h_next.min(limits.max);
        if h < limits.min {
            // Only a rejected step that must shrink below the floor has collapsed; an accepted
            // one still growing from a small start just takes the floor.
            if accept && error.is_finite() {
                h = limits.min;
                continue;
            }
            return Err(if error.is_finite() {
                StopCause::StepCollapsed {
                    t,
                    h,
                    h_min: limits.min,
                    error_norm: error,
                }
            } else {
                StopCause::NonFinite { t, h }
            });
        }
    }
    Ok((y, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// `y'' = -y`: solution `(cos t, -sin t)` from `(1, 0)`.
    struct Harmonic;

    impl OdeSystem<2> for Harmonic {
        fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
            Vector2::new(y[1], -y[0])
        }
    }

    fn limits(initial: f64) -> StepLimits {
        StepLimits {
            initial,
            max: 1.0,
            min: 1e-14,
            max_steps: 1_000_000,
        }
    }

    fn tolerances(tol: f64) -> Tolerances<2> {
        Tolerances {
            rtol: tol,
            atol: Vector2::repeat(tol),
        }
    }

    #[test]
    fn fixed_steps_converge_at_fifth_order() {
        // With a tolerance that accepts every step and a step cap, the step is fixed: halving
        // it must divide the global error by about 2^5.
        let error_at = |h: f64| {
            let lim = StepLimits {
                max: h,
                ..limits(h)
            };
            let (y, _) = integrate(
                &Harmonic,
                0.0,
                Vector2::new(1.0, 0.0),
                2.0,
                lim,
                &tolerances(1.0),
                |_| Ok(()),
            )
            .unwrap();
            (y - Vector2::new(2.0f64.cos(), -(2.0f64.sin()))).norm()
        };
        let e1 = error_at(0.1);
        let e2 = error_at(0.05);
        let order = (e1 / e2).log2();
        // Measured: 5.004.
        assert!((4.9..5.1).contains(&order), "observed order {order}");
    }

    #[test]
    fn counters_match_the_evaluations_and_steps_the_system_sees() {
        /// The harmonic oscillator, counting its right-hand-side calls.
        struct Counting(std::cell::Cell<u64>);
        impl OdeSystem<2> for Counting {
            fn rhs(&self, t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                self.0.set(self.0.get() + 1);
                Harmonic.rhs(t, y)
            }
        }
        let system = Counting(std::cell::Cell::new(0));
        let mut observed = 0u64;
        let (_, stats) = integrate(
            &system,
            0.0,
            Vector2::new(1.0, 0.0),
            3.0,
            // A first trial step far too long for the tolerance, so that steps get rejected.
            limits(1.0),
            &tolerances(1e-9),
            |_| {
                observed += 1;
                Ok(())
            },
        )
        .unwrap();
        assert!(stats.rejected > 0, "{stats:?}");
        assert_eq!(stats.rhs_evaluations, system.0.get());
        assert_eq!(stats.accepted, observed);
        // First-same-as-last: one evaluation to start, six per attempted step.
        assert_eq!(
            stats.rhs_evaluations,
            1 + 6 * (stats.accepted + stats.rejected)
        );
    }

    /// How integrating `system` from `(0, y0)` to `t_end` stops early.
    fn failure<S: OdeSystem<2>>(
        system: &S,
        y0: Vector2<f64>,
        t_end: f64,
        lim: StepLimits,
        tol: f64,
    ) -> StopCause {
        integrate(system, 0.0, y0, t_end, lim, &tolerances(tol), |_| Ok(())).unwrap_err()
    }

    /// Least-squares slope of `ln y` against `ln x`.
    fn log_log_slope(points: &[(f64, f64)]) -> f64 {
        let n = points.len() as f64;
        let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|&(x, y)| (x.ln(), y.ln())).unzip();
        let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
        let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
        sxy / sxx
    }

    #[test]
    fn adaptive_global_error_is_proportional_to_the_tolerance() {
        // Step control on the order-4 estimate with order-5 propagation: h ~ tol^(1/5), so
        // the global error ~ h^5 ~ tol.
        let points: Vec<(f64, f64)> = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
            .into_iter()
            .map(|tol| {
                let (y, _) = integrate(
                    &Harmonic,
                    0.0,
                    Vector2::new(1.0, 0.0),
                    10.0,
                    limits(1e-3),
                    &tolerances(tol),
                    |_| Ok(()),
                )
                .unwrap();
                (
                    tol,
                    (y - Vector2::new(10.0f64.cos(), -(10.0f64.sin()))).norm(),
                )
            })
            .collect();
        let slope = log_log_slope(&points);
        eprintln!("global error against tolerance: {points:?}, slope {slope}");
        // Measured: slope 1.004; errors 3.0 to 3.2 times the tolerance at every tolerance.
        assert!((0.97..1.03).contains(&slope), "slope {slope}: {points:?}");
        for (tol, err) in points {
            assert!(
                (2.0 * tol..4.5 * tol).contains(&err),
                "tol {tol}: error {err}"
            );
        }
    }

    #[test]
    fn dense_output_is_fourth_order_between_step_ends() {
        // One fixed step of size h from the exact state: an order-4 continuous extension has
        // a local error ~ h^5 inside the step, against h^6 for the order-5 step end.
        let interior = [0.3, 0.5, 0.7];
        let errors = |h: f64| {
            let lim = StepLimits {
                max: h,
                ..limits(h)
            };
            let mut inside: f64 = 0.0;
            let (end, _) = integrate(
                &Harmonic,
                0.0,
                Vector2::new(1.0, 0.0),
                h,
                lim,
                &tolerances(1.0),
                |step| {
                    for s in interior {
                        let t = step.t0 + (step.t1 - step.t0) * s;
                        let y = step.interpolate(t);
                        inside = inside.max((y - Vector2::new(t.cos(), -t.sin())).norm());
                    }
                    Ok(())
                },
            )
            .unwrap();
            (inside, (end - Vector2::new(h.cos(), -h.sin())).norm())
        };
        let steps = [0.4, 0.2, 0.1, 0.05];
        let measured: Vec<(f64, f64, f64)> = steps
            .iter()
            .map(|&h| {
                let (inside, end) = errors(h);
                (h, inside, end)
            })
            .collect();
        let inside: Vec<(f64, f64)> = measured.iter().map(|&(h, e, _)| (h, e)).collect();
        let end: Vec<(f64, f64)> = measured.iter().map(|&(h, _, e)| (h, e)).collect();
        let (slope_inside, slope_end) = (log_log_slope(&inside), log_log_slope(&end));
        eprintln!(
            "dense output: {measured:?}; slopes {slope_inside} inside, {slope_end} at the end"
        );
        // Measured: slopes 5.05 inside the step and 6.02 at its end, for h 0.4 to 0.05.
        assert!((4.8..5.3).contains(&slope_inside), "{measured:?}");
        assert!((5.8..6.3).contains(&slope_end), "{measured:?}");
    }

    #[test]
    fn step_collapse_at_a_blow_up_is_reported_with_its_time() {
        /// `y' = y^2` blows up at `t = 1` from `y = 1`.
        struct BlowUp;
        impl OdeSystem<2> for BlowUp {
            fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                Vector2::new(y[0] * y[0], 0.0)
            }
        }
        let failure = failure(&BlowUp, Vector2::new(1.0, 0.0), 2.0, limits(1e-3), 1e-8);
        assert!((0.99..1.01).contains(&failure.time_s()), "{failure:?}");
        assert!(
            matches!(failure, StopCause::StepCollapsed { .. }),
            "{failure:?}"
        );
    }

    #[test]
    fn stiff_problem_with_a_floor_above_its_stable_step_collapses() {
        /// `y' = -1e6 (y - 1)`: explicit steps above about 3.3e-6 s are unstable.
        struct Stiff;
        impl OdeSystem<2> for Stiff {
            fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                Vector2::new(-1e6 * (y[0] - 1.0), 0.0)
            }
        }
        let lim = StepLimits {
            min: 1e-4,
            ..limits(1e-3)
        };
        let failure = failure(&Stiff, Vector2::new(0.0, 0.0), 1.0, lim, 1e-8);
        assert!(
            matches!(failure, StopCause::StepCollapsed { t, .. } if t == 0.0),
            "{failure:?}"
        );
    }

    #[test]
    fn step_budget_is_enforced() {
        let lim = StepLimits {
            max_steps: 10,
            ..limits(1e-3)
        };
        let failure = failure(&Harmonic, Vector2::new(1.0, 0.0), 100.0, lim, 1e-12);
        assert!(
            matches!(failure, StopCause::StepBudget { max_steps: 10, .. }),
            "{failure:?}"
        );
    }
}
