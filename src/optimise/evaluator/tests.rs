use super::*;
use serde_json::json;

type Record = serde_json::Value;
use std::sync::atomic::{AtomicUsize, Ordering};

fn sphere(x: &[f64]) -> Evaluation<Record> {
    Evaluation::success(x.iter().map(|v| v * v).sum(), json!({ "n": x.len() }))
}

#[test]
fn no_point_is_evaluated_twice() -> Result<()> {
    let calls = AtomicUsize::new(0);
    let evaluator = Evaluator::new(|x: &[f64]| {
        calls.fetch_add(1, Ordering::SeqCst);
        sphere(x)
    });
    let a = vec![1.0, 2.0];
    let b = vec![0.5, -1.0];
    let c = vec![-0.0, 0.0];
    let first = evaluator.evaluate_batch(&[a.clone(), b.clone(), a.clone(), c.clone()])?;
    let second = evaluator.evaluate_batch(&[b.clone(), a.clone(), vec![0.0, 0.0]])?;
    assert_eq!(first.len(), 4);
    assert_eq!(second.len(), 3);
    assert_eq!(first[0], first[2]);
    assert_eq!(first[1], second[0]);
    assert_eq!(first[0].objective, 5.0);
    // -0.0 and 0.0 differ in bits, so they are two points.
    assert_eq!(calls.load(Ordering::SeqCst), 4);
    assert_eq!(evaluator.evaluations(), 4);
    assert_eq!(evaluator.requested(), 4);
    assert_eq!(evaluator.history(), [5.0, 1.25, 0.0, 0.0]);
    assert_eq!(evaluator.best().map(|(x, _)| x), Some(c));
    Ok(())
}

#[test]
fn non_finite_objective_is_replaced_by_the_penalty() -> Result<()> {
    let evaluator = Evaluator::new(|x: &[f64]| {
        if x[0] < 0.0 {
            Evaluation::failure(f64::NAN, "solver diverged", json!(null))
        } else if x[0] > 1.0 {
            Evaluation::success(f64::INFINITY, json!(null))
        } else {
            sphere(x)
        }
    })
    .with_penalty(1e6)?;
    let results = evaluator.evaluate_batch(&[vec![-1.0], vec![2.0], vec![0.5]])?;
    assert_eq!(results[0].objective, 1e6);
    assert_eq!(results[1].objective, 1e6);
    let first = results[0].failed.as_deref().unwrap_or_default();
    assert!(
        first.starts_with("solver diverged; objective was NaN"),
        "{first}"
    );
    let second = results[1].failed.as_deref().unwrap_or_default();
    assert!(second.contains("objective was inf"), "{second}");
    assert_eq!(results[2].failed, None);
    assert_eq!(evaluator.best().map(|(x, _)| x), Some(vec![0.5]));
    Ok(())
}

#[test]
fn record_is_kept_as_the_log_will_give_it_back() -> Result<()> {
    // serde_json's default parser reads this number back one ulp off.
    let tricky = 2.1406715801922348e-13;
    let reread: serde_json::Value = serde_json::from_str(&json!(tricky).to_string()).unwrap();
    let evaluator =
        Evaluator::new(move |_: &[f64]| Evaluation::success(1.0, json!({ "v": tricky })));
    let record: &Record = &evaluator.evaluate_batch(&[vec![0.0]])?[0].record;
    let bits = |v: &serde_json::Value| v.as_f64().map(f64::to_bits);
    assert_eq!(bits(&record["v"]), bits(&reread));
    Ok(())
}

#[test]
fn a_logged_objective_the_function_cannot_give_is_refused_with_its_line() -> Result<()> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.jsonl");
    Evaluator::new(sphere)
        .with_least_objective(0.0)
        .with_log(&path, "p")?
        .evaluate_batch(&[vec![1.0], vec![2.0]])?;
    let text = std::fs::read_to_string(&path).unwrap();
    let minus_one = format!("{:016x}", (-1.0f64).to_bits());
    let edit = |objective: &str, bits: &str| {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let line: &mut serde_json::Value = &mut serde_json::from_str(&lines[2]).unwrap();
        line["objective"] = serde_json::from_str(objective).unwrap();
        line["objective_bits"] = json!(bits);
        lines[2] = line.to_string();
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    };
    // Both numbers edited alike: below the least objective of the function.
    edit("-1.0", &minus_one);
    let err = Evaluator::new(sphere)
        .with_least_objective(0.0)
        .with_log(&path, "p")
        .unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("log.jsonl:3"), "{err}");
    assert!(err.to_string().contains("cannot have been logged"), "{err}");
    // Only the readable number edited: it no longer matches its bits.
    edit("-1.0", &format!("{:016x}", 4.0f64.to_bits()));
    let err = Evaluator::new(sphere).with_log(&path, "p").unwrap_err();
    assert!(
        err.to_string().contains("differ from their bit patterns"),
        "{err}"
    );
    Ok(())
}

#[test]
fn infinite_penalty_is_refused() {
    let err = Evaluator::new(sphere)
        .with_penalty(f64::INFINITY)
        .unwrap_err();
    assert!(matches!(err, Error::Invalid { .. }), "{err:?}");
}

#[test]
fn limit_admits_points_in_order_of_first_appearance() -> Result<()> {
    let evaluator = Evaluator::new(sphere);
    evaluator.evaluate_batch(&[vec![3.0]])?;
    let points = [vec![3.0], vec![2.0], vec![1.0], vec![2.0], vec![0.0]];
    let results = evaluator.evaluate_within(&points, 2)?;
    let objectives: Vec<Option<f64>> = results
        .iter()
        .map(|r| r.as_ref().map(|e| e.objective))
        .collect();
    assert_eq!(objectives, [Some(9.0), Some(4.0), None, Some(4.0), None]);
    assert_eq!(evaluator.requested(), 2);
    assert_eq!(evaluator.fresh_evaluations(), 2);
    Ok(())
}

#[test]
fn batch_results_do_not_depend_on_thread_count() {
    let points: Vec<Vec<f64>> = (0..40).map(|i| vec![f64::from(i % 13) - 6.0]).collect();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let evaluator = Evaluator::new(sphere);
            let results = evaluator.evaluate_batch(&points).unwrap();
            (results, evaluator.history(), evaluator.evaluations())
        })
    };
    let one = run(1);
    assert_eq!(one.2, 13);
    assert_eq!(one, run(2));
}

#[test]
fn a_resumed_log_holds_each_point_under_its_place_in_the_requests() -> Result<()> {
    let dir = tempfile::tempdir().unwrap();
    let points = [vec![1.0], vec![2.0], vec![3.0], vec![4.0]];
    let logged = |path: &Path| -> Vec<(u64, f64)> {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines: Vec<(u64, f64)> = text
            .lines()
            .skip(1)
            .map(|line| {
                let line: serde_json::Value = serde_json::from_str(line).unwrap();
                (
                    line["seq"].as_u64().unwrap(),
                    line["x"][0].as_f64().unwrap(),
                )
            })
            .collect();
        lines.sort_by(|a, b| a.partial_cmp(b).unwrap());
        lines
    };
    let full = dir.path().join("full.jsonl");
    Evaluator::new(sphere)
        .with_log(&full, "p")?
        .evaluate_batch(&points)?;
    // A kill while the second point ran: its line never reached the log.
    let cut = dir.path().join("cut.jsonl");
    let text = std::fs::read_to_string(&full).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !l.contains("\"x\":[2.0]"))
        .collect();
    assert_eq!(kept.len(), 4);
    std::fs::write(&cut, kept.join("\n") + "\n").unwrap();
    Evaluator::new(sphere)
        .with_log(&cut, "p")?
        .evaluate_batch(&points)?;
    assert_eq!(logged(&cut), logged(&full));
    assert_eq!(logged(&full), [(0, 1.0), (1, 2.0), (2, 3.0), (3, 4.0)]);
    Ok(())
}

#[test]
fn progress_is_reported_after_each_batch() -> Result<()> {
    let seen = std::sync::Arc::new(Mutex::new(Vec::new()));
    let sink = seen.clone();
    let evaluator = Evaluator::new(sphere).with_progress(move |p| lock(&sink).push(*p));
    evaluator.evaluate_batch(&[vec![2.0], vec![1.0]])?;
    evaluator.evaluate_batch(&[vec![1.0]])?;
    let seen = lock(&seen).clone();
    assert_eq!(seen.len(), 2);
    assert_eq!(
        (seen[1].requested, seen[1].fresh, seen[1].best),
        (2, 2, 1.0)
    );
    Ok(())
}

#[test]
fn a_stop_starts_no_evaluation_and_the_resumed_log_is_the_uninterrupted_one() -> Result<()> {
    let dir = tempfile::tempdir().unwrap();
    let points: Vec<Vec<f64>> = (1..=8).map(|i| vec![f64::from(i)]).collect();
    let full = dir.path().join("full.jsonl");
    Evaluator::new(sphere)
        .with_log(&full, "p")?
        .evaluate_batch(&points)?;
    // The caller asks to stop once two evaluations have started.
    let stopped = dir.path().join("stopped.jsonl");
    let started = AtomicUsize::new(0);
    let evaluator = Evaluator::new(|x: &[f64]| {
        started.fetch_add(1, Ordering::SeqCst);
        sphere(x)
    })
    .with_log(&stopped, "p")?
    .with_stop(|| started.load(Ordering::SeqCst) >= 2);
    let err = evaluator.evaluate_batch(&points).unwrap_err();
    assert!(matches!(err, Error::Stopped), "{err}");
    let ran = started.load(Ordering::SeqCst);
    assert!(ran < points.len(), "{ran} evaluations ran after the stop");
    drop(evaluator);
    let resumed = Evaluator::new(sphere).with_log(&stopped, "p")?;
    let results = resumed.evaluate_batch(&points)?;
    assert_eq!(resumed.fresh_evaluations(), points.len() - ran);
    let again = Evaluator::new(sphere).evaluate_batch(&points)?;
    let objectives = |r: &[Evaluation<serde_json::Value>]| -> Vec<u64> {
        r.iter().map(|e| e.objective.to_bits()).collect()
    };
    assert_eq!(objectives(&results), objectives(&again));
    let sorted = |path: &Path| {
        let mut lines: Vec<String> = std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect();
        lines.sort();
        lines
    };
    assert_eq!(sorted(&stopped), sorted(&full));
    Ok(())
}
