//! The flexible rotor's figures of `docs/validation.md` (the `flexible` block), measured by the
//! functions the assertions of `tests/integration/flexible.rs` use (`flexible_drop`).

use super::doc_blocks::{Block, Tol};
use super::flexible_drop::{self, RossComparison, RossRotor, CONVERGENCE_DROP_S, STIFF_DROP_S};
use super::{small, value_and_error_tolerances, ERROR_TOL, VALUE_TOL};

/// One row of ROSS's modes against rotordrop's: the rotor, its speeds, the modes compared
/// and the largest error.
fn ross_row(b: &Block, name: &str, rotor: &RossRotor, at: &[RossComparison]) -> String {
    let speeds: Vec<String> = at.iter().map(|c| b.fixed(c.speed, 0, Tol::Exact)).collect();
    let per_speed: Vec<String> = at
        .iter()
        .map(|c| {
            format!(
                "{} rad/s: {} modes from {} to {} Hz, {} with ROSS's whirl label",
                b.fixed(c.speed, 0, Tol::Exact),
                b.count(c.compared() as u64),
                b.fixed(c.ours[0].frequency_hz, 2, VALUE_TOL),
                b.fixed(c.ours[c.compared() - 1].frequency_hz, 2, VALUE_TOL),
                b.count(c.same_whirl() as u64),
            )
        })
        .collect();
    let worst = at.iter().map(|c| c.error).fold(0.0, f64::max);
    format!(
        "| modes against ROSS | {name} (`tests/data/ross/{}`, read from the rotor file ROSS \
         saved), ROSS 2.3.0's `run_modal` at {} rad/s: its lateral modes' `wn` and damped \
         frequency | `rotordrop::model::flexible::problem_modes`: {}; largest relative error \
         {} |",
        rotor.problem,
        speeds.join(", "),
        per_speed.join("; "),
        small(b, worst),
    )
}

/// The flexible rotor (docs/model.md, "Flexible rotor"): its modes against ROSS, its
/// stiff-shaft limit against the two-plane rotor, its energy account and the convergence of
/// its drop with the retained modes.
pub fn flexible_block() -> Block {
    let b = Block::generated("flexible");
    let ((unequal, isotropic), ((limits, energy), rows)) = rayon::join(
        || {
            rayon::join(
                || flexible_drop::ross_comparison(&flexible_drop::ROSS_UNEQUAL),
                || flexible_drop::ross_comparison(&flexible_drop::ROSS_ISOTROPIC),
            )
        },
        || {
            rayon::join(
                || {
                    rayon::join(
                        || flexible_drop::STIFF_SPEEDS_RPM.map(flexible_drop::stiff_shaft_limit),
                        flexible_drop::energy_account,
                    )
                },
                flexible_drop::cutoff_convergence,
            )
        },
    );
    let newtons = |f: f64| b.fixed(f, 2, VALUE_TOL);
    b.line("| check | known independently | measured |");
    b.line("| --- | --- | --- |");
    b.line(ross_row(
        &b,
        "ROSS's `rotor_example()` on its unequal bearings",
        &flexible_drop::ROSS_UNEQUAL,
        &unequal,
    ));
    b.line(ross_row(
        &b,
        "ROSS's `rotor_example()` on isotropic damped bearings",
        &flexible_drop::ROSS_ISOTROPIC,
        &isotropic,
    ));
    let speeds: Vec<String> = limits
        .iter()
        .map(|limit| {
            let planes: Vec<String> = limit
                .planes
                .iter()
                .map(|p| {
                    let peaks: Vec<String> = p
                        .peaks
                        .iter()
                        .map(|&(name, ours, theirs)| {
                            if ours == 0.0 && theirs == 0.0 {
                                format!("no {name} contact in either")
                            } else {
                                format!(
                                    "{name} {} N against {} N ({})",
                                    newtons(ours),
                                    newtons(theirs),
                                    small(&b, ours / theirs - 1.0),
                                )
                            }
                        })
                        .collect();
                    format!(
                        "{}: {}; classes `{}` and `{}`",
                        p.plane.to_uppercase(),
                        peaks.join(", "),
                        p.classes.0.as_str(),
                        p.classes.1.as_str(),
                    )
                })
                .collect();
            format!(
                "{} rpm ({} modes retained): {}",
                b.fixed(limit.rpm, 0, Tol::Exact),
                b.count(limit.retained_modes as u64),
                planes.join("; "),
            )
        })
        .collect();
    b.line(format!(
        "| stiff-shaft limit | `problems/two-plane.toml` (couple unbalance 0) against its rotor \
         as a disc with the same mass and inertias at its mass centre on a shaft {} times \
         stiffer than steel and {} times lighter, nodes at the catcher bearings, the AMBs and \
         the mass centre: no fixed-interface mode below the cutoff, so the reduced rotor is \
         the rigid body, each bearing's peaks within {} % and its whirl class the same | \
         `rotordrop::measure::simulate` of both, {} s, flexible against rigid: {} |",
        b.sci(flexible_drop::STIFF.stiffer, 0, Tol::Exact),
        b.sci(1.0 / flexible_drop::STIFF.lighter, 0, Tol::Exact),
        b.fixed(0.5, 1, Tol::Exact),
        b.fixed(STIFF_DROP_S, 2, Tol::Exact),
        speeds.join("; "),
    ));
    b.line(format!(
        "| energy account | the same rotor on a {} mm steel shaft ({} elements per length, \
         {} bending modes retained) dropped for {} s: the drop's mechanical energy plus the \
         unbalance's work = the end's energy plus friction, damping and drag | {} J dissipated \
         of {} J at the drop; `balance_error_j` {} J, {} of the dissipated |",
        b.fixed(flexible_drop::SLENDER.diameter_m * 1e3, 0, Tol::Exact),
        b.count(flexible_drop::SLENDER.elements as u64),
        b.count(energy.retained_modes as u64),
        b.fixed(energy.duration_s, 2, Tol::Exact),
        b.fixed(energy.dissipated_j(), 2, VALUE_TOL),
        b.sci(energy.energy.initial_j, 4, VALUE_TOL),
        b.sci(energy.energy.balance_error_j, 1, ERROR_TOL),
        b.sci(
            energy.energy.balance_error_j / energy.dissipated_j(),
            1,
            ERROR_TOL
        ),
    ));
    let finest = rows.last().expect("cutoffs");
    let default = rows
        .iter()
        .find(|r| r.cutoff_hz == rotordrop::problem::DEFAULT_DROP_CUTOFF_HZ)
        .expect("the default cutoff among the cutoffs");
    let percent_off = |row: &flexible_drop::CutoffRow| -> Vec<String> {
        row.peaks
            .iter()
            .zip(&finest.peaks)
            .map(|(p, f)| b.fixed(100.0 * (p / f - 1.0).abs(), 1, Tol::Abs(0.1)))
            .collect()
    };
    let (default_off, rigid_off) = (percent_off(default), percent_off(&rows[0]));
    b.line(format!(
        "| reduction convergence | `problems/flexible.toml`, its first {} s (both planes' first \
         impacts and rebounds), each bearing's peak against the fixed-interface modes \
         retained: converging on the finest reduction's | the table below: at the default {} Hz \
         ({} modes) within {} % (A) and {} % (B) of the {} Hz reduction ({} modes); the rigid \
         rotor ({} Hz) {} % and {} % off |",
        b.fixed(CONVERGENCE_DROP_S, 2, Tol::Exact),
        b.fixed(default.cutoff_hz, 0, Tol::Exact),
        b.count(default.retained_modes as u64),
        default_off[0],
        default_off[1],
        b.fixed(finest.cutoff_hz, 0, Tol::Exact),
        b.count(finest.retained_modes as u64),
        b.fixed(rows[0].cutoff_hz, 0, Tol::Exact),
        rigid_off[0],
        rigid_off[1],
    ));
    b.line("");
    b.line("| `drop_cutoff_hz` | modes retained | peak A (N) | peak B (N) |");
    b.line("| --- | --- | --- | --- |");
    for row in &rows {
        let default = if row.cutoff_hz == rotordrop::problem::DEFAULT_DROP_CUTOFF_HZ {
            " (default)"
        } else {
            ""
        };
        b.line(format!(
            "| {}{default} | {} | {} | {} |",
            b.fixed(row.cutoff_hz, 0, Tol::Exact),
            b.count(row.retained_modes as u64),
            newtons(row.peaks[0]),
            newtons(row.peaks[1]),
        ));
    }
    value_and_error_tolerances(&b);
    b
}
