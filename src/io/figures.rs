//! A chapter's figures: printed as a short table for people, or as one JSON object.

use serde::Serialize;
use serde_json::{Map, Value};

/// Named figures in insertion order.
#[derive(Debug, Default, Clone)]
pub struct Figures {
    map: Map<String, Value>,
    /// Keys shown to people as prepared text (a table) instead of their raw value.
    tables: Vec<(String, String)>,
}

impl Figures {
    /// Figures for `chapter`.
    pub fn new(chapter: &str) -> Self {
        let mut f = Figures::default();
        f.set("chapter", chapter);
        f
    }

    /// Sets `key` (keys are stable: other tools read them).
    pub fn set(&mut self, key: &str, value: impl Serialize) -> &mut Self {
        let v = serde_json::to_value(value).unwrap_or(Value::Null);
        self.map.insert(key.to_string(), v);
        self
    }

    /// Sets `key` to `value` in JSON, shown to people as `text` (e.g. a table of rows).
    pub fn set_with_table(&mut self, key: &str, value: impl Serialize, text: String) -> &mut Self {
        self.set(key, value);
        self.tables.retain(|(k, _)| k != key);
        self.tables.push((key.to_string(), text));
        self
    }

    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.map.get(key)
    }

    /// The figures as one JSON object.
    pub fn to_json(&self) -> Value {
        Value::Object(self.map.clone())
    }

    /// The human table: one `key  value` line per figure, numbers rounded for reading.
    pub fn to_table(&self) -> String {
        let width = self.map.keys().map(String::len).max().unwrap_or(0);
        let mut out = String::new();
        for (k, v) in &self.map {
            match self.tables.iter().find(|(t, _)| t == k) {
                Some((_, text)) => out.push_str(&format!("{k}:\n{text}")),
                None => out.push_str(&format!("{k:<width$}  {}\n", readable(v))),
            }
        }
        out
    }

    /// Prints JSON (`json = true`) or the table to stdout.
    pub fn print(&self, json: bool) {
        if json {
            println!(
                "{}",
                serde_json::to_string_pretty(&self.to_json()).unwrap_or_default()
            );
        } else {
            print!("{}", self.to_table());
        }
    }
}

/// A value for the table: floats to 4 significant digits, arrays and objects inline.
fn readable(v: &Value) -> String {
    match v {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
                format!("{x:.3e}")
            } else {
                format!("{}", (x * 1e4).round() / 1e4)
            }
        }
        Value::String(s) => s.clone(),
        Value::Array(a) => format!(
            "[{}]",
            a.iter().map(readable).collect::<Vec<_>>().join(", ")
        ),
        Value::Object(o) => o
            .iter()
            .map(|(k, v)| format!("{k}={}", readable(v)))
            .collect::<Vec<_>>()
            .join(" "),
        other => other.to_string(),
    }
}
