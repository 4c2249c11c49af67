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
    chromium_run(page, (1280, 2000), extra).0
}

/// Runs Chromium as [`chromium`] does in a window of `(width, height)` pixels and returns its
/// stderr and its stdout (the page's DOM as the browser left it, with `--dump-dom`).
pub fn chromium_run(
    page: &Path,
    (width, height): (u32, u32),
    extra: &[String],
) -> (String, String) {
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
            &format!("--window-size={width},{height}"),
            &format!("--user-data-dir={}", profile.path().display()),
        ])
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {CHROMIUM}: {e}"));
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || std::io::read_to_string(stderr).unwrap_or_default());
    let stdout = child.stdout.take().unwrap();
    let dom = std::thread::spawn(move || std::io::read_to_string(stdout).unwrap_or_default());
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
    let dom = dom.join().unwrap();
    assert!(status.success(), "chromium failed ({status}):\n{log}");
    (log, dom)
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

/// A script that measures a report page as the browser laid it out and writes what it found
/// into the page, for `--dump-dom` to carry out: one `<li>` per finding in
/// `<ol id="layout-findings">`, each `wide …` (a table or figure wider than the window),
/// `text …` (SVG text outside its figure's viewBox) or `trace …` (the height, in the figure's
/// units, of the first force panel's recommended trace, and the panel's height).
pub const LAYOUT_PROBE: &str = r#"<script>
(() => {
  const found = [];
  const width = document.documentElement.clientWidth;
  const name = (e) => (e.closest('figure') || {}).id || (e.querySelector('caption') || {}).textContent || e.tagName;
  document.querySelectorAll('table, figure, svg').forEach((e) => {
    const r = e.getBoundingClientRect();
    if (r.left < -0.5 || r.right > width + 0.5) found.push(`wide ${name(e)}: ${Math.round(r.left)}..${Math.round(r.right)} px in ${width}`);
  });
  document.querySelectorAll('svg').forEach((svg) => {
    const vb = svg.viewBox.baseVal;
    const w = vb && vb.width ? vb.width : svg.width.baseVal.value;
    const h = vb && vb.height ? vb.height : svg.height.baseVal.value;
    const inverse = svg.getScreenCTM().inverse();
    svg.querySelectorAll('text').forEach((t) => {
      const b = t.getBBox();
      if (b.width === 0) return;
      // The box's corners in the figure's units, through any rotation of the text.
      const m = inverse.multiply(t.getScreenCTM());
      const xs = [], ys = [];
      [[b.x, b.y], [b.x + b.width, b.y], [b.x, b.y + b.height], [b.x + b.width, b.y + b.height]].forEach(([x, y]) => {
        const p = new DOMPoint(x, y).matrixTransform(m);
        xs.push(p.x);
        ys.push(p.y);
      });
      const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
      if (x0 < -0.5 || y0 < -0.5 || x1 > w + 0.5 || y1 > h + 0.5)
        found.push(`text ${name(svg)}: "${t.textContent.trim()}" spans ${Math.round(x0)}..${Math.round(x1)} x ${Math.round(y0)}..${Math.round(y1)} in ${w}x${h}`);
    });
  });
  const time = document.getElementById('fig-time-1');
  if (time) {
    const key = [...time.querySelectorAll('text')].find((t) => t.textContent.trim() === 'recommended');
    const swatch = key && key.previousElementSibling;
    const colour = swatch && swatch.getAttribute('stroke');
    const panel = PANEL_H, top = TITLE_H;
    let tallest = 0;
    time.querySelectorAll('polyline, path').forEach((l) => {
      if (!colour || l === swatch || l.getAttribute('stroke') !== colour) return;
      const b = l.getBBox();
      if (b.y >= top && b.y + b.height <= top + panel) tallest = Math.max(tallest, b.height);
    });
    found.push(`trace ${colour} ${tallest} ${panel}`);
  }
  const list = document.createElement('ol');
  list.id = 'layout-findings';
  found.forEach((f) => { const li = document.createElement('li'); li.textContent = f; list.appendChild(li); });
  document.body.appendChild(list);
})();
</script>"#;

/// The findings [`LAYOUT_PROBE`] wrote into a dumped DOM, one string each.
pub fn layout_findings(dom: &str) -> Vec<String> {
    let list = dom
        .split("<ol id=\"layout-findings\">")
        .nth(1)
        .and_then(|rest| rest.split("</ol>").next())
        .unwrap_or_else(|| panic!("the layout probe did not run: no findings list in the DOM"));
    list.split("<li>")
        .skip(1)
        .map(|li| {
            li.trim_end_matches("</li>")
                .replace("&amp;", "&")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
        })
        .collect()
}
