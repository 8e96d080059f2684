//! The book as HTML: `book/src/*.md` (mdBook's layout) rendered into `out/book/`, in
//! `SUMMARY.md`'s order, with previous and next links and a contents sidebar. Each page's
//! directives (`directives`: this run's numbers and tables, numbered listings from the source
//! by anchor, numbered figures) are met from the tour's `out/<chapter>.json` and images; one
//! that cannot be met is an error, not a gap.

mod directives;
pub mod lint;
mod lookup;
mod widgets;

pub use directives::Page;
pub use lookup::{format as format_figure, split_digits as lookup_key, Figures};

use crate::chapters::CHAPTERS;
use crate::error::{Error, Result};
use crate::io::files::write_atomic;
use pulldown_cmark::{html, Options, Parser};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The book's source folder in the crate.
pub fn book_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("book")
        .join("src")
}

/// The lines of `source` between its `ANCHOR` and `ANCHOR_END` comments for `anchor`, with
/// their common indentation removed, and without the ray-path recorder's marks (instrumentation
/// for the suite, not part of the idea the page shows).
pub fn fragment(source: &Path, anchor: &str) -> Result<String> {
    let text = std::fs::read_to_string(source)
        .map_err(|e| Error::new(format!("{}: cannot read: {e}", source.display())))?;
    let lines: Vec<&str> = text.lines().collect();
    let at = |marker: &str| {
        let wanted = format!("// {marker}: {anchor}");
        lines.iter().position(|l| l.trim() == wanted)
    };
    let (Some(start), Some(end)) = (at("ANCHOR"), at("ANCHOR_END")) else {
        return Err(Error::new(format!(
            "{}: no anchor '{anchor}' (// ANCHOR: and // ANCHOR_END:)",
            source.display()
        )));
    };
    let body: Vec<&str> = lines[start + 1..end.max(start + 1)]
        .iter()
        .copied()
        .filter(|l| l.trim() != RAY_PATH_MARK)
        .collect();
    let indent = body
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    Ok(body
        .iter()
        .map(|l| l.get(indent..).unwrap_or("").to_owned() + "\n")
        .collect())
}

/// The line that opens every function the ray-path recorder sees (`crate::ray_path`).
const RAY_PATH_MARK: &str = "crate::ray_path!();";

/// An entry of `SUMMARY.md`: a part's heading or a page.
#[derive(Clone, Debug, PartialEq)]
pub enum Entry {
    /// `# The tutorial`: the heading of the pages below it.
    Part(String),
    /// `- [title](file.md)`.
    Page {
        /// The title as the contents list gives it.
        title: String,
        /// The markdown file, relative to the book's folder.
        file: String,
    },
}

/// `SUMMARY.md`'s entries in order: part headings and pages.
pub fn contents(book: &Path) -> Result<Vec<Entry>> {
    let path = book.join("SUMMARY.md");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Error::new(format!("{}: cannot read: {e}", path.display())))?;
    Ok(text
        .lines()
        .filter_map(|l| {
            if let Some(part) = l.strip_prefix("# ") {
                return (part.trim() != "Summary").then(|| Entry::Part(part.trim().to_owned()));
            }
            let (title, rest) = l.split_once("](")?;
            Some(Entry::Page {
                title: title.trim_start_matches(['-', ' ', '[']).to_owned(),
                file: rest.split_once(')')?.0.to_owned(),
            })
        })
        .collect())
}

/// The pages `SUMMARY.md` lists, in order, as (title, file name).
pub fn summary(book: &Path) -> Result<Vec<(String, String)>> {
    Ok(contents(book)?
        .into_iter()
        .filter_map(|e| match e {
            Entry::Page { title, file } => Some((title, file)),
            Entry::Part(_) => None,
        })
        .collect())
}

/// A page's file in `out/book/`: `introduction.md` is `index.html`, the others keep their stem.
pub fn html_name(file: &str) -> String {
    match file.trim_end_matches(".md") {
        "introduction" => "index.html".to_owned(),
        stem => format!("{stem}.html"),
    }
}

/// This run's figures: every chapter's `out/<chapter>.json` as `chNN`, and the goldens'
/// tolerances as `goldens.<golden>.min_ssim` (…`max_rms`, `max_changed_percent`,
/// `max_flip_mean`), which a page quotes from the code rather than by hand.
pub fn run_figures(out: &Path) -> Figures {
    let mut sources = Vec::new();
    let mut goldens = serde_json::Map::new();
    for chapter in CHAPTERS {
        let json = std::fs::read_to_string(out.join(format!("{}.json", chapter.name)));
        if let Some(v) = json.ok().and_then(|j| serde_json::from_str(&j).ok()) {
            sources.push((chapter.name[..4].to_owned(), v));
        }
        for g in chapter.goldens {
            let t = &g.tolerance;
            goldens.insert(
                g.name.to_owned(),
                serde_json::json!({
                    "min_ssim": t.min_ssim, "max_rms": t.max_rms,
                    "max_changed_percent": t.max_changed_fraction * 100.0,
                    "max_flip_mean": t.max_flip_mean,
                }),
            );
        }
    }
    sources.push(("goldens".to_owned(), Value::Object(goldens)));
    Figures { sources }
}

/// Writes the book's pages as HTML into `out/book/` (`out` being the tour's folder, where each
/// chapter's `<name>.json` is read from), `index.html` first; returns the pages written. A
/// page's directives (`directives`) are met from this run, or the build fails naming them.
pub fn write_book(book: &Path, out: &Path) -> Result<Vec<PathBuf>> {
    let entries = contents(book)?;
    let pages = summary(book)?;
    let figures = run_figures(out);
    let dir = out.join("book");
    let mut written = Vec::new();
    for (i, (title, file)) in pages.iter().enumerate() {
        let path = book.join(file);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| Error::new(format!("{}: cannot read: {e}", path.display())))?;
        let stem = file.trim_end_matches(".md");
        let chapter = CHAPTERS.iter().find(|c| c.name == stem);
        let mut page = Page::new(&path, chapter.map(|c| c.number), &figures, out);
        let markdown = page.expand(&text)?;
        let mut body = markdown_html(&markdown);
        if let Some(c) = chapter {
            // Before the exercise, which ends the page.
            let at = body.find("<h2 id=\"exercise\"").unwrap_or(body.len());
            body.insert_str(
                at,
                &format!(
                    "<p class=\"goldens\">This chapter's golden images are checked against \
                     this run in <a href=\"../report.html#{}\">the report</a>.</p>\n",
                    c.name
                ),
            );
        }
        let pager = pager(&pages, i);
        let html = format!(
            "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
             <title>{} — smoothray</title><style>{STYLE}{}</style></head>\n<body>\
             {}\n<main>{pager}\n{body}{pager}</main><script>{}</script></body></html>\n",
            escape(title),
            widgets::STYLE,
            navigation(&entries, file),
            widgets::SCRIPT
        );
        let target = dir.join(html_name(file));
        write_atomic(&target, html.as_bytes())?;
        written.push(target);
    }
    Ok(written)
}

/// The contents as a sidebar that stays on screen: the parts' headings, each page once, the
/// current one marked.
fn navigation(entries: &[Entry], current: &str) -> String {
    let mut html = String::from("<nav><ul>");
    for entry in entries {
        match entry {
            Entry::Part(part) => html.push_str(&format!("</ul><h4>{}</h4><ul>", escape(part))),
            Entry::Page { title, file } => {
                let mark = if file == current {
                    " aria-current=\"page\""
                } else {
                    ""
                };
                html.push_str(&format!(
                    "<li><a href=\"{}\"{mark}>{}</a></li>",
                    html_name(file),
                    escape(title)
                ));
            }
        }
    }
    html + "</ul></nav>"
}

/// Previous and next page, as a book has them.
fn pager(pages: &[(String, String)], i: usize) -> String {
    let link = |rel: &str, j: Option<usize>, arrow: (&str, &str)| match j.and_then(|j| pages.get(j))
    {
        Some((title, file)) => format!(
            "<a rel=\"{rel}\" href=\"{}\">{}{}{}</a>",
            html_name(file),
            arrow.0,
            escape(title),
            arrow.1
        ),
        None => "<span></span>".to_owned(),
    };
    format!(
        "<div class=\"pager\">{}{}</div>",
        link("prev", i.checked_sub(1), ("← ", "")),
        link("next", Some(i + 1), ("", " →"))
    )
}

/// A page's markdown as HTML: links between pages point at their HTML files, and every
/// heading has an id (mdBook's: lower case, words joined by `-`) that links can name.
pub fn markdown_html(markdown: &str) -> String {
    use pulldown_cmark::{CowStr, Event, Tag, TagEnd};
    let options = Options::ENABLE_TABLES | Options::ENABLE_HEADING_ATTRIBUTES;
    let mut events: Vec<Event> = Vec::new();
    let mut heading: Option<usize> = None;
    for event in Parser::new_ext(markdown, options) {
        match event {
            Event::Start(Tag::Link {
                link_type,
                dest_url,
                title,
                id,
            }) => {
                let dest = page_link(&dest_url).map(CowStr::from).unwrap_or(dest_url);
                events.push(Event::Start(Tag::Link {
                    link_type,
                    dest_url: dest,
                    title,
                    id,
                }));
            }
            Event::Start(Tag::Heading { .. }) => {
                heading = Some(events.len());
                events.push(event);
            }
            Event::End(TagEnd::Heading(_)) => {
                if let Some(at) = heading.take() {
                    let text: String = events[at..]
                        .iter()
                        .filter_map(|e| match e {
                            Event::Text(t) | Event::Code(t) => Some(t.as_ref()),
                            _ => None,
                        })
                        .collect();
                    if let Event::Start(Tag::Heading { id, .. }) = &mut events[at] {
                        id.get_or_insert_with(|| slug(&text).into());
                    }
                }
                events.push(event);
            }
            e => events.push(e),
        }
    }
    let mut body = String::new();
    html::push_html(&mut body, events.into_iter());
    body
}

/// A link to another page's markdown (`ch05_smooth_shading.md#try-it`) as its HTML file.
fn page_link(dest: &str) -> Option<String> {
    if dest.contains("://") || dest.contains('/') {
        return None;
    }
    let (file, anchor) = dest.split_once('#').unwrap_or((dest, ""));
    let file = file.strip_suffix(".md")?;
    let html = html_name(&format!("{file}.md"));
    Some(match anchor {
        "" => html,
        a => format!("{html}#{a}"),
    })
}

/// A heading's anchor as mdBook makes it: lower case, spaces to `-`, punctuation dropped.
pub fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The pages' style: a sidebar that stays on screen, a column to read, code and tables that
/// scroll, pixels as pixels.
const STYLE: &str = "body{margin:0;display:flex;font:16px/1.55 sans-serif;color:#222}\
nav{flex:0 0 15em;padding:1em;background:#f4f4f4;position:sticky;top:0;height:100vh;\
box-sizing:border-box;overflow-y:auto;font-size:.92em}nav ul{list-style:none;padding-left:0;margin:0}\
nav li{margin:.25em 0}nav h4{margin:1em 0 .3em;color:#666;font-size:.9em;text-transform:uppercase}\
nav a{color:#225;text-decoration:none}nav a[aria-current]{font-weight:bold;color:#000;\
border-left:3px solid #36c;padding-left:.4em}main{max-width:56em;padding:1em 2em;min-width:0}\
pre{background:#f6f6f6;padding:.6em;overflow-x:auto;font-size:.84em}\
img{max-width:100%;image-rendering:pixelated}table{border-collapse:collapse;margin:.6em 0}\
td,th{border:1px solid #ddd;padding:.2em .5em;text-align:left}.caption{margin:1.2em 0 .2em}\
.pager{display:flex;justify-content:space-between;gap:1em;margin:.6em 0;font-size:.92em}\
.goldens{color:#555;font-size:.9em;margin-top:2em}";
