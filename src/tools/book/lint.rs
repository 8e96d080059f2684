//! What a learner must be able to trust on a lesson page, checked in its markdown: no measured
//! number typed by hand (it comes from `{{fig}}` or `{{table}}`, or is marked `{{const}}`),
//! every "chapter N" a link, the first use of each glossary term a link, no date.

use super::summary;
use crate::chapters::CHAPTERS;
use crate::error::Result;
use std::path::Path;

/// The pages a learner reads as lessons: the introduction and every chapter.
fn is_lesson(file: &str) -> bool {
    file == "introduction.md" || CHAPTERS.iter().any(|c| format!("{}.md", c.name) == file)
}

/// Every problem of the book's lesson pages, each naming its page.
pub fn lint_book(book: &Path) -> Result<Vec<String>> {
    let glossary = std::fs::read_to_string(book.join("glossary.md")).unwrap_or_default();
    let terms = glossary_terms(&glossary);
    let mut problems = Vec::new();
    for (_, file) in summary(book)? {
        if !is_lesson(&file) {
            continue;
        }
        let text = std::fs::read_to_string(book.join(&file)).unwrap_or_default();
        let own = CHAPTERS
            .iter()
            .find(|c| format!("{}.md", c.name) == file)
            .map(|c| c.number);
        for p in lint_page(&text, own, &terms)
            .into_iter()
            .chain(wide_listings(&text, book))
        {
            problems.push(format!("{file}: {p}"));
        }
    }
    Ok(problems)
}

/// The most characters a listing's line may have: the code column's width.
pub const CODE_COLUMN: usize = 100;

/// Listings with a line wider than the code column.
fn wide_listings(text: &str, book: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for rest in text.split("{{listing ").skip(1) {
        let source = rest.split('|').next().unwrap_or("").trim();
        let Some((file, anchor)) = source.rsplit_once(':') else {
            continue;
        };
        let Ok(code) = super::fragment(&book.join(file), anchor) else {
            continue;
        };
        if let Some(line) = code.lines().find(|l| l.chars().count() > CODE_COLUMN) {
            problems.push(format!(
                "{source}: a line of {} characters (at most {CODE_COLUMN}): {}",
                line.chars().count(),
                line.trim()
            ));
        }
    }
    problems
}

/// The glossary's terms, from its headings `## Term {#id}`.
pub fn glossary_terms(glossary: &str) -> Vec<String> {
    glossary
        .lines()
        .filter_map(|l| l.strip_prefix("## "))
        .map(|h| h.split(" {#").next().unwrap_or(h).trim().to_owned())
        .filter(|t| !t.is_empty())
        .collect()
}

/// A page's prose as a reader reads it, each character marked with whether it stands in a
/// link: code, headings and the numbers directives write are left out, captions kept.
fn prose(text: &str) -> Vec<(char, bool)> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced || line.starts_with('#') {
            continue;
        }
        out.extend(line_prose(line));
        out.push(('\n', false));
    }
    // Directives may span lines: join, then strip them.
    strip_directives(out)
}

/// One line without its code spans, its links reduced to their text (marked as linked).
fn line_prose(line: &str) -> Vec<(char, bool)> {
    let chars: Vec<char> = line.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '`' => {
                let close = chars[i + 1..].iter().position(|&c| c == '`');
                i += close.map_or(1, |c| c + 2);
                out.push((' ', false));
            }
            '[' => {
                let rest: String = chars[i..].iter().collect();
                match link_at(&rest) {
                    Some((text, consumed)) => {
                        out.extend(text.chars().map(|c| (c, true)));
                        i += consumed;
                    }
                    None => {
                        out.push(('[', false));
                        i += 1;
                    }
                }
            }
            c => {
                out.push((c, false));
                i += 1;
            }
        }
    }
    out
}

/// `[text](dest)` at the start of `s`: its text and how many characters it spans.
fn link_at(s: &str) -> Option<(String, usize)> {
    let close = s.find("](")?;
    let text = &s[1..close];
    if text.contains('[') || text.contains(']') {
        return None;
    }
    let end = s[close..].find(')')? + close;
    Some((text.to_owned(), s[..=end].chars().count()))
}

/// Directives out of the prose: `fig`, `const` and `table` leave a mark, the others their
/// labels and caption (which are prose the reader reads, links and all).
fn strip_directives(text: Vec<(char, bool)>) -> Vec<(char, bool)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if !starts(&text[i..], "{{") {
            out.push(text[i]);
            i += 1;
            continue;
        }
        let inner: String = text[i + 2..].iter().map(|(c, _)| *c).collect();
        let Some(end) = super::directives::closing(&inner) else {
            break;
        };
        let end = inner[..end].chars().count();
        let body = &text[i + 2..i + 2 + end];
        let name: String = body
            .iter()
            .map(|(c, _)| *c)
            .take_while(|c| !c.is_whitespace())
            .collect();
        if !matches!(name.as_str(), "fig" | "const" | "table") {
            let parts = split_top(body);
            let last = parts.len().saturating_sub(1);
            for (k, part) in parts.into_iter().enumerate().skip(1) {
                let eq = part.iter().position(|(c, _)| *c == '=');
                let words = match (k == last, eq) {
                    (false, Some(e)) => &part[e + 1..],
                    (false, None) => continue,
                    (true, _) => part,
                };
                out.extend(strip_directives(words.to_vec()));
                out.push((' ', false));
            }
        }
        out.push(('§', false));
        i += 2 + end + 2;
    }
    out
}

fn starts(text: &[(char, bool)], s: &str) -> bool {
    text.iter().map(|(c, _)| *c).take(s.len()).eq(s.chars())
}

/// A directive's body split at the `|`s outside nested directives; the first part keeps its
/// name and sources.
fn split_top(body: &[(char, bool)]) -> Vec<&[(char, bool)]> {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    for k in 0..body.len() {
        if starts(&body[k..], "{{") {
            depth += 1;
        } else if starts(&body[k..], "}}") {
            depth -= 1;
        } else if body[k].0 == '|' && depth == 0 {
            parts.push(&body[start..k]);
            start = k + 1;
        }
    }
    parts.push(&body[start..]);
    parts
}

/// The problems of one lesson page: `own` its chapter number, `terms` the glossary's.
pub fn lint_page(text: &str, own: Option<u32>, terms: &[String]) -> Vec<String> {
    let prose = prose(text);
    let chars: Vec<char> = prose.iter().map(|(c, _)| *c).collect();
    let s: String = chars.iter().collect();
    let mut problems = Vec::new();
    for typed in typed_numbers(&chars) {
        problems.push(format!("'{typed}' is typed by hand: use {{{{fig …}}}} (or {{{{const …}}}} if no run measures it)"));
    }
    if let Some(date) = find_date(&chars) {
        problems.push(format!("a date ({date}) on a lesson page"));
    }
    for (i, n) in chapter_mentions(&chars) {
        if !prose[i].1 && own != Some(n) {
            problems.push(format!("'chapter {n}' is not a link to its page"));
        }
    }
    let lower = s.to_lowercase();
    let lower_chars: Vec<char> = lower.chars().collect();
    for term in terms {
        let wanted: Vec<char> = term.to_lowercase().chars().collect();
        if let Some(i) = first_word(&lower_chars, &wanted) {
            if !prose[i].1 {
                problems.push(format!("the first '{term}' does not link to the glossary"));
            }
        }
    }
    problems
}

/// Where `word` (or its plural) first stands as a whole word.
fn first_word(text: &[char], word: &[char]) -> Option<usize> {
    let alnum = |c: Option<&char>| c.is_some_and(|c| c.is_alphanumeric());
    (0..text.len().saturating_sub(word.len() - 1)).find(|&i| {
        if text[i..i + word.len()] != *word || (i > 0 && alnum(text.get(i - 1))) {
            return false;
        }
        let after = i + word.len();
        let after = if text.get(after) == Some(&'s') {
            after + 1
        } else {
            after
        };
        !alnum(text.get(after))
    })
}

/// Each "chapter N" (or "Chapter N", "chapters N"): where it starts and N.
fn chapter_mentions(chars: &[char]) -> Vec<(usize, u32)> {
    let s: String = chars.iter().collect();
    let mut found = Vec::new();
    for (byte, _) in s.match_indices("hapter") {
        let start = s[..byte].chars().count().saturating_sub(1);
        if !matches!(chars.get(start), Some('c' | 'C')) {
            continue;
        }
        let rest = s[byte + 6..].trim_start_matches('s');
        let digits: String = rest
            .strip_prefix(' ')
            .unwrap_or("")
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        if let Ok(n) = digits.parse() {
            found.push((start, n));
        }
    }
    found
}

/// Numbers that look measured: with a decimal point, or followed by a unit.
fn typed_numbers(chars: &[char]) -> Vec<String> {
    const UNITS: [&str; 14] = [
        "°", "%", "‰", "×", " ×", " ms", " ns", " s ", " s.", " s,", " Mrays", " MB", " GB", " KB",
    ];
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_ascii_digit()
            || (i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '.'))
        {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.' || chars[j] == ',') {
            j += 1;
        }
        let number: String = chars[i..j].iter().collect::<String>();
        let number = number.trim_end_matches(['.', ',']);
        let before: String = chars[i.saturating_sub(8)..i].iter().collect();
        let reference = before.ends_with("Figure ") || before.ends_with("Listing ");
        let version = number.matches('.').count() > 1;
        let decimal = number.contains('.') && !reference && !version;
        let after: String = chars[i + number.chars().count()..].iter().take(7).collect();
        let unit = UNITS.iter().find(|u| after.starts_with(**u));
        if decimal || unit.is_some() {
            found.push(format!("{number}{}", unit.map_or("", |u| u.trim_end())));
        }
        i = j;
    }
    found
}

/// A date written as 2026-12-18.
fn find_date(chars: &[char]) -> Option<String> {
    let digit = |i: usize| chars.get(i).is_some_and(|c| c.is_ascii_digit());
    (0..chars.len()).find_map(|i| {
        let shape = (0..10).all(|k| {
            if k == 4 || k == 7 {
                chars.get(i + k) == Some(&'-')
            } else {
                digit(i + k)
            }
        });
        shape.then(|| chars[i..i + 10].iter().collect())
    })
}
