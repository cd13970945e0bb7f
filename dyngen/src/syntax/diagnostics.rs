//! Shared by both steps, parse and validate: errors over a range of tokens, and the
//! wording of the "expected one of" and "did you mean" parts of their messages.

use proc_macro2::{Span, TokenStream, TokenTree};

/// An error covering the tokens from `start` to `end`.
pub fn range_error(start: Span, end: Span, msg: impl std::fmt::Display) -> syn::Error {
    // syn spans an error over tokens only: two placeholder tokens carry the two ends.
    let ends: TokenStream = [
        TokenTree::Ident(proc_macro2::Ident::new("x", start)),
        TokenTree::Ident(proc_macro2::Ident::new("x", end)),
    ]
    .into_iter()
    .collect();
    syn::Error::new_spanned(ends, msg)
}

/// "; did you mean `x`?" when `word` is a near miss of one of `known`.
pub fn suggest(word: &str, known: &[&str]) -> String {
    /// Levenshtein distance, one row at a time.
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != *cb))
                    .min(row[j] + 1)
                    .min(row[j + 1] + 1);
                prev = cur;
            }
        }
        row[b.len()]
    }
    let lower = word.to_lowercase();
    known
        .iter()
        .map(|k| (distance(&lower, k), *k))
        .filter(|(d, k)| *d <= 2 && *d < k.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| format!("; did you mean `{k}`?"))
        .unwrap_or_default()
}

/// `a`, `b` or `c` (with backticks).
pub fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}
