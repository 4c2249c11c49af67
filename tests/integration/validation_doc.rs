//! `docs/validation.md` says what the program computes: every generated block of the committed
//! document agrees with a fresh run of the code that wrote it (`examples/validation.rs`),
//! number by number within the tolerance each block states, and the hand-written prose
//! between the blocks states no figures of its own.

use crate::common;

use std::path::Path;

use common::validation_figures::doc_blocks::{check, splice, Block, Tol};
use common::validation_figures::{all_blocks, measured_blocks, root, Rotordrop};

const REGENERATE: &str = "cargo run --release --example validation -- --write docs/validation.md";

#[test]
fn committed_validation_figures_agree_with_a_fresh_run() {
    let bin = Rotordrop::new(Path::new(env!("CARGO_BIN_EXE_rotordrop")));
    let mut blocks = all_blocks(&bin);
    blocks.extend(measured_blocks());
    let path = root().join("docs/validation.md");
    let doc = std::fs::read_to_string(&path).expect("docs/validation.md");
    let errors = check(&doc, &blocks);
    assert!(
        errors.is_empty(),
        "docs/validation.md disagrees with the program; if the change is intended, run \
         `{REGENERATE}`:\n{}",
        errors.join("\n")
    );
}

/// A block of one count, one value known to 1 % and a class word.
fn sample_block() -> Block {
    let b = Block::generated("sample");
    let line = format!(
        "{} impacts, peak {} N, `rocking`",
        b.count(15u32),
        b.fixed(417.44, 0, Tol::Rel(0.01))
    );
    b.line(line);
    b
}

fn sample_doc(body: &str) -> String {
    format!("# Title\n\n<!-- generated: sample -->\n{body}<!-- end: sample -->\n")
}

#[test]
fn the_check_passes_the_fresh_text_and_rounding_within_the_tolerance() {
    let b = sample_block();
    assert_eq!(b.render(), "15 impacts, peak 417 N, `rocking`\n");
    assert!(check(&sample_doc(&b.render()), &[sample_block()]).is_empty());
    // 421 N is 0.86 % above 417.44 N: inside 1 % (plus half a unit of rounding).
    let near = sample_doc("15 impacts, peak 421 N, `rocking`\n");
    assert!(check(&near, &[sample_block()]).is_empty());
}

#[test]
fn the_check_catches_a_drifted_value_a_changed_count_and_a_changed_class() {
    for body in [
        "15 impacts, peak 423 N, `rocking`\n",
        "14 impacts, peak 417 N, `rocking`\n",
        "15 impacts, peak 417 N, `bouncing`\n",
        "15 impacts, peak 417 N, `rocking`\nmore\n",
    ] {
        let errors = check(&sample_doc(body), &[sample_block()]);
        assert_eq!(errors.len(), 1, "{body:?}: {errors:?}");
    }
    let missing = check("# Title\n", &[sample_block()]);
    assert!(missing[0].contains("no markers"), "{missing:?}");
}

#[test]
fn the_check_rejects_figures_in_the_prose_but_not_references() {
    let b = sample_block();
    let allowed = format!(
        "{}See Fig. 5(a), eqs. 14-16, Figs. 3 and 4, docs/model.md, Metrics and whirl classes and `rtol = 1e-6`.\n",
        sample_doc(&b.render())
    );
    assert!(check(&allowed, &[sample_block()]).is_empty());
    let stray = format!("{}The peak is 417 N.\n", sample_doc(&b.render()));
    assert_eq!(check(&stray, &[sample_block()]).len(), 1);
}

#[test]
fn an_absolute_tolerance_holds_a_margin_near_zero() {
    let fresh = || {
        let b = Block::generated("sample");
        let line = format!("margin {}", b.fixed(-0.003, 3, Tol::Abs(5e-3)));
        b.line(line);
        b
    };
    assert!(check(&sample_doc("margin 0.001\n"), &[fresh()]).is_empty());
    assert_eq!(check(&sample_doc("margin 0.003\n"), &[fresh()]).len(), 1);
}

#[test]
fn writing_replaces_only_the_block() {
    let doc = sample_doc("old text\n");
    let written = splice(&doc, &[sample_block()]).unwrap();
    assert_eq!(written, sample_doc("15 impacts, peak 417 N, `rocking`\n"));
    assert!(splice("# Title\n", &[sample_block()]).is_err());
}
