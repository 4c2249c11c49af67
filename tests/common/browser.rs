//! Headless Chromium for the report tests: render a page, collect what its console said,
//! read the screenshot's pixels.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Debian's Chromium, which `.ci/run` installs when missing.
pub const CHROMIUM: &str = "/usr/bin/chromium";

/// Runs headless Chromium on `page` with a fresh profile and returns its stderr. `extra` adds
/// the output flag (`--screenshot=…` or `--dump-dom`).
pub fn chromium(page: &Path, extra: &[String]) -> String {
    let profile = tempfile::tempdir().unwrap();
    let mut child = Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1280,2000",
            &format!("--user-data-dir={}", profile.path().display()),
        ])
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {CHROMIUM}: {e}"));
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || std::io::read_to_string(stderr).unwrap_or_default());
    // A guard against a browser that never exits, not a timing assertion: it only turns a hang
    // into a failure that says what happened.
    let deadline = Instant::now() + Duration::from_secs(180);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("chromium did not exit within 180 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let log = reader.join().unwrap();
    assert!(status.success(), "chromium failed ({status}):\n{log}");
    log
}

/// Lines in which Chromium reports what the page's console received. Chromium logs a page's
/// console messages and uncaught exceptions as `…:INFO:CONSOLE(line)] "message", source: url`
/// (or `CONSOLE:line]` in newer builds); everything else on stderr is the browser's own chatter
/// (D-Bus, GPU, fonts) and says nothing about the page.
pub fn console_lines(log: &str) -> Vec<&str> {
    log.lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .collect()
}

/// Pixels of a PNG as RGB triples.
pub fn pixels(png_file: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(png_file).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let step = info.color_type.samples();
    assert!(
        step >= 3,
        "unexpected PNG colour type {:?}",
        info.color_type
    );
    let px = buf[..info.buffer_size()]
        .chunks(step)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, px)
}

/// Asserts that a screenshot shows a drawn page: less than 95 % white and more than
/// `min_coloured` saturated pixels (a blank or unstyled page is nearly all one colour; figures
/// bring colour maps and coloured lines).
pub fn assert_drawn(png_file: &Path, min_coloured: usize) {
    let (_, _, px) = pixels(png_file);
    let white = px.iter().filter(|p| p.iter().all(|c| *c > 245)).count();
    let coloured = px
        .iter()
        .filter(|p| p.iter().max().unwrap() - p.iter().min().unwrap() > 60)
        .count();
    assert!(
        white < px.len() * 95 / 100,
        "page is {}% white",
        white * 100 / px.len()
    );
    assert!(
        coloured > min_coloured,
        "only {coloured} coloured pixels: the figures were not drawn"
    );
}
