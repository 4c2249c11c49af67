//! The commands, defined once for both front-ends: one request type per command, run by the
//! library, and a serialisable response. The command line (`main.rs`) maps its options onto a
//! request and prints the response; the Python binding (`python.rs`) maps its keyword
//! arguments onto the same request and converts the response, so that the two cannot drift
//! apart.
//!
//! `problem` holds what every command on a problem file takes (the problem with its
//! overrides, the shorthand options, the results directory); `spelling` how each front-end
//! names a request's parameters in messages; then one file per command.

mod modes;
mod optimize;
mod problem;
mod report;
mod shard;
mod shorthand;
mod simulate;
mod spelling;
mod sweep;
mod uncertainty;

pub use modes::{ModesRequest, ModesResponse};
pub use optimize::{OptimizeRequest, OptimizeResponse};
pub use problem::{load, refuse_results, use_threads, ProblemRequest, MAX_THREADS, RESULTS_DIR};
pub use report::{ReportRequest, ReportResponse};
pub use shard::ShardRequest;
pub use shorthand::{Shorthands, SHORTHANDS};
pub use simulate::{SimulateRequest, SimulateResponse};
pub use spelling::{Front, PARAMETERS};
pub use sweep::{MergeRequest, MergeResponse, SweepRequest, SweepResponse, SweepTable};
pub use uncertainty::{UncertaintyRequest, UncertaintyResponse};

/// A response as the command line prints it without `--json`: the plain-text summary.
pub trait Plain {
    /// The text, ending in a newline.
    fn plain(&self) -> String;

    /// Whether `--json` prints the response as JSON; a response that has no result yet (a
    /// shard of a study) prints its plain text either way.
    fn has_json(&self) -> bool {
        true
    }
}

/// `response` as the command line prints it: pretty JSON with `json` (SI units), else its
/// plain text.
pub fn printed<R: Plain + serde::Serialize>(response: &R, json: bool) -> String {
    if json && response.has_json() {
        let text = serde_json::to_string_pretty(response).expect("a response serialises");
        format!("{text}\n")
    } else {
        response.plain()
    }
}
