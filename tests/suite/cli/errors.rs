//! What goes wrong as a user meets it: a malformed OBJ, bad flags and an output that cannot be
//! written are each one line on stderr and exit 1, with nothing on stdout.

use super::{assert_one_line_error, run, tmp, CH01, CH02};

#[test]
fn a_malformed_obj_exits_1_with_a_message() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/index_out_of_range.obj"
    );
    let out = tmp("never.png");
    let o = run(CH02, &["--mesh", file, "--out", out.to_str().unwrap()]);
    assert_one_line_error(&o, "index_out_of_range.obj: line 4");
    assert!(!out.exists(), "no image for a failed run");
}

#[test]
fn bad_flags_exit_1_with_a_message() {
    assert_one_line_error(&run(CH01, &["--width", "0"]), "--width");
    assert_one_line_error(&run(CH01, &["--width", "100000"]), "--width");
    assert_one_line_error(&run(CH01, &["--tessellation", "abc"]), "--tessellation");
    assert_one_line_error(&run(CH01, &["--no-such-flag"]), "--no-such-flag");
    assert_one_line_error(
        &run(CH01, &["--mesh", "dodecahedron"]),
        "unknown mesh 'dodecahedron'",
    );
}

#[test]
fn an_unwritable_output_exits_1_and_leaves_nothing() {
    let blocker = tmp("a_file");
    std::fs::write(&blocker, b"x").unwrap();
    let out = blocker.join("image.png");
    let o = run(
        CH02,
        &[
            "--width",
            "8",
            "--height",
            "8",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_one_line_error(&o, "cannot");
}
