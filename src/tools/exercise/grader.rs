//! What `exercise` runs: the learner's file built into the grader (`book/exercises/grader`, a
//! crate of this workspace, so the library built by the tour is reused), run with a time
//! limit, its report read back. The learner's code runs in that process, never in this one,
//! and only reads the library and the goldens.

use super::{grade, Answer, Exercise, Report, Status, EXERCISES};
use crate::error::{Error, Result};
use crate::io::files::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The repository: where the exercises, the grader crate and the goldens are.
pub fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The learner's file for `exercise`: `book/exercises/<id>.rs`.
pub fn exercise_file(exercise: &Exercise) -> PathBuf {
    repository()
        .join("book")
        .join("exercises")
        .join(format!("{}.rs", exercise.id))
}

/// Whether a file still holds the stub's `todo!()` outside its comments: not started.
pub fn not_started(text: &str) -> bool {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .any(|code| code.contains("todo!("))
}

/// What `list` remembers of the last check of an exercise: which file, its contents' hash.
#[derive(Debug, Serialize, Deserialize)]
struct Remembered {
    file: String,
    hash: u64,
    status: Status,
}

/// FNV-1a: a file's contents, so `list` knows whether the last check still applies.
fn hash(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// Each exercise's status for `list`: "not started" for a stub, else the last check's if the
/// file has not changed since, else a check now.
pub fn statuses(out: &Path, time_limit: Duration) -> Result<Vec<(&'static Exercise, Status)>> {
    EXERCISES
        .iter()
        .map(|e| {
            let file = exercise_file(e);
            let text = std::fs::read(&file)
                .map_err(|err| Error::new(format!("{}: {err}", file.display())))?;
            if not_started(&String::from_utf8_lossy(&text)) {
                return Ok((e, Status::NotStarted));
            }
            let memory = std::fs::read_to_string(out.join(format!("{}.last.json", e.id)))
                .ok()
                .and_then(|s| serde_json::from_str::<Remembered>(&s).ok())
                .filter(|m| m.file == file.display().to_string() && m.hash == hash(&text));
            match memory {
                Some(m) => Ok((e, m.status)),
                None => Ok((e, check(e, &file, out, time_limit, true)?.status)),
            }
        })
        .collect()
}

/// Grades `file` as the answer to `exercise`: builds the grader with it, runs it for at most
/// `time_limit`, and returns its report. Cargo's messages go to stderr as cargo writes them,
/// or, with `capture`, into the report's message (for `--json` and `list`). The pictures go
/// under `out`.
pub fn check(
    exercise: &Exercise,
    file: &Path,
    out: &Path,
    time_limit: Duration,
    capture: bool,
) -> Result<Report> {
    let absolute =
        |p: &Path| std::path::absolute(p).map_err(|e| Error::new(format!("{}: {e}", p.display())));
    let (file, out) = (absolute(file)?, absolute(out)?);
    let text = std::fs::read(&file).map_err(|e| Error::new(format!("{}: {e}", file.display())))?;
    std::fs::create_dir_all(&out).map_err(|e| Error::new(format!("{}: {e}", out.display())))?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let built = Command::new(cargo)
        .current_dir(repository())
        .args([
            "build",
            "--release",
            "--locked",
            "-p",
            "smoothray-exercises",
        ])
        .args(["--features", exercise.id])
        .env("SMOOTHRAY_EXERCISE_FILE", &file)
        .stdout(Stdio::null())
        .stderr(if capture {
            Stdio::piped()
        } else {
            Stdio::inherit()
        })
        .output()
        .map_err(|e| Error::new(format!("could not run cargo: {e}")))?;
    let mut report = if !built.status.success() {
        let messages = String::from_utf8_lossy(&built.stderr);
        let message = match capture {
            true => format!("{} does not compile:\n{messages}", file.display()),
            false => format!(
                "{} does not compile: cargo's messages are above",
                file.display()
            ),
        };
        Report::stopped(exercise, Status::DoesNotCompile, message)
    } else {
        run_grader(exercise, &out, time_limit)?
    };
    report.file = Some(file.display().to_string());
    let memory = Remembered {
        file: file.display().to_string(),
        hash: hash(&text),
        status: report.status,
    };
    let json = serde_json::to_string(&memory).map_err(|e| Error::new(e.to_string()))?;
    write_atomic(
        &out.join(format!("{}.last.json", exercise.id)),
        json.as_bytes(),
    )?;
    Ok(report)
}

/// Runs the built grader, stopping it after `time_limit`.
fn run_grader(exercise: &Exercise, out: &Path, time_limit: Duration) -> Result<Report> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repository().join("target"));
    let binary = target.join("release").join("exercise_grader");
    let mut child = Command::new(&binary)
        .arg(out)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| Error::new(format!("{}: {e}", binary.display())))?;
    let start = Instant::now();
    while child
        .try_wait()
        .map_err(|e| Error::new(e.to_string()))?
        .is_none()
    {
        if start.elapsed() > time_limit {
            let _ = child.kill();
            let _ = child.wait();
            return Ok(Report::stopped(
                exercise,
                Status::TimedOut,
                format!(
                    "stopped after {} s: your function did not return (a loop that never ends?)",
                    time_limit.as_secs()
                ),
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let output = child
        .wait_with_output()
        .map_err(|e| Error::new(e.to_string()))?;
    serde_json::from_slice(&output.stdout).map_err(|e| {
        Error::new(format!(
            "the grader stopped without a report ({}; {e})",
            output.status
        ))
    })
}

/// The grader's `main`: grades `answer`, writes its pictures under the folder named by the
/// first argument, prints the report as one JSON object. Panics are the learner's and are
/// reported by their message, so the default hook's backtraces are silenced.
pub fn grader_main(answer: Answer) {
    std::panic::set_hook(Box::new(|_| {}));
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "out/exercises".to_owned());
    let report = grade(answer, Path::new(&out));
    match serde_json::to_string(&report) {
        Ok(json) => println!("{json}"),
        Err(e) => eprintln!("report: {e}"),
    }
}
