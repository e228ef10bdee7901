//! "Did you mean": the known names closest to a misspelt one (a scenario's FMU variable,
//! a scenario name given to `run`), by edit distance with adjacent transpositions (the
//! optimal string alignment distance), so that `recruitment.mod` finds
//! `recruitment.mode` and `ch2_lift_4.54kg_rv` finds `ch2_lift_4.54kg_vr`.

/// Up to `n` of `known` within a third of `name`'s length (at least 2 edits) of `name`,
/// those at the smallest distance only (in `known`'s order); none when `name` is itself
/// known.
pub fn close_names<'a, I>(name: &str, known: I, n: usize) -> Vec<String>
where
    I: IntoIterator<Item = &'a str>,
{
    let limit = (name.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, usize, &str)> = Vec::new();
    for (i, k) in known.into_iter().enumerate() {
        if k == name {
            return Vec::new();
        }
        let d = edit_distance(name, k);
        if d <= limit && !scored.iter().any(|(_, _, s)| *s == k) {
            scored.push((d, i, k));
        }
    }
    scored.sort();
    let best = scored.first().map_or(0, |s| s.0);
    scored
        .into_iter()
        .take_while(|s| s.0 == best)
        .take(n)
        .map(|(_, _, k)| k.to_string())
        .collect()
}

/// The hint `close_names` gives, as a message ends: ` (did you mean `a` or `b`?)`, or
/// nothing.
pub fn did_you_mean(close: &[String]) -> String {
    if close.is_empty() {
        return String::new();
    }
    let quoted: Vec<String> = close.iter().map(|c| format!("`{c}`")).collect();
    format!(" (did you mean {}?)", quoted.join(" or "))
}

/// Edits (insert, delete, substitute, swap two adjacent characters) from `a` to `b`.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_letter_and_a_swapped_pair_find_the_known_name() {
        let vars = ["recruitment.level", "recruitment.mode", "controller.mode"];
        assert_eq!(
            close_names("recruitment.mod", vars, 3),
            ["recruitment.mode"]
        );
        let names = ["ch2_lift_4.54kg_sem", "ch2_lift_4.54kg_vr", "ch3_step_pi"];
        assert_eq!(
            close_names("ch2_lift_4.54kg_rv", names, 3),
            ["ch2_lift_4.54kg_vr"]
        );
        assert_eq!(
            did_you_mean(&close_names("ch2_lift_4.54kg_rv", names, 3)),
            " (did you mean `ch2_lift_4.54kg_vr`?)"
        );
    }

    #[test]
    fn a_known_or_a_far_name_gets_no_suggestion() {
        assert!(close_names("controller.mode", ["controller.mode"], 3).is_empty());
        assert!(close_names("xyz", ["recruitment.mode"], 3).is_empty());
        assert_eq!(did_you_mean(&[]), "");
    }
}
