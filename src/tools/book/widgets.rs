//! Two images compared as a reader would: a click-to-flip, a slider that wipes one over the
//! other, a flip zoomed onto a silhouette with pixels shown as pixels. Every widget names what
//! it shows at every moment, so a reader never guesses which image is which.

/// Two images of the same size to compare, each as (address from the page, label).
pub struct Pair {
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
    /// Drag or click: the first image left of the line, the second right of it.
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

/// One pair as a numbered figure: `id` its anchor, `caption` its HTML caption, and above the
/// caption a line that says which image is showing (or which side is which).
pub fn pair_html(pair: &Pair, id: &str, caption: &str) -> String {
    let (a, b) = (&pair.a.0, &pair.b.0);
    let (la, lb) = (escape(&pair.a.1), escape(&pair.b.1));
    match pair.kind {
        Kind::Flip => format!(
            "<figure class=\"flip numbered\" id=\"{id}\" tabindex=\"0\" data-labels=\"{la}|{lb}\">\
             <img src=\"{a}\" alt=\"{la}\"><img src=\"{b}\" alt=\"{lb}\" hidden>\
             <figcaption><span class=\"state\">showing <b>{la}</b>; click to show {lb}</span>\
             <br>{caption}</figcaption></figure>"
        ),
        // The wipe is exactly as wide as its images: the line, the handle on it and the edge
        // of the clipped image all stand at the same fraction of that width.
        Kind::Slider => format!(
            "<figure class=\"slider numbered\" id=\"{id}\"><div class=\"wipe\" tabindex=\"0\" \
             role=\"slider\" aria-valuemin=\"0\" aria-valuemax=\"100\" aria-valuenow=\"50\" \
             aria-label=\"{la} left of the line, {lb} right of it\"><img src=\"{b}\" alt=\"{lb}\">\
             <img class=\"over\" src=\"{a}\" alt=\"{la}\" style=\"clip-path:inset(0 50% 0 0)\">\
             <div class=\"line\" style=\"left:50%\"><span class=\"handle\"></span></div></div>\
             <figcaption><span class=\"state\">left of the line: <b>{la}</b>, right of it: \
             <b>{lb}</b>; click or drag to move it</span><br>{caption}</figcaption></figure>"
        ),
        Kind::Zoom { zoom, x, y } => {
            let origin = format!("{:.0}% {:.0}%", x * 100.0, y * 100.0);
            let style = format!("transform:scale({zoom});transform-origin:{origin}");
            format!(
                "<figure class=\"flip zoom numbered\" id=\"{id}\" tabindex=\"0\" \
                 data-labels=\"{la}|{lb}\"><div class=\"lens\">\
                 <img src=\"{a}\" alt=\"{la}\" style=\"{style}\">\
                 <img src=\"{b}\" alt=\"{lb}\" style=\"{style}\" hidden></div>\
                 <figcaption><span class=\"state\">×{zoom}, pixels as pixels: showing \
                 <b>{la}</b>; click to show {lb}</span><br>{caption}</figcaption></figure>"
            )
        }
    }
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
const labels=f.dataset.labels.split('|');const state=f.querySelector('.state');let shown=0;\
const flip=()=>{imgs[shown].hidden=true;shown=1-shown;imgs[shown].hidden=false;\
state.querySelector('b').textContent=labels[shown];state.lastChild.textContent='; click to show '+labels[1-shown];};\
f.addEventListener('click',flip);f.addEventListener('keydown',e=>{if(e.key===' '||e.key==='Enter'){e.preventDefault();flip();}});});\
document.querySelectorAll('.slider .wipe').forEach(w=>{const over=w.querySelector('.over');const line=w.querySelector('.line');\
const set=p=>{p=Math.min(100,Math.max(0,p));over.style.clipPath='inset(0 '+(100-p)+'% 0 0)';line.style.left=p+'%';\
w.setAttribute('aria-valuenow',Math.round(p));};\
const at=e=>{const r=w.getBoundingClientRect();set((e.clientX-r.left)/r.width*100);};\
w.addEventListener('pointerdown',e=>{w.setPointerCapture(e.pointerId);at(e);});\
w.addEventListener('pointermove',e=>{if(w.hasPointerCapture(e.pointerId))at(e);});\
w.addEventListener('keydown',e=>{const v=+w.getAttribute('aria-valuenow');\
if(e.key==='ArrowLeft')set(v-5);if(e.key==='ArrowRight')set(v+5);});});\
window.addEventListener('load',()=>{const all=[...document.images];\
const broken=all.filter(i=>!(i.complete&&i.naturalWidth>0));\
document.body.dataset.images=all.length;document.body.dataset.imagesBroken=broken.length;});";

/// The widgets' style: stacked images for the slider, a lens that crops the zoomed flip, and
/// nearest-neighbour scaling wherever pixels are magnified.
pub const STYLE: &str = ".flip{cursor:pointer;display:inline-block;margin:1em 0}\
.flip img{display:block;width:640px;max-width:100%}.flip img[hidden]{display:none}\
.slider{display:inline-block;margin:1em 0}\
.wipe{position:relative;display:inline-block;cursor:ew-resize;touch-action:none;user-select:none}\
.wipe img{display:block;width:640px;max-width:100%;pointer-events:none}.wipe .over{position:absolute;left:0;top:0}\
.line{position:absolute;top:0;bottom:0;width:2px;margin-left:-1px;background:#fff;box-shadow:0 0 0 1px #0008}\
.handle{position:absolute;top:50%;left:50%;width:14px;height:14px;margin:-7px 0 0 -7px;border-radius:50%;\
background:#fff;box-shadow:0 0 0 1px #000a}.lens{overflow:hidden;display:inline-block}\
.lens img{image-rendering:pixelated}figcaption{font-size:.9em;color:#333}figure.numbered{margin:1em 0}\
figure.numbered>a>img{max-width:100%}.state{color:#555}";
