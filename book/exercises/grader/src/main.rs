//! Grades one exercise: the learner's file is compiled in as `answer`, and the exercise's
//! feature says which function it hands to smoothray's grader.

#[allow(unused_variables, unused_imports, dead_code)]
mod answer {
    include!(env!(
        "SMOOTHRAY_EXERCISE_FILE",
        "the grader is built by `cargo run --release --bin exercise -- check exNN`"
    ));
}

use smoothray::tools::exercise::{grader::grader_main, Answer};

fn main() {
    #[cfg(feature = "ex01_face_normal")]
    grader_main(Answer::FaceNormal(answer::face_normal));
    #[cfg(feature = "ex02_flat_shading")]
    grader_main(Answer::FlatShading(answer::phong));
    #[cfg(feature = "ex03_vertex_normals")]
    grader_main(Answer::VertexNormals(answer::vertex_normals));
    #[cfg(feature = "ex04_barycentric")]
    grader_main(Answer::Barycentric(answer::barycentric));
    #[cfg(feature = "ex05_shading_normal")]
    grader_main(Answer::ShadingNormal(answer::shading_normal));
    #[cfg(feature = "ex06_reflect")]
    grader_main(Answer::Reflect(answer::reflect));
    #[cfg(feature = "ex08_ray_box")]
    grader_main(Answer::RayBox(answer::ray_box));
    #[cfg(feature = "ex09_ray_triangle")]
    grader_main(Answer::RayTriangle(answer::ray_triangle));
}
