//! Validate, after the robot: `budget: { terms: N, coefficients: N, seconds: S }`, the
//! derivation's limits.

use super::values::as_number;
use super::{ErrorList, Limits};
use crate::syntax::ast::{BudgetAst, BUDGET_FIELDS};
use crate::syntax::diagnostics::suggest;

/// `budget: { terms: N, coefficients: N, seconds: S }`.
pub(super) fn budget(b: Option<&BudgetAst>, errs: &mut ErrorList) -> Limits {
    let mut limits = Limits::default();
    let Some(b) = b else { return limits };
    let mut seen: Vec<String> = Vec::new();
    for f in &b.fields {
        let key = f.name.to_string();
        if seen.contains(&key) {
            errs.push(f.name.span(), format!("`{key}` given twice in `budget`"));
            continue;
        }
        seen.push(key.clone());
        let v = &f.value;
        let value = as_number(&v.expr);
        match key.as_str() {
            "terms" | "coefficients" => {
                let count = value
                    .filter(|r| r.den == 1 && r.num >= 1)
                    .and_then(|r| usize::try_from(r.num).ok());
                match count {
                    Some(c) if key == "terms" => limits.terms = Some(c),
                    Some(c) => limits.coefficients = Some(c),
                    None => errs.on_value(
                        v,
                        format!("`{key}` takes a whole number of at least 1 (e.g. `{key}: 100000`)"),
                    ),
                }
            }
            "seconds" => match value.filter(|r| r.num >= 0) {
                Some(r) => limits.seconds = Some(r.to_f64()),
                None => errs.on_value(
                    v,
                    "`seconds` takes a number of seconds, zero or more (e.g. `seconds: 300`)",
                ),
            },
            _ => errs.push(
                f.name.span(),
                format!(
                    "unknown field `{key}` in `budget`: it has `terms` (most terms of any polynomial), \
                     `coefficients` (most dynamic coefficients) and `seconds` (most time deriving){}",
                    suggest(&key, BUDGET_FIELDS)
                ),
            ),
        }
    }
    limits
}
