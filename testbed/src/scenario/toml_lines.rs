//! Where a key sits in a scenario file, for errors found after parsing (an FMU variable
//! the archive does not have, an archive that is not there): the key's line and a caret
//! under it, as the TOML parser shows a syntax error.
//!
//! The scan follows `[table]` headers and `key = value` lines, bare or quoted keys (the
//! scenario format has no arrays of tables and no dotted keys).

use crate::error::TestbedError;
use std::path::Path;

/// The 1-based line of `key` in `[table]` (`""`: the top level) of `text`, and the
/// key's column range on it.
pub fn key_line(text: &str, table: &str, key: &str) -> Option<(usize, std::ops::Range<usize>)> {
    let mut current = String::new();
    for (n, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix('[') {
            if let Some(end) = rest.find(']') {
                current = rest[..end].trim().to_string();
            }
            continue;
        }
        if current != table {
            continue;
        }
        let Some(eq) = t.find('=') else { continue };
        let written = t[..eq].trim_end();
        let bare = written.trim_matches(|c| c == '"' || c == '\'');
        if bare == key {
            let start = line.len() - t.len();
            return Some((n + 1, start..start + written.len()));
        }
    }
    None
}

/// `message` at `key` of `[table]` in the scenario file `path` holding `text`: a
/// [`TestbedError::ScenarioAt`] whose message ends with the line and a caret under the
/// key (a [`TestbedError::Scenario`] when the key is not in the file).
pub fn at_key(path: &Path, text: &str, table: &str, key: &str, message: &str) -> TestbedError {
    let Some((n, cols)) = key_line(text, table, key) else {
        return TestbedError::Scenario {
            path: path.to_path_buf(),
            message: message.to_string(),
        };
    };
    let line = text.lines().nth(n - 1).unwrap_or_default();
    let w = n.to_string().len();
    TestbedError::ScenarioAt {
        path: path.to_path_buf(),
        line: n,
        message: format!(
            "{message}\n{:w$} |\n{n} | {line}\n{:w$} | {}{}",
            "",
            "",
            " ".repeat(cols.start),
            "^".repeat(cols.len().max(1)),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\nload_mass = 1.0\n\n[driver]\nkind = \"fmu\"\n\
                        archive = \"a.fmu\"\n\n[driver.parameters]\n\"recruitment.mod\" = 1\n";

    #[test]
    fn keys_are_found_in_their_own_table_only() {
        assert_eq!(key_line(TEXT, "", "load_mass"), Some((2, 0..9)));
        assert_eq!(key_line(TEXT, "driver", "archive"), Some((6, 0..7)));
        assert_eq!(
            key_line(TEXT, "driver.parameters", "recruitment.mod"),
            Some((9, 0..17))
        );
        assert_eq!(key_line(TEXT, "", "archive"), None);
    }

    #[test]
    fn the_caret_sits_under_the_key() {
        let e = at_key(
            "s.toml".as_ref(),
            TEXT,
            "driver.parameters",
            "recruitment.mod",
            "no",
        );
        assert_eq!(
            e.to_string(),
            "scenario s.toml:9: no\n  |\n9 | \"recruitment.mod\" = 1\n  | ^^^^^^^^^^^^^^^^^"
        );
    }
}
