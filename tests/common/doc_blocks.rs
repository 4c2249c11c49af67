//! Generated blocks of `docs/validation.md`: text with numbers that a program computed, the
//! splice that writes them into the document, and the check that the committed document still
//! says what the program now computes.
//!
//! A block sits between `<!-- generated: NAME -->` and `<!-- end: NAME -->`. Each number in a
//! block carries its tolerance: counts and grid values exact, measured values within a
//! relative tolerance stated in the block. Text around the numbers (classes, names) must match
//! exactly. Blocks between `<!-- measured: NAME -->` and `<!-- end: NAME -->` hold speed
//! figures of a noisy machine: written by the timing mode, never checked.

use std::cell::RefCell;

/// How closely a committed number must agree with the freshly computed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tol {
    /// The same value (counts, grid values, inputs).
    Exact,
    /// Within this fraction of the fresh value, beyond the committed number's rounding.
    Rel(f64),
    /// Within this distance of the fresh value, beyond the committed number's rounding (for
    /// figures near zero, such as margins).
    Abs(f64),
}

/// A number of a block: its exact value and the tolerance it is checked to.
#[derive(Debug, Clone, Copy)]
struct Number {
    value: f64,
    tol: Tol,
}

/// Marks a number's slot in a block's template; no document text contains it.
const SLOT: char = '\u{1f}';
/// Separates a slot's number index from the number as shown.
const SHOWN: char = '\u{1e}';

/// One generated part of the document.
#[derive(Debug)]
pub struct Block {
    /// The name in the markers.
    pub name: &'static str,
    /// Whether the block is checked (`generated`) or a measured figure (`measured`).
    pub checked: bool,
    template: RefCell<String>,
    numbers: RefCell<Vec<Number>>,
}

impl Block {
    /// An empty checked block.
    pub fn generated(name: &'static str) -> Self {
        Block {
            name,
            checked: true,
            template: RefCell::new(String::new()),
            numbers: RefCell::new(Vec::new()),
        }
    }

    /// An empty block of measured figures, never checked.
    pub fn measured(name: &'static str) -> Self {
        Block {
            checked: false,
            ..Block::generated(name)
        }
    }

    /// Appends `text` and a line break.
    pub fn line(&self, text: impl AsRef<str>) {
        let mut t = self.template.borrow_mut();
        t.push_str(text.as_ref());
        t.push('\n');
    }

    /// A number shown as `shown`, to be placed in a line.
    fn slot(&self, value: f64, shown: String, tol: Tol) -> String {
        let mut numbers = self.numbers.borrow_mut();
        numbers.push(Number { value, tol });
        format!("{SLOT}{}{SHOWN}{shown}{SLOT}", numbers.len() - 1)
    }

    /// The template's pieces: text, then (number, as shown) and text in turn.
    fn pieces(template: &str) -> impl Iterator<Item = (&str, Option<(usize, &str)>)> {
        let mut parts = template.split(SLOT);
        std::iter::from_fn(move || {
            let text = parts.next()?;
            let slot = parts.next().map(|s| {
                let (index, shown) = s.split_once(SHOWN).expect("a slot holds its index");
                (index.parse().expect("a slot index"), shown)
            });
            Some((text, slot))
        })
    }

    /// A count, shown as an integer and checked exactly.
    pub fn count(&self, n: impl Into<u64>) -> String {
        let n = n.into();
        self.slot(n as f64, n.to_string(), Tol::Exact)
    }

    /// A value with `decimals` fixed decimals.
    pub fn fixed(&self, value: f64, decimals: usize, tol: Tol) -> String {
        self.slot(value, format!("{value:.decimals$}"), tol)
    }

    /// A value in scientific notation with `decimals` mantissa decimals (`4.64e5`).
    pub fn sci(&self, value: f64, decimals: usize, tol: Tol) -> String {
        self.slot(value, format!("{value:.decimals$e}"), tol)
    }

    /// The block as it appears in the document.
    pub fn render(&self) -> String {
        let template = self.template.borrow();
        let mut out = String::new();
        for (text, slot) in Block::pieces(&template) {
            out.push_str(text);
            if let Some((_, shown)) = slot {
                out.push_str(shown);
            }
        }
        out
    }

    /// Compares the committed text of the block with this fresh one: text equal, each
    /// number within its tolerance. Returns every disagreement.
    pub fn check(&self, committed: &str) -> Vec<String> {
        let template = self.template.borrow();
        let numbers = self.numbers.borrow();
        let mut errors = Vec::new();
        let mut rest = committed;
        for (text, slot) in Block::pieces(&template) {
            match rest.strip_prefix(text) {
                Some(r) => rest = r,
                None => {
                    errors.push(format!(
                        "block `{}`: expected text {:?}, found {:?}",
                        self.name,
                        text,
                        rest.chars().take(text.len().max(20)).collect::<String>()
                    ));
                    return errors;
                }
            }
            let Some((index, shown)) = slot else { break };
            let fresh = numbers[index];
            let (token, r) = split_number(rest);
            rest = r;
            match token.parse::<f64>() {
                Ok(written) if agrees(written, token, fresh) => {}
                _ => errors.push(format!(
                    "block `{}`: the document says {token:?} where the program gives {shown} \
                     (exact value {:e}, tolerance {:?})",
                    self.name, fresh.value, fresh.tol
                )),
            }
        }
        if !rest.is_empty() {
            errors.push(format!(
                "block `{}`: the document has more text than the program: {:?}",
                self.name,
                rest.chars().take(60).collect::<String>()
            ));
        }
        errors
    }
}

/// Splits a leading number (`-1.5e-7`, `417`, `0.08755`) off `text`.
fn split_number(text: &str) -> (&str, &str) {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && b[i] == b'-' {
        i += 1;
    }
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    i = digits(i);
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        i = digits(i + 1);
    }
    if i < b.len() && b[i] == b'e' {
        let sign = usize::from(i + 1 < b.len() && b[i + 1] == b'-');
        if i + 1 + sign < b.len() && b[i + 1 + sign].is_ascii_digit() {
            i = digits(i + 1 + sign);
        }
    }
    text.split_at(i)
}

/// Half a unit of the last digit written in `token`: how far rounding may have moved it.
fn half_unit(token: &str) -> f64 {
    let (mantissa, exponent) = match token.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (token, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    0.5 * 10f64.powi(exponent - decimals)
}

fn agrees(written: f64, token: &str, fresh: Number) -> bool {
    match fresh.tol {
        Tol::Exact => written == fresh.value || (written - fresh.value).abs() <= half_unit(token),
        Tol::Rel(r) => (written - fresh.value).abs() <= r * fresh.value.abs() + half_unit(token),
        Tol::Abs(a) => (written - fresh.value).abs() <= a + half_unit(token),
    }
}

/// The marker names of a block.
fn markers(block: &Block) -> (String, String) {
    let kind = if block.checked {
        "generated"
    } else {
        "measured"
    };
    (
        format!("<!-- {kind}: {} -->\n", block.name),
        format!("<!-- end: {} -->", block.name),
    )
}

/// The committed text of `block` in `doc`, if its markers are there.
pub fn committed<'d>(doc: &'d str, block: &Block) -> Option<&'d str> {
    let (start, end) = markers(block);
    let from = doc.find(&start)? + start.len();
    let to = from + doc[from..].find(&end)?;
    Some(&doc[from..to])
}

/// `doc` with the text of each block replaced by its fresh rendering.
pub fn splice(doc: &str, blocks: &[Block]) -> Result<String, String> {
    let mut out = doc.to_string();
    for block in blocks {
        let old = committed(&out, block)
            .ok_or_else(|| format!("no markers for block `{}`", block.name))?;
        let from = old.as_ptr() as usize - out.as_ptr() as usize;
        let to = from + old.len();
        out.replace_range(from..to, &block.render());
    }
    Ok(out)
}

/// Every disagreement between the committed document and the fresh checked blocks, and every
/// number outside the blocks that is not a reference to a figure, equation, table or section.
pub fn check(doc: &str, blocks: &[Block]) -> Vec<String> {
    let mut errors = Vec::new();
    let mut prose = doc.to_string();
    for block in blocks {
        match committed(doc, block) {
            None => errors.push(format!("no markers for block `{}`", block.name)),
            Some(text) => {
                if block.checked {
                    errors.extend(block.check(text));
                }
                prose = prose.replace(text, "\n");
            }
        }
    }
    errors.extend(stray_numbers(&prose));
    errors
}

/// Words after which numbers name a figure, equation, table or section rather than state a
/// value.
const REFERENCES: [&str; 5] = ["Fig. ", "Figs. ", "eq. ", "eqs. ", "Table "];

/// `line` without code spans and references: what is left must hold no digit.
fn without_references(line: &str) -> String {
    let mut out = String::new();
    for (k, piece) in line.split('`').enumerate() {
        if k % 2 == 1 {
            continue;
        }
        let mut rest = piece;
        while let Some((at, r)) = REFERENCES
            .iter()
            .filter_map(|r| rest.find(r).map(|at| (at, r)))
            .min()
        {
            out.push_str(&rest[..at]);
            rest = &rest[at + r.len()..];
            loop {
                let skip = rest
                    .find(|c: char| !(c.is_ascii_digit() || "()-ab".contains(c)))
                    .unwrap_or(rest.len());
                rest = &rest[skip..];
                match rest.strip_prefix(" and ") {
                    Some(r) if r.starts_with(|c: char| c.is_ascii_digit()) => rest = r,
                    _ => break,
                }
            }
        }
        out.push_str(rest);
    }
    out
}

/// Lines of hand-written prose that state a number the program does not produce.
fn stray_numbers(prose: &str) -> Vec<String> {
    prose
        .lines()
        .filter(|line| !line.starts_with("<!--"))
        .filter(|line| without_references(line).contains(|c: char| c.is_ascii_digit()))
        .map(|line| format!("a number outside the generated blocks: {line:?}"))
        .collect()
}
