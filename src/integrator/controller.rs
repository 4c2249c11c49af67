//! PI step-size control (Gustafsson; the constants of Hairer's DOPRI5).

/// Safety factor on the predicted step.
const SAFETY: f64 = 0.9;
/// Integral gain: `1/5 - 0.75 beta` for the order-5 pair.
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// Proportional gain on the previous error (stabilises the step sequence in stiff-ish
/// contact phases, where a pure I controller oscillates between accept and reject).
const BETA: f64 = 0.04;
/// Largest shrink and growth per step.
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// The controller's memory between steps.
#[derive(Debug, Clone, Copy)]
pub struct PiController {
    previous_error: f64,
    rejected_last: bool,
}

impl Default for PiController {
    fn default() -> Self {
        PiController {
            previous_error: 1e-4,
            rejected_last: false,
        }
    }
}

impl PiController {
    /// Given the scaled error norm of a step of size `h`, says whether to accept it and
    /// proposes the next step size.
    pub fn propose(&mut self, error: f64, h: f64) -> (bool, f64) {
        if !error.is_finite() {
            self.rejected_last = true;
            return (false, h * MIN_FACTOR);
        }
        if error <= 1.0 {
            let raw = SAFETY * error.max(1e-10).powf(-ALPHA) * self.previous_error.powf(BETA);
            let mut factor = raw.clamp(MIN_FACTOR, MAX_FACTOR);
            if self.rejected_last {
                factor = factor.min(1.0);
            }
            self.previous_error = error.max(1e-4);
            self.rejected_last = false;
            (true, h * factor)
        } else {
            let factor = (SAFETY * error.powf(-0.2)).clamp(MIN_FACTOR, 1.0);
            self.rejected_last = true;
            (false, h * factor)
        }
    }
}
