//! `exercise` as a learner and a teacher run it: `list` on a fresh clone shows eight
//! exercises not started; `check --file` grades a submission (exit 0 only when it passes,
//! `--json` one object); a file that does not compile, one that panics and one that never
//! returns are each said so in one line.

use std::path::PathBuf;
use std::process::{Command, Output};

fn exercise(args: &[&str]) -> Output {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exercise_cli");
    Command::new(env!("CARGO_BIN_EXE_exercise"))
        .args(args)
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap()
}

/// A submission: `body` as the learner's file for exercise 6.
fn submission(name: &str, body: &str) -> String {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("submissions");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.rs"));
    let text =
        format!("use glam::Vec3;\npub fn reflect(d: Vec3, n: Vec3) -> Vec3 {{\n    {body}\n}}\n");
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_fresh_clone_lists_eight_exercises_not_started() {
    let o = exercise(&["list"]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    let rows: Vec<&str> = stdout.lines().filter(|l| l.starts_with("ex0")).collect();
    assert_eq!(rows.len(), 8, "{stdout}");
    assert!(rows.iter().all(|r| r.ends_with("not started")), "{stdout}");
    let o = exercise(&["check", "ex06"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).0.contains("not started"), "{:?}", text(&o));
}

#[test]
fn a_submission_is_graded_and_each_failure_is_said_in_one_line() {
    let good = submission("good", "d - 2.0 * d.dot(n) * n");
    let o = exercise(&["check", "ex06", "--file", &good, "--json"]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stdout}\n{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    assert_eq!(json["exercise"], "ex06_reflect");
    assert_eq!(json["chapter"], 6);
    assert_eq!(json["passed"], true);
    assert_eq!(
        json["file"],
        good.as_str(),
        "the report names the file it graded"
    );
    assert!(json["checks"].as_array().unwrap().len() >= 3);
    assert!(json["picture"]["ssim"].as_f64().unwrap() > 0.9999);
    assert!(PathBuf::from(json["picture"]["image"].as_str().unwrap()).exists());

    let wrong = submission("wrong", "d - d.dot(n) * n");
    let o = exercise(&["check", "ex06", "--file", &wrong]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).0.contains("twice"), "{:?}", text(&o));

    let broken = submission("broken", "d - 2.0 * d.dot(n) * n +");
    let o = exercise(&["check", "ex06", "--file", &broken]);
    let (stdout, stderr) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr.contains("error") && stderr.contains("broken.rs"),
        "cargo's messages: {stderr}"
    );
    assert!(stdout.contains("does not compile"), "{stdout}");

    let panics = submission(
        "panics",
        "let v: Vec<f32> = Vec::new();\n    Vec3::splat(v[3])",
    );
    let o = exercise(&["check", "ex06", "--file", &panics]);
    let (stdout, _) = text(&o);
    assert!(stdout.contains("panicked: index out of bounds"), "{stdout}");
    assert!(!stdout.contains("stack backtrace"), "{stdout}");

    let hangs = submission("hangs", "loop { std::hint::black_box(d + n); }");
    let o = exercise(&["check", "ex06", "--file", &hangs, "--time-limit", "2"]);
    let (stdout, _) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout.contains("stopped after 2 s"), "{stdout}");

    let o = exercise(&["check", "ex07"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(text(&o).1.lines().count(), 1, "{:?}", text(&o));
}
