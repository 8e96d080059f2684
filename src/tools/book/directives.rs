//! What a page asks the book builder for, between `{{` and `}}`:
//!
//! - `{{fig ch05.smooth_p95_deg}}`: a number of this run, with its unit (`:1` after the key
//!   for one decimal); see `lookup`. `{{const 90°}}` is a number typed by hand because no run
//!   measures it (a right angle, an input, a paper's constant).
//! - `{{table ch04.error_by_angle_at_vb | angle at vb = angle_at_vb_deg:0 | … }}`: a list of
//!   this run's rows as a table, one column per `header = field`.
//! - `{{listing ../../src/render/surface_point.rs:shading_normal | the shading normal}}`: the
//!   anchored lines as Listing N.k, captioned with the file they come from.
//! - `{{picture ../../golden/ch05_smooth_shading.png | caption}}` (several sources, comma
//!   separated, make one figure; `out:` names an image of this run): Figure N.k.
//! - `{{flip A = label | B = label | caption}}`, `{{slider …}}`, `{{zoom 4 0.82 0.45 | A =
//!   label | B = label | caption}}`: two images compared, as a numbered figure.
//! - `{{exercise ex04}}`: the chapter's exercise, its task, command and checks, from the
//!   grader itself.

use super::lookup::{format, split_digits, Figures};
use super::widgets::{pair_html, Kind, Pair};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// A page being expanded: where it is, its chapter's number and what it has numbered so far.
pub struct Page<'a> {
    /// The markdown file.
    pub path: &'a Path,
    /// The chapter number its listings and figures carry (`Listing 5.1`), if a chapter.
    pub chapter: Option<u32>,
    /// This run's figures.
    pub figures: &'a Figures,
    /// The tour's folder (`out/`), which holds the book's folder `book/`.
    pub out: &'a Path,
    listings: u32,
    pictures: u32,
}

impl<'a> Page<'a> {
    /// A page with nothing numbered yet.
    pub fn new(path: &'a Path, chapter: Option<u32>, figures: &'a Figures, out: &'a Path) -> Self {
        Page {
            path,
            chapter,
            figures,
            out,
            listings: 0,
            pictures: 0,
        }
    }

    /// `text` with every directive replaced by what it asks for; an error names the page and
    /// the directive that cannot be met.
    pub fn expand(&mut self, text: &str) -> Result<String> {
        let mut out = String::new();
        let mut rest = text;
        while let Some(start) = rest.find("{{") {
            out.push_str(&rest[..start]);
            let after = &rest[start + 2..];
            let end = closing(after).ok_or_else(|| self.error("an unclosed {{"))?;
            // A caption may quote this run's numbers: directives inside are met first.
            let inner = self.expand(after[..end].trim())?;
            let expanded = self
                .directive(&inner)
                .map_err(|e| self.error(&format!("{{{{{}}}}}: {e}", first_line(&inner))))?;
            out.push_str(&expanded);
            rest = &after[end + 2..];
        }
        out.push_str(rest);
        Ok(out)
    }

    fn error(&self, what: &str) -> Error {
        Error::new(format!("{}: {what}", self.path.display()))
    }

    fn directive(&mut self, inner: &str) -> Result<String> {
        let (name, args) = inner.split_once(char::is_whitespace).unwrap_or((inner, ""));
        let parts: Vec<&str> = args.split('|').map(str::trim).collect();
        match name {
            "fig" => {
                let (key, digits) = split_digits(args.trim());
                let (value, field) = self.figures.lookup(key)?;
                Ok(escape(&format(value, &field, digits)?))
            }
            // A number no run measures (a right angle, a paper's constant, an input), marked
            // as typed by hand so that the book's check can tell it from a measured one.
            "const" => Ok(escape(args.trim())),
            "table" => self.table(&parts),
            "listing" => self.listing(&parts),
            "picture" => self.picture(&parts),
            "flip" | "slider" | "zoom" => self.pair(name, &parts),
            "exercise" => {
                let e = crate::tools::exercise::find(args.trim())
                    .ok_or_else(|| Error::new("no such exercise"))?;
                crate::tools::exercise::describe(e).map_err(Error::new)
            }
            "#include" => Err(Error::new("write {{listing path:anchor | caption}}")),
            _ => Err(Error::new("not a directive the book knows")),
        }
    }

    fn table(&self, parts: &[&str]) -> Result<String> {
        let rows = self.figures.rows(parts[0])?;
        let mut columns = Vec::new();
        for part in &parts[1..] {
            let (header, field) = part
                .split_once('=')
                .ok_or_else(|| Error::new(format!("column '{part}' is not header = field")))?;
            columns.push((header.trim(), split_digits(field.trim())));
        }
        if columns.is_empty() {
            return Err(Error::new("a table without columns"));
        }
        let mut html = String::from("\n\n<table class=\"figures\"><tr>");
        for (header, _) in &columns {
            html.push_str(&format!("<th>{}</th>", inline_markdown(header)));
        }
        html.push_str("</tr>\n");
        for row in rows {
            html.push_str("<tr>");
            for (_, (field, digits)) in &columns {
                let mut value = row;
                for step in field.split('.') {
                    value = value
                        .get(step)
                        .ok_or_else(|| Error::new(format!("a row has no '{field}'")))?;
                }
                let last = field.rsplit('.').next().unwrap_or(field);
                html.push_str(&format!(
                    "<td>{}</td>",
                    escape(&format(value, last, *digits)?)
                ));
            }
            html.push_str("</tr>\n");
        }
        Ok(html + "</table>\n\n")
    }

    fn number(&self, count: u32) -> String {
        match self.chapter {
            Some(c) => format!("{c}.{count}"),
            None => count.to_string(),
        }
    }

    fn listing(&mut self, parts: &[&str]) -> Result<String> {
        let [source, caption] = parts else {
            return Err(Error::new("write {{listing path:anchor | caption}}"));
        };
        let (file, anchor) = source
            .rsplit_once(':')
            .ok_or_else(|| Error::new("a listing without an anchor"))?;
        let code = super::fragment(&self.dir().join(file), anchor)?;
        self.listings += 1;
        let number = self.number(self.listings);
        let shown = file.trim_start_matches("../");
        Ok(format!(
            "<p class=\"caption\" id=\"listing-{}\"><b>Listing {number}</b> — {}, \
             <code>{shown}</code></p>\n\n```rust\n{code}```",
            number.replace('.', "-"),
            inline_markdown(caption),
        ))
    }

    fn dir(&self) -> &Path {
        self.path.parent().unwrap_or(self.path)
    }

    /// An image's address from the page in `out/book/`: this run's (`out:name.png`) where the
    /// tour wrote it, the crate's (relative to the page) copied into `out/book/figures/`.
    fn image(&self, source: &str) -> Result<String> {
        if let Some(name) = source.strip_prefix("out:") {
            if !self.out.join(name).exists() {
                return Err(Error::new(format!("this run wrote no {name}")));
            }
            return Ok(format!("../{name}"));
        }
        let from = self.dir().join(source);
        let name = from
            .file_name()
            .ok_or_else(|| Error::new(format!("'{source}' names no file")))?;
        let to: PathBuf = self.out.join("book").join("figures").join(name);
        std::fs::create_dir_all(to.parent().unwrap_or(self.out))
            .and_then(|_| std::fs::copy(&from, &to))
            .map_err(|e| Error::new(format!("{}: {e}", from.display())))?;
        Ok(format!("figures/{}", name.to_string_lossy()))
    }

    fn caption(&mut self, caption: &str) -> (String, String) {
        self.pictures += 1;
        let number = self.number(self.pictures);
        let id = format!("figure-{}", number.replace('.', "-"));
        (
            id,
            format!("<b>Figure {number}</b> — {}", inline_markdown(caption)),
        )
    }

    fn picture(&mut self, parts: &[&str]) -> Result<String> {
        let [sources, caption] = parts else {
            return Err(Error::new("write {{picture path | caption}}"));
        };
        let mut images = String::new();
        for source in sources.split(',').map(str::trim) {
            let src = self.image(source)?;
            images.push_str(&format!(
                "<a href=\"{src}\" title=\"full size\"><img src=\"{src}\" alt=\"{}\"></a>",
                escape(&plain(caption))
            ));
        }
        let (id, caption) = self.caption(caption);
        Ok(format!(
            "<figure class=\"numbered\" id=\"{id}\">{images}<figcaption>{caption}</figcaption></figure>"
        ))
    }

    fn pair(&mut self, name: &str, parts: &[&str]) -> Result<String> {
        let (kind, parts) = match name {
            "flip" => (Kind::Flip, parts),
            "slider" => (Kind::Slider, parts),
            _ => {
                let n: Vec<f32> = parts[0]
                    .split_whitespace()
                    .map(|x| {
                        x.parse()
                            .map_err(|_| Error::new(format!("'{x}' is not a number")))
                    })
                    .collect::<Result<_>>()?;
                let [zoom, x, y] = n[..] else {
                    return Err(Error::new(
                        "write {{zoom SCALE X Y | A = label | B = label | caption}}",
                    ));
                };
                (Kind::Zoom { zoom, x, y }, &parts[1..])
            }
        };
        let [a, b, caption] = parts else {
            return Err(Error::new("two images (path = label) and a caption"));
        };
        let side = |part: &str| -> Result<(String, String)> {
            let (path, label) = part
                .split_once('=')
                .ok_or_else(|| Error::new(format!("'{part}' is not path = label")))?;
            Ok((self.image(path.trim())?, label.trim().to_owned()))
        };
        let (a, b) = (side(a)?, side(b)?);
        let (id, caption) = self.caption(caption);
        Ok(pair_html(&Pair { a, b, kind }, &id, &caption))
    }
}

/// Where the `}}` that closes a directive stands in `s` (the text after its `{{`), past any
/// directives nested in it.
pub fn closing(s: &str) -> Option<usize> {
    let mut depth = 0;
    let bytes = s.as_bytes();
    let mut i = 0;
    while i + 1 < bytes.len() {
        match &bytes[i..i + 2] {
            b"{{" => {
                depth += 1;
                i += 2;
            }
            b"}}" if depth == 0 => return Some(i),
            b"}}" => {
                depth -= 1;
                i += 2;
            }
            _ => i += 1,
        }
    }
    None
}

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

/// A caption's markdown (`code`, *emphasis*, links between pages) as inline HTML.
fn inline_markdown(text: &str) -> String {
    let html = super::markdown_html(text);
    let html = html.trim();
    html.strip_prefix("<p>")
        .and_then(|h| h.strip_suffix("</p>"))
        .unwrap_or(html)
        .to_owned()
}

/// A caption without its markdown, for an image's alternative text.
fn plain(text: &str) -> String {
    text.replace(['`', '*'], "")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
