//! Exercises that grade themselves: the learner writes one chapter's function in a file of
//! `book/exercises/`, and `exercise check` hands it to `grade`, which runs property checks
//! whose hints name the likely mistake, then renders the chapter's golden picture with the
//! learner's function in the library's place and compares the two by the golden's tolerance.
//!
//! - [`cases`]: the checks' inputs, the same on every run, and how they are compared.
//! - [`checks_shape`]: exercises 1, 3 and 5 (face, vertex and shading normals).
//! - [`checks_barycentric`]: exercise 4 (barycentric weights, and the tutorial's u/v).
//! - [`checks_light`]: exercises 2 and 6 (Phong's light, the mirror).
//! - [`checks_trace`]: exercises 8 and 9 (the slab test, the ray–triangle test).
//! - [`graded_picture`]: the golden picture made with the learner's function.
//! - [`grader`]: what `exercise` runs: a learner's file built and graded, with a time limit.

pub mod cases;
pub mod checks_barycentric;
pub mod checks_light;
pub mod checks_shape;
pub mod checks_trace;
pub mod graded_picture;
pub mod grader;

use crate::render::material::Phong;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

pub use cases::{near, show, Cases};

/// Exercise 1: the unit face normal of (a, b, c).
pub type FaceNormalFn = fn(Vec3, Vec3, Vec3) -> Vec3;
/// Exercise 2: the light one lamp sends to the eye (normal, to light, to eye, material).
pub type PhongFn = fn(Vec3, Vec3, Vec3, &Phong) -> Vec3;
/// Exercise 3: one unit normal per vertex, the tutorial's accumulation.
pub type VertexNormalsFn = fn(&[Vec3], &[[u32; 3]]) -> Vec<Vec3>;
/// Exercise 4: the weights of a, b, c for a point of their plane.
pub type BarycentricFn = fn(Vec3, Vec3, Vec3, Vec3) -> [f32; 3];
/// Exercise 5: the unit shading normal from three corner normals and the weights.
pub type ShadingNormalFn = fn([Vec3; 3], [f32; 3]) -> Vec3;
/// Exercise 6: the mirror direction of `direction` about `normal`.
pub type ReflectFn = fn(Vec3, Vec3) -> Vec3;
/// Exercise 8: where a ray enters a box (origin, 1 / direction, min, max, t_max).
pub type RayBoxFn = fn(Vec3, Vec3, Vec3, Vec3, f32) -> Option<f32>;
/// Exercise 9: distance and barycentrics of a ray's hit on (a, b, c), either side.
pub type RayTriangleFn = fn(Vec3, Vec3, Vec3, Vec3, Vec3) -> Option<(f32, [f32; 3])>;

/// A learner's answer to one exercise: the function they wrote.
#[derive(Debug, Clone, Copy)]
pub enum Answer {
    /// `ex01_face_normal`.
    FaceNormal(FaceNormalFn),
    /// `ex02_flat_shading`.
    FlatShading(PhongFn),
    /// `ex03_vertex_normals`.
    VertexNormals(VertexNormalsFn),
    /// `ex04_barycentric`.
    Barycentric(BarycentricFn),
    /// `ex05_shading_normal`.
    ShadingNormal(ShadingNormalFn),
    /// `ex06_reflect`.
    Reflect(ReflectFn),
    /// `ex08_ray_box`.
    RayBox(RayBoxFn),
    /// `ex09_ray_triangle`.
    RayTriangle(RayTriangleFn),
}

/// One exercise: which chapter it belongs to, the function the learner writes, and the
/// golden its picture is compared with.
#[derive(Debug, Clone, Copy)]
pub struct Exercise {
    /// `ex04_barycentric`.
    pub id: &'static str,
    /// The chapter that explains it.
    pub chapter: u32,
    /// The signature the learner keeps.
    pub signature: &'static str,
    /// What the function does, in one line.
    pub task: &'static str,
    /// The golden the learner's picture is compared with.
    pub golden: &'static str,
}

/// Every exercise, in chapter order.
pub const EXERCISES: [Exercise; 8] = [
    Exercise {
        id: "ex01_face_normal",
        chapter: 1,
        signature: "pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3",
        task: "the unit normal on the side that sees a, b, c counter-clockwise; zero for no area",
        golden: "ch01_cross_product",
    },
    Exercise {
        id: "ex02_flat_shading",
        chapter: 2,
        signature: "pub fn phong(normal: Vec3, to_light: Vec3, to_eye: Vec3, material: &Phong) -> Vec3",
        task: "the light one lamp sends to the eye: Lambert's diffuse term and Phong's highlight",
        golden: "ch02_flat_shading",
    },
    Exercise {
        id: "ex03_vertex_normals",
        chapter: 3,
        signature: "pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3>",
        task: "one unit normal per vertex: its faces' cross products summed, then normalised",
        golden: "ch05_smooth_shading",
    },
    Exercise {
        id: "ex04_barycentric",
        chapter: 4,
        signature: "pub fn barycentric(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> [f32; 3]",
        task: "the weights of a, b and c that rebuild a point of the triangle's plane",
        golden: "ch05_smooth_shading",
    },
    Exercise {
        id: "ex05_shading_normal",
        chapter: 5,
        signature: "pub fn shading_normal(corners: [Vec3; 3], barycentric: [f32; 3]) -> Vec3",
        task: "the corner normals blended by the weights, as a unit vector",
        golden: "ch05_smooth_shading",
    },
    Exercise {
        id: "ex06_reflect",
        chapter: 6,
        signature: "pub fn reflect(direction: Vec3, normal: Vec3) -> Vec3",
        task: "the mirror direction of a ray about a unit normal",
        golden: "ch06_reflective_smooth",
    },
    Exercise {
        id: "ex08_ray_box",
        chapter: 8,
        signature: "pub fn ray_box(origin: Vec3, inverse_direction: Vec3, min: Vec3, max: Vec3, t_max: f32) -> Option<f32>",
        task: "where a ray enters a box (0 from inside); None if it misses or enters past t_max",
        golden: "ch02_flat_shading",
    },
    Exercise {
        id: "ex09_ray_triangle",
        chapter: 9,
        signature: "pub fn ray_triangle(origin: Vec3, direction: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, [f32; 3])>",
        task: "the distance and barycentrics where a ray meets a triangle, from either side",
        golden: "ch02_flat_shading",
    },
];

impl Answer {
    /// The exercise this answers.
    pub fn exercise(&self) -> &'static Exercise {
        let index = match self {
            Answer::FaceNormal(_) => 0,
            Answer::FlatShading(_) => 1,
            Answer::VertexNormals(_) => 2,
            Answer::Barycentric(_) => 3,
            Answer::ShadingNormal(_) => 4,
            Answer::Reflect(_) => 5,
            Answer::RayBox(_) => 6,
            Answer::RayTriangle(_) => 7,
        };
        &EXERCISES[index]
    }
}

/// The exercise named `id` (`ex04_barycentric`, or just `ex04`).
pub fn find(id: &str) -> Option<&'static Exercise> {
    EXERCISES
        .iter()
        .find(|e| e.id == id || e.id.split('_').next() == Some(id))
}

/// One property check: what it asks, whether the answer passed, and if not, what to look at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// What the check asks, e.g. "points to the counter-clockwise side".
    pub name: String,
    /// Whether the answer passed it.
    pub passed: bool,
    /// Empty when it passed; else the likely mistake and where the chapter explains it.
    pub hint: String,
}

/// Where an answer stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The function still calls `todo!()`.
    NotStarted,
    /// Every check and the picture pass.
    Passes,
    /// A check or the picture fails.
    Fails,
    /// The learner's file does not compile.
    DoesNotCompile,
    /// The grader was stopped after its time limit.
    TimedOut,
}

/// The grader's answer for one exercise: `exercise check --json` prints it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    /// `ex04_barycentric`.
    pub exercise: String,
    /// The chapter that explains it.
    pub chapter: u32,
    /// Where the answer stands.
    pub status: Status,
    /// Every check and the picture passed.
    pub passed: bool,
    /// The property checks, in order.
    pub checks: Vec<Check>,
    /// The picture against its golden, when one was made.
    pub picture: Option<graded_picture::PictureReport>,
    /// What stopped the grading, if anything (a compile error, the time limit).
    pub message: Option<String>,
    /// The file graded (set by the grader's command; the library's `grade` leaves it out).
    #[serde(default)]
    pub file: Option<String>,
}

impl Report {
    /// A report with no checks run: the file did not compile, or the grader was stopped.
    pub fn stopped(exercise: &Exercise, status: Status, message: String) -> Report {
        Report {
            exercise: exercise.id.to_owned(),
            chapter: exercise.chapter,
            status,
            passed: false,
            checks: Vec::new(),
            picture: None,
            message: Some(message),
            file: None,
        }
    }
}

/// What `todo!()` panics with: an answer that reaches it is not started.
const NOT_STARTED: &str = "not yet implemented";

/// Runs `f`, the learner's code, turning a panic into its message.
pub fn attempt<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned())
    })
}

/// A property check: `test` returns the hint when the answer fails. A panic inside it fails the
/// check with the panic's message.
pub fn check(name: &str, test: impl FnOnce() -> Result<(), String>) -> Check {
    let outcome = attempt(test).unwrap_or_else(|panic| {
        Err(if panic.contains(NOT_STARTED) {
            NOT_STARTED.to_owned()
        } else {
            format!("your function panicked: {panic}")
        })
    });
    Check {
        name: name.to_owned(),
        passed: outcome.is_ok(),
        hint: outcome.err().unwrap_or_default(),
    }
}

/// The property checks of `answer`, in order.
pub fn checks_of(answer: Answer) -> Vec<Check> {
    match answer {
        Answer::FaceNormal(f) => checks_shape::face_normal_checks(f),
        Answer::FlatShading(f) => checks_light::phong_checks(f),
        Answer::VertexNormals(f) => checks_shape::vertex_normals_checks(f),
        Answer::Barycentric(f) => checks_barycentric::barycentric_checks(f),
        Answer::ShadingNormal(f) => checks_shape::shading_normal_checks(f),
        Answer::Reflect(f) => checks_light::reflect_checks(f),
        Answer::RayBox(f) => checks_trace::ray_box_checks(f),
        Answer::RayTriangle(f) => checks_trace::ray_triangle_checks(f),
    }
}

/// The untouched stub of `exercise`: its function is `todo!()`.
pub fn stub(exercise: &Exercise) -> Answer {
    match exercise.chapter {
        1 => Answer::FaceNormal(|_, _, _| todo!()),
        2 => Answer::FlatShading(|_, _, _, _| todo!()),
        3 => Answer::VertexNormals(|_, _| todo!()),
        4 => Answer::Barycentric(|_, _, _, _| todo!()),
        5 => Answer::ShadingNormal(|_, _| todo!()),
        6 => Answer::Reflect(|_, _| todo!()),
        8 => Answer::RayBox(|_, _, _, _, _| todo!()),
        _ => Answer::RayTriangle(|_, _, _, _, _| todo!()),
    }
}

/// What the grader checks for `exercise`, named by the checks themselves (run on the stub,
/// with the panic hook quiet meanwhile), so that a page's list is never out of date.
pub fn check_names(exercise: &Exercise) -> Vec<String> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let checks = checks_of(stub(exercise));
    std::panic::set_hook(hook);
    checks.into_iter().map(|c| c.name).collect()
}

/// A chapter page's exercise section, in markdown: the task, the signature, the command and
/// what the grader checks, the golden's tolerance included.
pub fn describe(exercise: &Exercise) -> Result<String, String> {
    let golden = crate::chapters::goldens::all()
        .into_iter()
        .find(|g| g.name == exercise.golden)
        .ok_or_else(|| format!("no golden named {}", exercise.golden))?;
    let t = golden.tolerance;
    let short = exercise.id.split('_').next().unwrap_or(exercise.id);
    let checks: String = check_names(exercise)
        .iter()
        .map(|n| format!("- {n};\n"))
        .collect();
    Ok(format!(
        "## Exercise\n\n**Exercise {chapter}** — {task}. Write it in \
         `book/exercises/{id}.rs`, keeping its signature:\n\n```rust\n{signature}\n```\n\n\
         Then grade it (a teacher adds `--file PATH` for a student's file, `--json` for a \
         gradebook):\n\n```sh\ncargo run --release --bin exercise -- check {short}\n```\n\n\
         The grader checks that your function:\n\n{checks}- and, in the tracer, makes the \
         golden picture `{golden}`: your picture must be within the golden's own tolerance \
         (SSIM at least {ssim}, RMS at most {rms}, mean FLIP at most {flip}). It is written to \
         `out/exercises/{id}.png`, beside a map of where it differs from the golden.\n\n\
         A failing check names the likely mistake and where this page explains it.\n",
        chapter = exercise.chapter,
        task = exercise.task,
        id = exercise.id,
        signature = exercise.signature,
        golden = exercise.golden,
        ssim = t.min_ssim,
        rms = t.max_rms,
        flip = t.max_flip_mean,
    ))
}

/// Grades `answer`: its property checks, then its picture against the golden, written under
/// `out` (the learner's image and the difference map). A function that reaches `todo!()` is
/// not started, and nothing more is run.
pub fn grade(answer: Answer, out: &Path) -> Report {
    let exercise = answer.exercise();
    let checks = checks_of(answer);
    if checks.iter().any(|c| c.hint == NOT_STARTED) {
        return Report {
            checks: Vec::new(),
            ..Report::stopped(
                exercise,
                Status::NotStarted,
                format!(
                    "not started: the function still calls todo!() (task: {})",
                    exercise.task
                ),
            )
        };
    }
    let (picture, message) = match attempt(|| graded_picture::picture_report(answer, out)) {
        Ok(Ok(p)) => (Some(p), None),
        Ok(Err(e)) => (None, Some(format!("no picture: {e}"))),
        Err(panic) => (
            None,
            Some(format!("no picture: your function panicked: {panic}")),
        ),
    };
    let passed = checks.iter().all(|c| c.passed) && picture.as_ref().is_some_and(|p| p.passed);
    Report {
        exercise: exercise.id.to_owned(),
        chapter: exercise.chapter,
        status: if passed {
            Status::Passes
        } else {
            Status::Fails
        },
        passed,
        checks,
        picture,
        message,
        file: None,
    }
}
