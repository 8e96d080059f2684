//! A page's measured numbers come from the run that built it: `{{fig ch06.acne[offset=naive,
//! translation=1e5,shading=smooth].acne_pixels}}` names a value in `out/ch06_reflective.json`,
//! and the book writes it with its unit. A key that names nothing is an error, not a gap.

use crate::error::{Error, Result};
use serde_json::Value;

/// This run's figures, by the short name a page uses: `ch05` for `out/ch05_smooth_shading.json`,
/// `goldens` for the goldens' tolerances.
pub struct Figures {
    /// (short name, that chapter's JSON).
    pub sources: Vec<(String, Value)>,
}

impl Figures {
    /// The value a key names, and the name of its last field (which says its unit).
    pub fn lookup(&self, key: &str) -> Result<(&Value, String)> {
        let (source, path) = key.split_once('.').ok_or_else(|| {
            Error::new(format!("'{key}': no chapter (write ch05.smooth_mean_deg)"))
        })?;
        let mut value = self
            .sources
            .iter()
            .find(|(name, _)| name == source)
            .map(|(_, v)| v)
            .ok_or_else(|| {
                Error::new(format!("'{key}': no figures named '{source}' in this run"))
            })?;
        let mut last = String::new();
        for step in steps(path) {
            let (field, selector) = match step.split_once('[') {
                Some((f, s)) => (f, Some(s.trim_end_matches(']'))),
                None => (step, None),
            };
            value = value
                .get(field)
                .ok_or_else(|| Error::new(format!("'{key}': no field '{field}'")))?;
            last = field.to_owned();
            if let Some(selector) = selector {
                let rows = select(value, selector, key)?;
                let [row] = rows.as_slice() else {
                    return Err(Error::new(format!(
                        "'{key}': [{selector}] matches {} rows, not one",
                        rows.len()
                    )));
                };
                value = row;
            }
        }
        Ok((value, last))
    }

    /// The rows of a list a key names, each filtered by its `[field=value]` selector, for a table.
    pub fn rows(&self, key: &str) -> Result<Vec<&Value>> {
        let (head, selector) = match key.rsplit_once('[') {
            Some((h, s)) if s.ends_with(']') && !s.contains('.') => (h, Some(&s[..s.len() - 1])),
            _ => (key, None),
        };
        let (list, _) = self.lookup(head)?;
        let rows = match selector {
            Some(s) => select(list, s, key)?,
            None => list
                .as_array()
                .ok_or_else(|| Error::new(format!("'{key}': not a list")))?
                .iter()
                .collect(),
        };
        if rows.is_empty() {
            return Err(Error::new(format!("'{key}': no rows")));
        }
        Ok(rows)
    }
}

/// The path's fields, split at dots outside selectors (`1e5` and `0.5` may stand in them).
fn steps(path: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, c) in path.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            '.' if depth == 0 => {
                out.push(&path[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&path[start..]);
    out
}

/// The rows of `list` that match `selector`: an index (`2`) or `field=value` pairs.
fn select<'a>(list: &'a Value, selector: &str, key: &str) -> Result<Vec<&'a Value>> {
    let rows = list
        .as_array()
        .ok_or_else(|| Error::new(format!("'{key}': [{selector}] on something not a list")))?;
    if let Ok(i) = selector.trim().parse::<usize>() {
        return rows
            .get(i)
            .map(|r| vec![r])
            .ok_or_else(|| Error::new(format!("'{key}': no row {i} of {}", rows.len())));
    }
    let mut wanted = Vec::new();
    for pair in selector.split(',') {
        let (field, value) = pair
            .split_once('=')
            .ok_or_else(|| Error::new(format!("'{key}': '{pair}' is not field=value")))?;
        wanted.push((field.trim(), value.trim()));
    }
    Ok(rows
        .iter()
        .filter(|row| {
            wanted
                .iter()
                .all(|(f, v)| row.get(*f).is_some_and(|x| matches(x, v)))
        })
        .collect())
}

/// Whether a JSON value is the one a selector writes: numbers by value (`1e5` is 100000),
/// text as written, `null` for null.
fn matches(value: &Value, written: &str) -> bool {
    match value {
        Value::Number(n) => match (n.as_f64(), written.parse::<f64>()) {
            (Some(a), Ok(b)) => (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0),
            _ => false,
        },
        Value::String(s) => s == written,
        Value::Bool(b) => b.to_string() == written,
        Value::Null => written == "null",
        _ => false,
    }
}

/// A value as a reader reads it, with the unit its field's name gives (`_deg` degrees, `_ms`
/// milliseconds, a ratio ×), to `digits` decimals where asked.
pub fn format(value: &Value, field: &str, digits: Option<usize>) -> Result<String> {
    let x = match value {
        Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
        Value::String(s) => return Ok(s.clone()),
        Value::Bool(b) => return Ok(if *b { "yes" } else { "no" }.into()),
        Value::Null => return Ok("—".into()),
        _ => {
            return Err(Error::new(format!(
                "'{field}' is a list or a table, not a number"
            )))
        }
    };
    let integer = value.as_i64().is_some() || value.as_u64().is_some();
    let fixed = |default: usize| match (digits, integer) {
        (None, true) => format!("{x:.0}"),
        (d, _) => format!("{x:.*}", d.unwrap_or(default)),
    };
    let unit = |suffix: &str| field.ends_with(suffix);
    Ok(
        if unit("_deg") || field.contains("_deg_") || field == "deg" {
            format!("{}°", fixed(2))
        } else if unit("_percent") {
            format!("{}%", fixed(1))
        } else if unit("_per_mille") {
            format!("{}‰", fixed(1))
        } else if unit("_ms") {
            format!("{} ms", fixed(1))
        } else if unit("_mrays_per_s") {
            format!("{} Mrays/s", fixed(2))
        } else if unit("ns_per_ray") || unit("ns_per_normal") || unit("_ns") {
            format!("{} ns", fixed(0))
        } else if unit("_bytes") {
            format!("{:.*} MB", digits.unwrap_or(1), x / 1e6)
        } else if field.contains("ratio") || field.contains("speedup") {
            format!("{}×", fixed(2))
        } else if unit("_s") || unit("seconds") {
            format!("{} s", fixed(1))
        } else if integer || digits.is_some() {
            fixed(0)
        } else {
            significant(x, 4)
        },
    )
}

/// `x` to `n` significant digits, without trailing zeros: 0.99900 is 0.999, 52.537 is 52.54.
fn significant(x: f64, n: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (n - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.decimals$}");
    match text.contains('.') {
        true => text.trim_end_matches('0').trim_end_matches('.').to_owned(),
        false => text,
    }
}

/// A key and the decimals asked for after its last colon: `ch05.smooth_p95_deg:1`.
pub fn split_digits(key: &str) -> (&str, Option<usize>) {
    match key.rsplit_once(':') {
        Some((k, d)) if d.parse::<usize>().is_ok() && !d.is_empty() => (k, d.parse().ok()),
        _ => (key, None),
    }
}
