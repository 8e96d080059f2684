//! What a chapter page adds in HTML to compare as a reader would: a click-to-flip between two
//! images, a slider that wipes one over the other, a flip zoomed onto a silhouette with pixels
//! shown as pixels, and each golden checked against this run. Every widget names what it
//! shows at every moment, so a reader never guesses which image is which.

use crate::chapters::CHAPTERS;
use crate::tools::report::GoldenRow;
use std::path::Path;

/// Two images of the same size to compare, each with its label, as paths under the tour's
/// folder (`out/`).
pub struct Pair {
    /// What the comparison is about, as a heading.
    pub title: String,
    /// The first image and its label.
    pub a: (String, String),
    /// The second image and its label.
    pub b: (String, String),
    /// How to show them.
    pub kind: Kind,
}

/// How a pair is shown.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Kind {
    /// Click (or press a key) to show the other image.
    Flip,
    /// Drag the slider: the first image left of the line, the second right of it.
    Slider,
    /// A flip magnified `zoom` times around (`x`, `y`), fractions of the width and height.
    Zoom {
        /// Magnification.
        zoom: f32,
        /// Centre, as a fraction of the width.
        x: f32,
        /// Centre, as a fraction of the height.
        y: f32,
    },
}

/// The comparisons each chapter page shows, from the images the tour and the report wrote.
pub fn pairs(chapter: &str) -> Vec<Pair> {
    let pair = |title: &str, a: (&str, &str), b: (&str, &str), kind| Pair {
        title: title.into(),
        a: (a.0.into(), a.1.into()),
        b: (b.0.into(), b.1.into()),
        kind,
    };
    match chapter {
        "ch03_vertex_normals" => vec![pair(
            "The cube without and with the crease angle",
            ("report/ch03_cube_no_crease_current.png", "no crease"),
            ("report/ch03_cube_crease_current.png", "crease 30°"),
            Kind::Flip,
        )],
        "ch04_uv_vs_barycentric" => vec![pair(
            "The tutorial's u/v against true barycentrics",
            (
                "report/ch05_smooth_article_uv_current.png",
                "tutorial's u/v",
            ),
            ("report/ch05_smooth_shading_current.png", "barycentric"),
            Kind::Flip,
        )],
        "ch05_smooth_shading" => vec![pair(
            "Flat against smooth",
            ("ch02_flat_shading.png", "flat (chapter 2)"),
            ("ch05_smooth_shading.png", "smooth (chapter 5)"),
            Kind::Slider,
        )],
        "ch06_reflective" => vec![pair(
            "The shadow terminator: flat origin against Hanika's point",
            ("report/ch06_terminator_flat_current.png", "flat origin"),
            (
                "report/ch06_terminator_hanika_current.png",
                "Hanika's point",
            ),
            Kind::Slider,
        )],
        "ch10_curved_silhouettes" => vec![
            pair(
                "The outline at the spout, ×4: smooth mesh against the exact surface",
                ("report/ch10_smooth_current.png", "smooth mesh, n = 2"),
                ("report/ch10_exact_current.png", "exact surface"),
                Kind::Zoom {
                    zoom: 4.0,
                    x: 0.82,
                    y: 0.45,
                },
            ),
            pair(
                "Flat against PN triangles",
                ("report/ch10_flat_current.png", "flat, n = 2"),
                ("report/ch10_pn_current.png", "PN, n = 2"),
                Kind::Slider,
            ),
        ],
        "ch11_adaptive" => vec![pair(
            "Adaptive against uniform, both at 4°",
            ("report/ch11_adaptive_wire_current.png", "adaptive"),
            ("report/ch11_uniform_wire_current.png", "uniform"),
            Kind::Flip,
        )],
        _ => Vec::new(),
    }
}

/// One pair as HTML (image paths relative to the page in `out/book/`), or nothing when an
/// image is missing from `out`: the page shows only what this run wrote.
pub fn pair_html(pair: &Pair, out: &Path) -> String {
    if !out.join(&pair.a.0).exists() || !out.join(&pair.b.0).exists() {
        return String::new();
    }
    let (a, b) = (format!("../{}", pair.a.0), format!("../{}", pair.b.0));
    let (la, lb) = (escape(&pair.a.1), escape(&pair.b.1));
    let body = match pair.kind {
        Kind::Flip => format!(
            "<figure class=\"flip\" tabindex=\"0\" data-labels=\"{la}|{lb}\">\
             <img src=\"{a}\" alt=\"{la}\"><img src=\"{b}\" alt=\"{lb}\" hidden>\
             <figcaption>showing <b>{la}</b>; click to show {lb}</figcaption></figure>"
        ),
        Kind::Slider => format!(
            "<figure class=\"slider\"><div class=\"wipe\"><img src=\"{b}\" alt=\"{lb}\">\
             <img class=\"over\" src=\"{a}\" alt=\"{la}\" style=\"clip-path:inset(0 50% 0 0)\">\
             </div><input type=\"range\" min=\"0\" max=\"100\" value=\"50\" \
             aria-label=\"{la} left of the line, {lb} right of it\">\
             <figcaption>left of the line: <b>{la}</b>, right of it: <b>{lb}</b>; drag to move \
             it</figcaption></figure>"
        ),
        Kind::Zoom { zoom, x, y } => {
            let origin = format!("{:.0}% {:.0}%", x * 100.0, y * 100.0);
            let style = format!("transform:scale({zoom});transform-origin:{origin}");
            format!(
                "<figure class=\"flip zoom\" tabindex=\"0\" data-labels=\"{la}|{lb}\">\
                 <div class=\"lens\"><img src=\"{a}\" alt=\"{la}\" style=\"{style}\">\
                 <img src=\"{b}\" alt=\"{lb}\" style=\"{style}\" hidden></div>\
                 <figcaption>×{zoom}, pixels as pixels: showing <b>{la}</b>; click to show \
                 {lb}</figcaption></figure>"
            )
        }
    };
    format!("<h3>{}</h3>\n{body}\n", escape(&pair.title))
}

/// The pictures and charts this run wrote for a chapter (every `.png` its JSON names), each
/// captioned with its file name's tail (`teapot_triangles`, `throughput`).
pub fn pictures_html(figures: &serde_json::Value, chapter: &str, out: &Path) -> String {
    let mut html = String::new();
    for picture in crate::tools::report::pictures(figures) {
        let Some(file) = picture
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
        else {
            continue;
        };
        if !out.join(&file).exists() {
            continue;
        }
        let stem = file.trim_end_matches(".png");
        let caption = match stem.strip_prefix(chapter) {
            Some("") => "the chapter's image".to_owned(),
            Some(tail) => tail.trim_start_matches('_').replace('_', " "),
            None => stem.replace('_', " "),
        };
        html.push_str(&format!(
            "<figure class=\"run\"><img src=\"../{}\" alt=\"{c}\"><figcaption>{c}</figcaption></figure>\n",
            escape(&file),
            c = escape(&caption)
        ));
    }
    if html.is_empty() {
        return html;
    }
    format!("<h2>This run's pictures</h2>\n{html}")
}

/// Each of a chapter's goldens against this run's render of it: a flip between the two, the
/// metrics against the golden's tolerance, and the difference and FLIP maps on request.
pub fn golden_checks(chapter: &str, rows: &[GoldenRow], out: &Path) -> String {
    let Some(chapter) = CHAPTERS.iter().find(|c| c.name == chapter) else {
        return String::new();
    };
    let mut html = String::new();
    for golden in chapter.goldens {
        let Some(row) = rows.iter().find(|r| r.name == golden.name) else {
            continue;
        };
        let Some(m) = row.metrics else {
            continue;
        };
        let file = |kind: &str| format!("report/{}_{kind}.png", golden.name);
        html.push_str(&pair_html(
            &Pair {
                title: golden.name.into(),
                a: (file("golden"), "golden".into()),
                b: (file("current"), "this run".into()),
                kind: Kind::Flip,
            },
            out,
        ));
        let t = &golden.tolerance;
        let verdict = if row.passes { "pass" } else { "fail" };
        html.push_str(&format!(
            "<table class=\"check\"><tr><th></th><th>SSIM</th><th>RMS</th><th>changed pixels, %</th>\
             <th>FLIP</th><th>verdict</th></tr>\
             <tr><td>this run</td><td>{:.5}</td><td>{:.5}</td><td>{:.3}</td><td>{:.5}</td>\
             <td class=\"{verdict}\">{verdict}</td></tr>\
             <tr><td>accepted</td><td>≥ {}</td><td>≤ {}</td><td>≤ {}</td><td>≤ {}</td><td></td></tr>\
             </table>\n<details><summary>difference and FLIP maps</summary>\
             <img src=\"../{}\" alt=\"difference, 8-bit levels\"> <img src=\"../{}\" alt=\"FLIP error map\">\
             </details>\n",
            m.ssim,
            m.rms,
            m.changed_fraction * 100.0,
            m.flip_mean,
            t.min_ssim,
            t.max_rms,
            t.max_changed_fraction * 100.0,
            t.max_flip_mean,
            file("diff"),
            file("flip"),
        ));
    }
    if html.is_empty() {
        return html;
    }
    format!(
        "<h2>Checked against its goldens</h2>\n<p>Each golden image beside this run's render \
         of it, and the metrics the test suite judges it by (see <a href=\"reading-figures.html\">\
         reading the figures</a>).</p>\n{html}"
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The pages' script: flips and sliders respond to clicks, keys and drags, and once the page
/// has loaded it records how many images loaded (`data-images`, `data-images-broken`), which
/// the browser check reads.
pub const SCRIPT: &str = "document.querySelectorAll('.flip').forEach(f=>{const imgs=[...f.querySelectorAll('img')];\
const labels=f.dataset.labels.split('|');const cap=f.querySelector('figcaption');let shown=0;\
const flip=()=>{imgs[shown].hidden=true;shown=1-shown;imgs[shown].hidden=false;\
cap.querySelector('b').textContent=labels[shown];cap.lastChild.textContent='; click to show '+labels[1-shown];};\
f.addEventListener('click',flip);f.addEventListener('keydown',e=>{if(e.key===' '||e.key==='Enter'){e.preventDefault();flip();}});});\
document.querySelectorAll('.slider').forEach(s=>{const over=s.querySelector('.over');const r=s.querySelector('input');\
const move=()=>{over.style.clipPath='inset(0 '+(100-r.value)+'% 0 0)';};r.addEventListener('input',move);move();});\
window.addEventListener('load',()=>{const all=[...document.images];\
const broken=all.filter(i=>!(i.complete&&i.naturalWidth>0));\
document.body.dataset.images=all.length;document.body.dataset.imagesBroken=broken.length;});";

/// The widgets' style: stacked images for the slider, a lens that crops the zoomed flip, and
/// nearest-neighbour scaling wherever pixels are magnified.
pub const STYLE: &str = ".flip{cursor:pointer;display:inline-block;margin:.3em}\
.flip img{display:block;width:640px;max-width:100%}.flip img[hidden]{display:none}.slider{display:inline-block;margin:.3em}\
.wipe{position:relative;display:inline-block}.wipe img{display:block;width:640px;max-width:100%}\
.wipe .over{position:absolute;left:0;top:0}.slider input{width:100%}\
.lens{overflow:hidden;display:inline-block}.lens img{image-rendering:pixelated}\
figcaption{font-size:.85em;color:#444}figure.run{margin:.5em 0}.pass{color:#070}.fail{color:#b00;font-weight:bold}\
table.check{font-size:.85em;margin:.3em 0}";
