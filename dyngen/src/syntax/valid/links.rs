//! Validate, per joint after its row: its link's inertial data (`mass`, `com`,
//! `inertia`, `unchecked: inertia`), with a systematic symbolic name (`m2`, `cx2`, ...)
//! for each value the link leaves out.

use super::inertia::check_inertia;
use super::names::{Quantity, Uses, SYSTEMATIC};
use super::values::{as_number, check_constant, no_angle, show};
use super::ErrorList;
use crate::syntax::ast::{LinkRow, LinkValue, Value, LINK_FIELDS};
use crate::syntax::diagnostics::suggest;
use crate::syntax::spec::Expr;
use proc_macro2::Span;

/// A link's inertial data, checked.
pub(super) struct Inertial {
    pub(super) mass: Expr,
    pub(super) com: [Expr; 3],
    pub(super) inertia: [Expr; 6],
}

/// Link `n` as its fields are read.
struct Reading {
    n: usize,
    /// The values so far: as given, or the systematic names.
    values: Inertial,
    /// Which of the ten slots (in [`SYSTEMATIC`]'s order) the link gives.
    given: [bool; 10],
    /// Where each inertia component is written, and the whole tensor, once given.
    inertia_at: Option<([(Span, Span); 6], Span)>,
    /// `unchecked: inertia`: take the tensor as given.
    unchecked: bool,
}

/// Checks link `n` (`None`: not written, all symbolic).
pub(super) fn link_data(
    n: usize,
    link: Option<&LinkRow>,
    errs: &mut ErrorList,
    uses: &mut Uses,
) -> Inertial {
    let mut link_n = Reading::new(n);
    if let Some(link) = link {
        let mut seen: Vec<String> = Vec::new();
        for f in &link.fields {
            let key = f.name.to_string();
            if seen.contains(&key) {
                errs.push(f.name.span(), format!("`{key}` given twice in link {n}"));
                continue;
            }
            seen.push(key.clone());
            link_n.field(&f.name, &f.value, errs, uses);
        }
    }
    for (k, given) in link_n.given.iter().enumerate() {
        if !given {
            uses.generated.push(link_n.systematic_name(k));
        }
    }
    if let (Some((at, whole)), false) = (link_n.inertia_at, link_n.unchecked) {
        check_inertia(n, &link_n.values.inertia, &at, whole, errs);
    }
    link_n.values
}

impl Reading {
    /// Link `n` with nothing given yet.
    fn new(n: usize) -> Reading {
        let symbol = |k: usize| Expr::Param(format!("{}{n}", SYSTEMATIC[k].0));
        Reading {
            n,
            values: Inertial {
                mass: symbol(0),
                com: std::array::from_fn(|k| symbol(1 + k)),
                inertia: std::array::from_fn(|k| symbol(4 + k)),
            },
            given: [false; 10],
            inertia_at: None,
            unchecked: false,
        }
    }

    /// The systematic name of slot `k` of [`SYSTEMATIC`]: `m2`.
    fn systematic_name(&self, k: usize) -> String {
        format!("{}{}", SYSTEMATIC[k].0, self.n)
    }

    /// One field `name: value` (not a repeat).
    fn field(
        &mut self,
        name: &syn::Ident,
        value: &LinkValue,
        errs: &mut ErrorList,
        uses: &mut Uses,
    ) {
        let key = name.to_string();
        match (key.as_str(), value) {
            ("mass", LinkValue::Scalar(v)) => self.mass(v, errs, uses),
            ("com", LinkValue::List(vs, span)) => self.com(vs, *span, errs, uses),
            ("inertia", LinkValue::List(vs, span)) => self.inertia(vs, *span, errs, uses),
            ("inertia", LinkValue::Diag(vs, span)) => self.diag(vs, *span, errs, uses),
            ("unchecked", LinkValue::Word(w)) => {
                if w == "inertia" {
                    self.unchecked = true;
                } else {
                    errs.push(
                        w.span(),
                        format!(
                            "`unchecked` takes `inertia` (take this link's inertia tensor as given, \
                             without the positive-semidefinite and triangle-inequality checks), not `{w}`"
                        ),
                    );
                }
            }
            ("mass", _) => errs.push(name.span(), "`mass` takes one value"),
            ("com", _) => errs.push(name.span(), "`com` takes a list `[x, y, z]`"),
            ("inertia", _) => errs.push(
                name.span(),
                "`inertia` takes `[xx, yy, zz, xy, xz, yz]` or `diag(xx, yy, zz)`",
            ),
            _ => errs.push(
                name.span(),
                format!(
                    "unknown field `{key}` in link {}: a link has `mass`, `com`, `inertia` \
                     and optionally `unchecked: inertia`{}",
                    self.n,
                    suggest(&key, LINK_FIELDS)
                ),
            ),
        }
    }

    /// The value `v` given for slot `k` of [`SYSTEMATIC`], checked and noted.
    fn slot(&mut self, k: usize, v: &Value, q: Quantity, errs: &mut ErrorList, uses: &mut Uses) {
        check_constant(v, errs);
        let slot = format!("{} of link {}", SYSTEMATIC[k].1, self.n);
        uses.note(v, &v.expr, q, slot, Some(self.systematic_name(k)));
        self.given[k] = true;
    }

    /// `mass: m`.
    fn mass(&mut self, v: &Value, errs: &mut ErrorList, uses: &mut Uses) {
        self.slot(0, v, Quantity::Mass, errs, uses);
        if let Some(r) = as_number(&v.expr).filter(|r| r.num < 0) {
            errs.on_value(
                v,
                format!(
                    "link {} has a negative mass ({}): masses are zero or positive",
                    self.n,
                    show(r)
                ),
            );
        }
        self.values.mass = v.expr.clone();
    }

    /// `com: [x, y, z]`.
    fn com(&mut self, vs: &[Value], span: Span, errs: &mut ErrorList, uses: &mut Uses) {
        if vs.len() != 3 {
            errs.push(
                span,
                format!(
                    "`com` takes 3 values [x, y, z] (the centre of mass in frame {}), got {}",
                    self.n,
                    vs.len()
                ),
            );
            return;
        }
        for (k, v) in vs.iter().enumerate() {
            no_angle(v, &format!("`com` of link {}", self.n), errs);
            self.slot(1 + k, v, Quantity::Length, errs, uses);
            self.values.com[k] = v.expr.clone();
        }
    }

    /// `inertia: [xx, yy, zz, xy, xz, yz]`.
    fn inertia(&mut self, vs: &[Value], span: Span, errs: &mut ErrorList, uses: &mut Uses) {
        if vs.len() != 6 {
            errs.push(
                span,
                format!("`inertia` takes 6 values [xx, yy, zz, xy, xz, yz] (or `diag(xx, yy, zz)`), got {}", vs.len()),
            );
            return;
        }
        let at = self.inertia_entries(vs, span, errs, uses);
        self.inertia_at = Some((at, span));
    }

    /// `inertia: diag(xx, yy, zz)`: the products of inertia are 0.
    fn diag(&mut self, vs: &[Value], span: Span, errs: &mut ErrorList, uses: &mut Uses) {
        if vs.len() != 3 {
            errs.push(
                span,
                format!("`diag` takes 3 values (xx, yy, zz), got {}", vs.len()),
            );
            return;
        }
        let mut at = self.inertia_entries(vs, span, errs, uses);
        for (k, e) in self.values.inertia.iter_mut().enumerate().skip(3) {
            *e = Expr::zero();
            at[k] = (span, span);
        }
        self.given[4..].iter_mut().for_each(|g| *g = true);
        self.inertia_at = Some((at, span));
    }

    /// The inertia components written in `vs` (the first `vs.len()`), and where each
    /// is; the others are placed on the whole list, `span`.
    fn inertia_entries(
        &mut self,
        vs: &[Value],
        span: Span,
        errs: &mut ErrorList,
        uses: &mut Uses,
    ) -> [(Span, Span); 6] {
        let mut at = [(span, span); 6];
        for (k, v) in vs.iter().enumerate() {
            self.slot(4 + k, v, Quantity::Inertia, errs, uses);
            self.values.inertia[k] = v.expr.clone();
            at[k] = (v.span, v.end);
        }
        at
    }
}
