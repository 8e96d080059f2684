//! The book as a learner gets it from the tour: run at a small size, every page is built from
//! that run (its numbers follow the run's JSON), every link between pages and every anchor
//! resolves in the HTML, previous and next lead through the contents, and every *Try it*
//! command of every page runs.

use smoothray::chapters::CHAPTERS;
use smoothray::tools::book::{book_dir, format_figure, html_name, run_figures, summary};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The small size the suite runs the tour and the pages' commands at.
const SIZE: [&str; 4] = ["--width", "96", "--height", "72"];

/// The tour's folder, after one tour at the small size (run once for every test here).
fn tour() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        // One folder per process: a runner that starts each test in a process of its own
        // (cargo nextest) would otherwise have two tours clear and write one folder at once.
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("lessons_tour_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("tour.png");
        let o = Command::new(env!("CARGO_BIN_EXE_tour"))
            .args(SIZE)
            .args(["--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        dir
    })
}

fn page(name: &str) -> String {
    std::fs::read_to_string(tour().join("book").join(name)).unwrap()
}

/// Every page is built, and the numbers on it are this run's: the resolution chapter 5 states
/// is the small one, and each figure its page asks for is the JSON's, formatted.
#[test]
fn the_pages_numbers_are_this_runs() {
    let pages = summary(&book_dir()).unwrap();
    for (_, file) in &pages {
        assert!(
            tour().join("book").join(html_name(file)).exists(),
            "{file} not built"
        );
    }
    let figures = run_figures(tour());
    let mut checked = 0;
    for c in CHAPTERS {
        let text = std::fs::read_to_string(book_dir().join(format!("{}.md", c.name))).unwrap();
        let html = page(&format!("{}.html", c.name));
        assert!(
            !html.contains("{{"),
            "{}: a directive left unexpanded",
            c.name
        );
        for key in text
            .split("{{fig ")
            .skip(1)
            .filter_map(|r| r.split_once("}}"))
        {
            let (key, digits) = smoothray::tools::book::lookup_key(key.0.trim());
            let (value, field) = figures.lookup(key).unwrap();
            let shown = format_figure(value, &field, digits)
                .unwrap()
                .replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;");
            assert!(
                html.contains(&shown),
                "{}: {key} is {shown} in this run",
                c.name
            );
            checked += 1;
        }
    }
    assert!(checked >= 50, "only {checked} numbers come from the run");
    let (width, _) = figures.lookup("ch05.width").unwrap();
    assert_eq!(width, 96, "chapter 5 measured at the tour's size");
}

/// Every link in the HTML to another page, and every `#anchor`, names something that exists;
/// each page has previous and next links that follow the contents, and marks itself in the
/// sidebar.
#[test]
fn every_link_between_pages_resolves_and_the_pager_follows_the_contents() {
    let pages = summary(&book_dir()).unwrap();
    let names: Vec<String> = pages.iter().map(|(_, f)| html_name(f)).collect();
    let mut problems = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let html = page(name);
        for href in html
            .split("href=\"")
            .skip(1)
            .filter_map(|r| r.split_once('"'))
        {
            let href = href.0;
            if href.contains("://") || href.starts_with("../") || href.starts_with("figures/") {
                continue;
            }
            let (file, anchor) = href.split_once('#').unwrap_or((href, ""));
            let target = if file.is_empty() { name.as_str() } else { file };
            if !names.iter().any(|n| n == target) {
                problems.push(format!("{name}: {href} is not a page"));
                continue;
            }
            if !anchor.is_empty() && !page(target).contains(&format!("id=\"{anchor}\"")) {
                problems.push(format!("{name}: {href} names no anchor there"));
            }
        }
        let rel = |r: &str| {
            html.split(&format!("rel=\"{r}\" href=\""))
                .nth(1)
                .and_then(|s| s.split_once('"'))
                .map(|s| s.0.to_owned())
        };
        assert_eq!(
            rel("prev"),
            i.checked_sub(1).map(|j| names[j].clone()),
            "{name}"
        );
        assert_eq!(rel("next"), names.get(i + 1).cloned(), "{name}");
        assert!(
            html.contains(&format!("href=\"{name}\" aria-current=\"page\"")),
            "{name} does not mark itself in the sidebar"
        );
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// The `cargo run --release --bin NAME -- FLAGS` lines of a page's *Try it* block.
fn try_it_commands(text: &str) -> Vec<(String, Vec<String>)> {
    let Some(block) = text.split("## Try it").nth(1) else {
        return Vec::new();
    };
    let code = block.split("```").nth(1).unwrap_or("");
    code.lines()
        .filter_map(|l| {
            l.split('#')
                .next()?
                .trim()
                .strip_prefix("cargo run --release --bin ")
        })
        .map(|rest| {
            let mut words = rest.split_whitespace();
            let bin = words.next().unwrap_or("").to_owned();
            let flags = words.filter(|w| *w != "--").map(str::to_owned).collect();
            (bin, flags)
        })
        .collect()
}

/// The binary a page's command names, as cargo built it for the suite.
fn binary(name: &str) -> Option<PathBuf> {
    let tour = PathBuf::from(env!("CARGO_BIN_EXE_tour"));
    let path = tour.with_file_name(name);
    path.exists().then_some(path)
}

/// Every *Try it* command of the pages from `first` to `last` (the contents' order) runs and
/// exits 0 at the small size. A chapter's bare command is the lessons' tour's own run, which
/// `tour()` already checked: it is not run twice.
fn try_it_commands_run(first: usize, last: usize) -> usize {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("try_it");
    std::fs::create_dir_all(&dir).unwrap();
    let mut ran = 0;
    let pages = summary(&book_dir()).unwrap();
    for (_, file) in &pages[first..=last.min(pages.len() - 1)] {
        let text = std::fs::read_to_string(book_dir().join(file)).unwrap();
        for (i, (bin, mut flags)) in try_it_commands(&text).into_iter().enumerate() {
            let path = binary(&bin).unwrap_or_else(|| panic!("{file}: no binary {bin}"));
            if flags.is_empty() && CHAPTERS.iter().any(|c| c.name == bin) {
                assert!(tour().join(format!("{bin}.json")).exists(), "{file}: {bin}");
                ran += 1;
                continue;
            }
            for (flag, value) in SIZE.chunks(2).map(|p| (p[0], p[1])) {
                if !flags.iter().any(|f| f == flag) {
                    flags.extend([flag.to_owned(), value.to_owned()]);
                }
            }
            if !flags.iter().any(|f| f == "--out") {
                let out = dir.join(format!("{}_{i}.png", file.trim_end_matches(".md")));
                flags.extend(["--out".to_owned(), out.display().to_string()]);
            }
            let o = Command::new(&path).args(&flags).output().unwrap();
            assert!(
                o.status.success(),
                "{file}: `{bin} {}` exited {:?}: {}",
                flags.join(" "),
                o.status.code(),
                String::from_utf8_lossy(&o.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            );
            ran += 1;
        }
    }
    ran
}

/// The first half of the book's *Try it* commands (two tests, so the suite's two threads share
/// them).
#[test]
fn every_try_it_command_runs_up_to_chapter_7() {
    let ran = try_it_commands_run(0, chapter_page(7));
    assert!(ran >= 7, "only {ran} commands");
}

#[test]
fn every_try_it_command_runs_from_chapter_8() {
    let ran = try_it_commands_run(chapter_page(7) + 1, usize::MAX);
    assert!(ran >= 4, "only {ran} commands");
}

/// Where chapter `n`'s page stands in the contents.
fn chapter_page(n: usize) -> usize {
    let name = format!("{}.md", CHAPTERS[n - 1].name);
    summary(&book_dir())
        .unwrap()
        .iter()
        .position(|(_, f)| *f == name)
        .unwrap_or_else(|| panic!("{name} is not in the contents"))
}
