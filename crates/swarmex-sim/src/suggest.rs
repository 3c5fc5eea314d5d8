//! "Did you mean" for names the user mistyped: config keys, generator keys, map and strategy names.

/// Returns the candidate closest to `word` when it is close enough to be a likely typo: at most a third
/// of the word's letters differ (transpositions counting once), and at least one letter is the same.
///
/// ```
/// use swarmex_sim::suggest::did_you_mean;
/// let keys = ["sensor_range", "robots", "seed"];
/// assert_eq!(did_you_mean("sensor_rnage", keys), Some("sensor_range"));
/// assert_eq!(did_you_mean("colour", keys), None);
/// ```
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), c))
        .filter(|&(d, c)| d <= limit && d < c.chars().count())
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// The words ` (did you mean "x"?)` for a mistyped name, or nothing when no candidate is close.
pub fn hint<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    did_you_mean(word, candidates).map_or(String::new(), |c| format!(" (did you mean {c:?}?)"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_names_are_suggested_and_far_ones_not() {
        let keys = ["sensor_range", "stay_cost", "start", "starts", "seed"];
        assert_eq!(did_you_mean("sensor_rang", keys), Some("sensor_range"));
        assert_eq!(did_you_mean("strat", keys), Some("start"));
        assert_eq!(did_you_mean("sede", keys), Some("seed"));
        assert_eq!(did_you_mean("xyz", keys), None);
        assert_eq!(hint("mze", ["maze", "empty"]), " (did you mean \"maze\"?)");
        assert_eq!(hint("office", ["maze", "empty"]), "");
    }
}
