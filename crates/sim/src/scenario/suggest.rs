//! "Did you mean …?" for misspelled keys and names: the known word nearest to the one
//! written, by edit distance.

/// The optimal-string-alignment distance between `a` and `b`: insertions, deletions,
/// substitutions and transpositions of adjacent characters, each costing 1 (so
/// `alpah` is 1 from `alpha`), compared without regard to ASCII case.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().map(|c| c.to_ascii_lowercase()).collect();
    let b: Vec<char> = b.chars().map(|c| c.to_ascii_lowercase()).collect();
    let width = b.len() + 1;
    // Three rows of the dynamic-programming table: two back, one back, this one.
    let mut rows = vec![vec![0usize; width]; 3];
    for (j, cell) in rows[1].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        let (back2, rest) = rows.split_at_mut(1);
        let (back1, current) = rest.split_at_mut(1);
        let (back2, back1, current) = (&back2[0], &back1[0], &mut current[0]);
        current[0] = i;
        for j in 1..width {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (back1[j] + 1)
                .min(current[j - 1] + 1)
                .min(back1[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(back2[j - 2] + 1);
            }
            current[j] = d;
        }
        rows.rotate_left(1);
    }
    rows[1][width - 1]
}

/// The candidate nearest to `word`, if it is near enough to be what was meant: within
/// a third of the word's length (at least 1, at most 3 edits), and nearer than any
/// other candidate.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).clamp(1, 3);
    let mut best: Option<(usize, &str)> = None;
    let mut tie = false;
    for c in candidates {
        if c == word {
            return None;
        }
        let d = edit_distance(word, c);
        match best {
            Some((b, _)) if d == b => tie = true,
            Some((b, _)) if d > b => {}
            _ => {
                best = Some((d, c));
                tie = false;
            }
        }
    }
    best.filter(|(d, _)| *d <= limit && !tie).map(|(_, c)| c)
}

/// The suggestion for a parser's message naming an unknown key or name and the ones it
/// expected (``unknown field `alpah`, expected one of `kind`, `mu`, `alpha` ``, or an
/// `unknown variant`).
pub fn from_message(message: &str) -> Option<String> {
    let rest = message
        .strip_prefix("unknown field `")
        .or_else(|| message.strip_prefix("unknown variant `"))?;
    let (word, rest) = rest.split_once('`')?;
    let (_, expected) = rest.split_once("expected")?;
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    closest(word, candidates.iter().copied()).map(str::to_owned)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transpositions_and_typos_are_one_edit() {
        assert_eq!(edit_distance("alpah", "alpha"), 1);
        assert_eq!(edit_distance("refrence", "reference"), 1);
        assert_eq!(edit_distance("mu", "mu"), 0);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn only_a_near_and_unambiguous_candidate_is_suggested() {
        let keys = ["kind", "mu", "alpha", "omega_d"];
        assert_eq!(closest("alpah", keys), Some("alpha"));
        assert_eq!(closest("omegad", keys), Some("omega_d"));
        assert_eq!(closest("zzzzzz", keys), None);
        // `mx` is one edit from `mu` and two from the rest; `m` ties nothing at 1.
        assert_eq!(closest("mx", keys), Some("mu"));
        assert_eq!(closest("ab", ["aa", "bb"]), None);
    }

    #[test]
    fn a_parser_message_gives_its_suggestion() {
        assert_eq!(
            from_message("unknown field `alpah`, expected one of `kind`, `mu`, `alpha`"),
            Some("alpha".to_owned())
        );
        assert_eq!(
            from_message("unknown variant `rign`, expected one of `line`, `ring`, `star`"),
            Some("ring".to_owned())
        );
        assert_eq!(
            from_message("unknown field `x`, expected `kind` or `mu`"),
            None
        );
        assert_eq!(from_message("invalid type: string"), None);
    }
}
