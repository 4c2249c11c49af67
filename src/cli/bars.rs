//! Progress on stderr for the command line: indicatif bars on a terminal, plain lines in a log.

use std::io::{IsTerminal, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use rotordrop::problem::label;
use rotordrop::progress::{Event, Observer};

/// Progress on stderr: stage names as lines, sweeps and optimisations as indicatif bars on a
/// terminal; when stderr is not a terminal (a log file, a batch job), the state of the run as
/// a plain line at least every [`PLAIN_EVERY`].
pub struct Bars {
    bar: Mutex<Option<ProgressBar>>,
    /// The latest plain line, printed by a thread of its own, when stderr is not a terminal.
    plain: Option<Arc<Mutex<Option<PlainLine>>>>,
    /// The stage under way, which the plain line falls back to between sweeps and searches.
    stage: Mutex<Option<String>>,
    started: Instant,
}

/// The longest stretch without a progress line when stderr is not a terminal.
const PLAIN_EVERY: Duration = Duration::from_secs(10);

impl Default for Bars {
    fn default() -> Self {
        let plain = (!std::io::stderr().is_terminal()).then(|| {
            let line: Arc<Mutex<Option<PlainLine>>> = Arc::default();
            let shared = Arc::clone(&line);
            let started = Instant::now();
            // Repeats the latest line while a run is under way, however long one case takes;
            // it ends with the process.
            std::thread::spawn(move || loop {
                std::thread::sleep(PLAIN_EVERY);
                if let Some(line) = shared.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
                    line.print(started);
                }
            });
            line
        });
        Bars {
            bar: Mutex::new(None),
            plain,
            stage: Mutex::new(None),
            started: Instant::now(),
        }
    }
}

impl Bars {
    /// The bar of the run under way, created with `template` on its first event.
    fn update(&self, total: usize, template: &str, draw: impl FnOnce(&ProgressBar)) {
        let mut bar = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        let bar = bar.get_or_insert_with(|| {
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(template) {
                bar.set_style(style);
            }
            bar
        });
        draw(bar);
    }

    /// Keeps `text` (or, without one, the stage under way) as the plain line, printing it at
    /// once when it begins a sweep or a search.
    fn plain(&self, text: Option<String>) {
        let Some(line) = &self.plain else {
            return;
        };
        let mut line = line.lock().unwrap_or_else(|e| e.into_inner());
        let begins = text.is_some() && !line.as_ref().is_some_and(|l| l.counting);
        *line = match text {
            Some(text) => Some(PlainLine {
                text,
                counting: true,
            }),
            None => self
                .stage
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .as_deref()
                .map(PlainLine::stage),
        };
        if let Some(l) = line.as_ref().filter(|_| begins) {
            l.print(self.started);
        }
    }
}

/// What the plain progress line says.
struct PlainLine {
    text: String,
    /// Whether it counts cases or evaluations, rather than naming the stage under way.
    counting: bool,
}

impl PlainLine {
    fn stage(name: &str) -> PlainLine {
        PlainLine {
            text: format!("{name}: under way"),
            counting: false,
        }
    }

    fn print(&self, started: Instant) {
        report_error(format_args!(
            "progress: {}, {} s",
            self.text,
            started.elapsed().as_secs()
        ));
    }
}

impl Observer for Bars {
    fn observe(&self, event: &Event<'_>) {
        match *event {
            Event::Stage(name) => {
                report_error(format_args!("report: {name}"));
                *self.stage.lock().unwrap_or_else(|e| e.into_inner()) = Some(name.to_string());
                if let Some(line) = &self.plain {
                    *line.lock().unwrap_or_else(|e| e.into_inner()) = Some(PlainLine::stage(name));
                }
            }
            Event::Cases { done, total } => {
                self.plain(Some(format!("{done}/{total} cases")));
                self.update(
                    total,
                    "{elapsed_precise} [{bar:40}] {pos}/{len} cases, {eta} left",
                    |bar| bar.set_position(done as u64),
                )
            }
            Event::Evaluations {
                requested,
                budget,
                best,
                round,
            } => {
                let round = if round > 0 {
                    format!("round {round} of scenario generation, ")
                } else {
                    String::new()
                };
                let best = label::format_number(best);
                self.plain(Some(format!(
                    "{round}{requested}/{budget} evaluations, best {best}"
                )));
                self.update(budget, "{bar:40} {pos}/{len} evaluations, {msg}", |bar| {
                    bar.set_position(requested as u64);
                    bar.set_message(format!("{round}best {best}"));
                })
            }
            Event::Finished => {
                self.plain(None);
                if let Some(bar) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
                    bar.finish();
                }
            }
        }
    }
}

/// Writes an error to stderr; a closed stderr leaves only the exit code to say it.
pub fn report_error(message: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stderr(), "{message}");
}
