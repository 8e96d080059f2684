//! The flags every chapter shares, and how a binary reports errors.

use crate::error::Result;
use crate::io::files::image_format;
use crate::measure::adaptive_rates::MIN_BUDGET_DEG;
use crate::render::scene::Viewpoint;
use crate::trace::world::TracedAs;
use clap::Parser;
use std::path::PathBuf;

/// `--width --height --out --mesh --tessellation --adaptive --adaptive-px --json --samples
/// --geometry --refine --view --export-obj`, shared by every chapter.
#[derive(clap::Args, Debug, Clone)]
pub struct CommonArgs {
    /// Image width in pixels (1 to 16384).
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub width: u32,
    /// Image height in pixels (1 to 16384).
    #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub height: u32,
    /// Where to write the image, as .png, .jpg or .jpeg [default: out/CHAPTER.png].
    #[arg(long, value_parser = image_path)]
    pub out: Option<PathBuf>,
    /// teapot, sphere, icosphere, torus, cube, bench-torus, bench-sphere, or the path of an
    /// OBJ file [default: the chapter's own, usually teapot].
    #[arg(long)]
    pub mesh: Option<String>,
    /// Mesh resolution: teapot n×n quads per patch; sphere 4n×2n; torus 4n×2n; cube n×n per
    /// face; icosphere about as fine as the sphere (1 to 256) [default: the chapter's, usually 8].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub tessellation: Option<u32>,
    /// Teapot only, instead of --tessellation: each patch at its own rates along u and v,
    /// chosen so that smooth shading's 95th-percentile normal error at the standard camera
    /// and this image size meets DEG degrees (0.25 or more; chapter 11).
    #[arg(long, value_name = "DEG", conflicts_with = "tessellation", value_parser = budget_deg)]
    pub adaptive: Option<f64>,
    /// With --adaptive (or in chapters 7, 10 and 11, which plan their own budgets): also keep
    /// every patch's chords within PX pixels of the surface at the standard camera, which
    /// bounds how far the outline moves.
    #[arg(long, value_name = "PX", value_parser = positive_px)]
    pub adaptive_px: Option<f64>,
    /// Print exactly one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Rays per pixel along each axis (1 = pixel centres; 2 = 4 rays).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub samples: u32,
    /// What the mesh is traced as: its triangles (mesh), refined and curved by Phong
    /// tessellation (phong) or PN triangles (pn), or the exact surface behind it (exact: teapot,
    /// sphere and torus only).
    #[arg(long, value_enum, default_value_t = TracedAs::Mesh)]
    pub geometry: TracedAs,
    /// With --geometry phong or pn: each triangle becomes refine × refine curved sub-triangles
    /// (1 to 64).
    #[arg(long, default_value_t = DEFAULT_REFINE, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub refine: u32,
    /// Where the camera looks from: standard (in front, slightly right and above), left_low or
    /// high_back; the framing is the same, and --adaptive plans for this view.
    #[arg(long, value_enum, default_value_t = Viewpoint::Standard)]
    pub view: Viewpoint,
    /// Also write the mesh the chapter traced (uniform, adaptive, or refined by --geometry
    /// phong|pn) with its shading normals, as a Wavefront OBJ that Blender, MeshLab and every
    /// chapter's --mesh read
    #[arg(long, value_name = "PATH", value_parser = obj_path)]
    pub export_obj: Option<PathBuf>,
}

/// `--export-obj`: a Wavefront OBJ path in a folder that exists, checked before any work.
fn obj_path(s: &str) -> std::result::Result<PathBuf, String> {
    let path = PathBuf::from(s);
    if !path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
    {
        return Err(format!("{s}: an OBJ file's name ends in .obj"));
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        return Err(format!(
            "{s}: the folder {} does not exist",
            folder.display()
        ));
    }
    if path.is_dir() {
        return Err(format!("{s}: is a folder"));
    }
    Ok(path)
}

/// `--refine`'s default: 16 sub-triangles per triangle.
pub const DEFAULT_REFINE: u32 = 4;

impl CommonArgs {
    /// `--mesh`, or the chapter's default.
    pub fn mesh_or<'a>(&'a self, default: &'a str) -> &'a str {
        self.mesh.as_deref().unwrap_or(default)
    }

    /// `--tessellation`, or the chapter's default.
    pub fn tessellation_or(&self, default: u32) -> u32 {
        self.tessellation.unwrap_or(default)
    }

    /// The image path: `--out`, or `out/<chapter>.png`.
    pub fn out_path(&self, chapter: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{chapter}.png")))
    }
}

/// `--adaptive`: a finite budget of at least 0.25°.
fn budget_deg(s: &str) -> std::result::Result<f64, String> {
    let deg: f64 = s
        .parse()
        .map_err(|_| format!("'{s}' is not a number of degrees"))?;
    if deg.is_finite() && deg >= MIN_BUDGET_DEG {
        Ok(deg)
    } else {
        Err(format!(
            "the budget must be at least {MIN_BUDGET_DEG}°, not {s}"
        ))
    }
}

/// `--adaptive-px`: a finite positive number of pixels.
fn positive_px(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(px) if px.is_finite() && px > 0.0 => Ok(px),
        _ => Err(format!("'{s}' is not a positive number of pixels")),
    }
}

/// `--out`: a path whose extension names a format smoothray writes.
fn image_path(s: &str) -> std::result::Result<PathBuf, String> {
    let path = PathBuf::from(s);
    image_format(&path).map(|_| path).map_err(|e| e.to_string())
}

/// Parses a binary's flags; a bad flag prints clap's one-line message and exits 1.
pub fn parse<T: Parser>() -> T {
    match T::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => e.exit(), // --help, --version
        Err(e) => {
            // clap's first paragraph, on one line (a missing argument is named on the next).
            let text = e.render().to_string();
            let first: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let line = if first.is_empty() {
                "error: bad arguments".to_string()
            } else {
                first.join(" ")
            };
            eprintln!("{line} (see --help)");
            std::process::exit(1);
        }
    }
}

/// Runs a chapter's body: an error prints one line to stderr and exits 1.
pub fn run(body: impl FnOnce() -> Result<()>) {
    if let Err(e) = body() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
