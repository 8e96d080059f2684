//! The chapter binaries as a user runs them: JSON on stdout, errors as one line and exit 1.
//! One part a file:
//!
//! - `errors.rs`: a malformed mesh, bad flags and an unwritable output, each one line and exit 1;
//! - `chapters.rs`: chapters 1 to 9, each one's figures as JSON and its pictures written;
//! - `curved_and_adaptive.rs`: chapters 10 and 11, and `--adaptive` wherever it is taken;
//! - `shared_flags.rs`: the flags every chapter shares (`--help`, `--out`'s format, an OBJ's
//!   material, `--geometry`, `--export-obj`, `--view`);
//! - `tools.rs`: `compare` and `update_goldens`.
//!
//! What they share is here: running a binary, a scratch path, the one-line error check, and
//! the binaries.

mod chapters;
mod curved_and_adaptive;
mod errors;
mod shared_flags;
mod tools;

use std::path::PathBuf;
use std::process::{Command, Output};

fn run(bin: &str, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs `bin` and demands success: on failure the assertion shows its stderr.
fn run_ok(bin: &str, args: &[&str]) -> Output {
    let o = run(bin, args);
    assert!(
        o.status.success(),
        "{bin} {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Runs `bin` with `--json` among `args`, demands success, and parses stdout as exactly one
/// JSON object (progress and messages go to stderr).
fn run_json(bin: &str, args: &[&str]) -> serde_json::Value {
    let o = run_ok(bin, args);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "{bin}: stdout is not one JSON object ({e}): {}",
            String::from_utf8_lossy(&o.stdout)
        )
    });
    assert!(
        v.is_object(),
        "{bin}: stdout is JSON but not an object: {v}"
    );
    v
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn assert_one_line_error(o: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(needle), "expected '{needle}' in: {stderr}");
    assert!(o.stdout.is_empty(), "nothing on stdout");
}

const CH01: &str = env!("CARGO_BIN_EXE_ch01_cross_product");
const CH02: &str = env!("CARGO_BIN_EXE_ch02_flat_shading");
const CH05: &str = env!("CARGO_BIN_EXE_ch05_smooth_shading");
const CH06: &str = env!("CARGO_BIN_EXE_ch06_reflective");
const CH07: &str = env!("CARGO_BIN_EXE_ch07_speed_vs_accuracy");
const COMPARE: &str = env!("CARGO_BIN_EXE_compare");
const UPDATE_GOLDENS: &str = env!("CARGO_BIN_EXE_update_goldens");
const CH08: &str = env!("CARGO_BIN_EXE_ch08_acceleration");
const CH09: &str = env!("CARGO_BIN_EXE_ch09_stability");
const CH10: &str = env!("CARGO_BIN_EXE_ch10_curved_silhouettes");
const CH11: &str = env!("CARGO_BIN_EXE_ch11_adaptive");
