//! OBJ input: malformed files are rejected with a message naming the file and the line or
//! element; legal variants load.

use glam::Vec3;
use smoothray::geometry::obj::{load_obj, parse_obj_in_pieces};
use smoothray::geometry::polygon::triangulate;
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn rejection(name: &str) -> String {
    match load_obj(&data(name)) {
        Ok(f) => panic!(
            "{name} loaded ({} triangles) but must be rejected",
            f.mesh.triangles.len()
        ),
        Err(e) => e.to_string(),
    }
}

#[test]
fn malformed_files_are_rejected_with_file_and_line() {
    let cases = [
        ("empty.obj", "no vertices and no faces"),
        ("only_comments.obj", "no vertices and no faces"),
        (
            "index_out_of_range.obj",
            "line 4: face index 4 is out of range (3 vertices)",
        ),
        (
            "relative_out_of_range.obj",
            "line 4: face index -4 is out of range (3 vertices so far)",
        ),
        ("index_zero.obj", "line 4: face index 0 is invalid"),
        (
            "two_vertex_face.obj",
            "line 4: a face needs at least 3 vertices, found 2",
        ),
        (
            "one_vertex_face.obj",
            "line 4: a face needs at least 3 vertices, found 1",
        ),
        (
            "non_numeric.obj",
            "line 2: vertex coordinate 'zero' is not a number",
        ),
        (
            "non_finite.obj",
            "line 2: vertex coordinate 'inf' is not finite",
        ),
        ("nan.obj", "line 2: vertex coordinate 'NaN' is not finite"),
        ("binary.obj", "not a text OBJ file (binary data at byte"),
        ("no_faces.obj", "3 vertices but no faces"),
        (
            "short_vertex.obj",
            "line 1: a vertex needs 3 coordinates, found 2",
        ),
        ("only_degenerate.obj", "every face has zero area"),
    ];
    for (file, expected) in cases {
        let message = rejection(file);
        assert!(
            message.contains(file),
            "{file}: message does not name the file: {message}"
        );
        assert!(
            message.contains(expected),
            "{file}: expected '{expected}' in: {message}"
        );
    }
    let missing = rejection("does_not_exist.obj");
    assert!(missing.contains("cannot read"), "{missing}");
}

#[test]
fn relative_indices_resolve_to_the_latest_vertices() {
    let f = load_obj(&data("relative_indices.obj")).unwrap();
    assert_eq!(f.mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert!((f.mesh.surface_area() - 1.0).abs() < 1e-6);
    // Its .mtl is missing: a warning, not an error.
    assert!(
        f.warnings.iter().any(|w| w.contains("missing.mtl")),
        "{:?}",
        f.warnings
    );
}

#[test]
fn concave_polygons_are_triangulated_inside_their_outline() {
    // A notched square with a reflex vertex at (1, 0.5): area 4 - 1.5 (the notch) = 2.5.
    let f = load_obj(&data("concave_polygon.obj")).unwrap();
    assert_eq!(f.mesh.triangles.len(), 3);
    assert!(
        (f.mesh.surface_area() - 2.5).abs() < 1e-6,
        "area {}",
        f.mesh.surface_area()
    );
    // A fan from vertex 1 would cover area outside the polygon; ear clipping does not.
    let fan_area: f32 = (1..4)
        .map(|k| {
            let p = [
                Vec3::ZERO,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(2.0, 2.0, 0.0),
                Vec3::new(1.0, 0.5, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
            ];
            0.5 * (p[k] - p[0]).cross(p[k + 1] - p[0]).length()
        })
        .sum();
    assert!(
        (fan_area - 2.5).abs() > 0.1,
        "the test polygon must defeat a fan"
    );
}

#[test]
fn ear_clipping_keeps_the_winding() {
    let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    for t in triangulate(&[0, 1, 2, 3], &p) {
        let n = (p[t[1] as usize] - p[t[0] as usize]).cross(p[t[2] as usize] - p[t[0] as usize]);
        assert!(n.z > 0.0, "triangle {t:?} flipped");
    }
}

#[test]
fn slash_forms_crlf_and_extra_spaces_load() {
    assert_eq!(
        load_obj(&data("slashes.obj")).unwrap().mesh.triangles.len(),
        2
    );
    let f = load_obj(&data("crlf_spaces.obj")).unwrap();
    assert_eq!(f.mesh.positions[1], Vec3::X);
    assert_eq!(f.mesh.triangles.len(), 1);
}

#[test]
fn materials_give_a_colour_or_a_warning() {
    let good = load_obj(&data("with_mtl.obj")).unwrap();
    assert_eq!(good.mesh.color, Some(Vec3::new(0.1, 0.8, 0.2)));
    assert!(good.warnings.is_empty());
    let broken = load_obj(&data("broken_mtl.obj")).unwrap();
    assert_eq!(broken.mesh.triangles.len(), 1, "geometry still loads");
    assert!(
        broken.warnings.iter().any(|w| w.contains("broken.mtl")),
        "{:?}",
        broken.warnings
    );
}

/// Windows tools start files with a UTF-8 byte-order mark: it is not part of the first vertex.
#[test]
fn a_byte_order_mark_is_not_part_of_the_first_record() {
    let file = load_obj(&data("byte_order_mark.obj")).unwrap();
    assert_eq!(file.mesh.positions.len(), 3);
    assert_eq!(file.mesh.triangles, vec![[0, 1, 2]]);
    assert_eq!(file.mesh.positions[0], Vec3::ZERO);
}

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]
    /// Large files are parsed in pieces side by side: cut anywhere between lines, the same text
    /// gives the same mesh, or the same first error with its line, as read in one piece.
    #[test]
    fn cutting_the_text_into_pieces_changes_nothing(
        lines in proptest::collection::vec(
            prop_oneof![
                (-3i32..3, -3i32..3, -3i32..3).prop_map(|(x, y, z)| format!("v {x} {y} {z}")),
                proptest::collection::vec(-6i64..8, 0..6).prop_map(|ix| format!(
                    "f {}", ix.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
                )),
                Just("f 1/1/1 2//1 3/2".to_string()),
                Just("f -9 0 1".to_string()),
                Just("v 1 2 3 # corner\r".to_string()),
                Just("mtllib a.mtl".to_string()),
                "[ -~]{0,12}",
            ],
            0..30,
        ),
        piece in 1usize..40,
    ) {
        let text = lines.join("\n");
        let read = |piece| match parse_obj_in_pieces("pieces.obj", &text, piece) {
            Ok((m, l)) => format!("{:?} {:?} {:?}", m.positions, m.triangles, l),
            Err(e) => e.to_string(),
        };
        prop_assert_eq!(read(piece), read(usize::MAX));
    }
}
