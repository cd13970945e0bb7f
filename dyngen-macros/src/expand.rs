//! Validated spec → tokens: runs the derivation (or takes its result from the cache)
//! and wraps the emitted items.

use dyngen::cache::{Cache, Key, Lookup};
use dyngen::symbolic::{self, emit};
use dyngen::syntax::{ast::Robot, Validated};
use proc_macro2::{Ident, TokenStream, TokenTree};
use quote::{format_ident, quote};

/// Derives and emits the model; a failed derivation becomes a compile error on the
/// robot's name.
pub fn expand(robot: &Robot, v: &Validated) -> syn::Result<TokenStream> {
    let spec = &v.spec;
    let start = std::time::Instant::now();
    let timing = std::env::var_os("DYNGEN_TIMING").is_some();
    let attrs = &robot.attrs;
    let vis = &robot.vis;
    let names = emit::Names {
        model: robot.name.clone(),
        params: format_ident!("{}Params", robot.name),
        vis: quote!(#vis),
        attrs: quote!(#(#attrs)*),
    };

    let cache = open_cache();
    let key = cache.as_ref().map(|_| key(v, &names));
    if let (Some(cache), Some(key)) = (&cache, &key) {
        let path = cache.path(key);
        let why = match cache.load(key) {
            Lookup::Hit(text) => match text.parse::<TokenStream>() {
                Ok(ts) => {
                    if timing {
                        eprintln!(
                            "dyngen: {} from the cache ({}) in {:.3} s",
                            spec.name,
                            path.display(),
                            start.elapsed().as_secs_f64()
                        );
                    }
                    return Ok(with_files(respan(ts, &names), v));
                }
                Err(e) => Some(format!("its tokens do not parse ({e})")),
            },
            Lookup::Ignored(why) => Some(why),
            Lookup::Miss => None,
        };
        if let Some(why) = why {
            eprintln!(
                "dyngen: ignored the cache entry {} for {}: {why}; deriving again",
                path.display(),
                spec.name
            );
        }
    }

    let default = symbolic::Budget::default();
    let budget = symbolic::Budget {
        max_terms: v.limits.terms.unwrap_or(default.max_terms),
        max_coefficients: v.limits.coefficients.unwrap_or(default.max_coefficients),
        max_seconds: v.limits.seconds.unwrap_or(default.max_seconds),
    };
    let peak_before = peak_memory_mib();
    let d = symbolic::derive(spec, budget)
        .map_err(|e| syn::Error::new(robot.name.span(), format!("dyngen: {e}")))?;
    let out = emit::emit(&d, &names);
    if timing {
        // Peak memory of the whole compiler process (VmHWM): an upper bound for what
        // this expansion needed; "was" is the peak before it started.
        let memory = match (peak_before, peak_memory_mib()) {
            (Some(b), Some(a)) => format!("; compiler peak memory {a} MiB (was {b} MiB)"),
            _ => String::new(),
        };
        eprintln!(
            "dyngen: derived {} ({} joints, {} coefficients) in {:.3} s; parsed, derived and \
             emitted in {:.3} s (with waiting for the lock){memory}",
            spec.name,
            d.joint_count(),
            d.coefficient_count(),
            d.seconds,
            start.elapsed().as_secs_f64()
        );
    }

    if let (Some(cache), Some(key)) = (&cache, &key) {
        // Store only what reads back as the same tokens: same text, and the same
        // trees (printing loses invisible groups, which a text check cannot see).
        let text = out.to_string();
        let same = text
            .parse::<TokenStream>()
            .is_ok_and(|t| t.to_string() == text && same_trees(out.clone(), t));
        if !same {
            eprintln!(
                "dyngen: not caching {}: its tokens do not survive printing (please report)",
                spec.name
            );
        } else if let Err(e) = cache.store(key, &text) {
            eprintln!(
                "dyngen: cannot write the cache entry {}: {e}",
                cache.path(key).display()
            );
        }
    }
    Ok(with_files(out, v))
}

/// The expansion with an `include_bytes!` of every file the description read, so that
/// Cargo rebuilds the crate when one changes (a proc macro's own reads are not
/// tracked). The derivation cache's key holds the file's contents through the spec.
fn with_files(out: TokenStream, v: &Validated) -> TokenStream {
    let files = v.files.iter().filter_map(|p| {
        let abs = std::fs::canonicalize(p).ok()?;
        let lit = abs.to_str()?.to_string();
        Some(quote!(
            const _: &[u8] = include_bytes!(#lit);
        ))
    });
    quote!(#out #(#files)*)
}

/// The cache, unless `DYNGEN_CACHE=off`; a directory that cannot be used is reported
/// once per compiler process and the derivation runs uncached.
fn open_cache() -> Option<Cache> {
    static TOLD: std::sync::Once = std::sync::Once::new();
    match Cache::from_env() {
        Ok(c) => c,
        Err(why) => {
            TOLD.call_once(|| {
                eprintln!(
                    "dyngen: not caching derivations: {why} (set DYNGEN_CACHE_DIR to a \
                     directory only you can use, or DYNGEN_CACHE=off)"
                )
            });
            None
        }
    }
}

/// Everything the emitted tokens depend on besides dyngen itself (which
/// `Key::for_expansion` adds): the checked description, the budget, the names,
/// visibility and attributes, and the macro's own sources.
fn key(v: &Validated, names: &emit::Names) -> Key {
    Key::for_expansion(&[
        ("macro-source", env!("DYNGEN_MACRO_SOURCE_HASH")),
        ("spec", &format!("{:?}", v.spec)),
        ("limits", &format!("{:?}", v.limits)),
        ("model", &names.model.to_string()),
        ("params", &names.params.to_string()),
        ("vis", &names.vis.to_string()),
        ("attrs", &names.attrs.to_string()),
    ])
}

/// Tokens read back from the cache carry the macro's call-site span; give the model's
/// and the parameter struct's names the span of the name in the input again, as the
/// freshly emitted tokens have (for "go to definition" and messages).
fn respan(ts: TokenStream, names: &emit::Names) -> TokenStream {
    let span = names.model.span();
    let model = names.model.to_string();
    let params = names.params.to_string();
    let fix = |mut i: Ident| {
        if i == model || i == params {
            i.set_span(span);
        }
        i
    };
    ts.into_iter()
        .map(|t| match t {
            TokenTree::Ident(i) => TokenTree::Ident(fix(i)),
            TokenTree::Group(g) => {
                let mut n = proc_macro2::Group::new(g.delimiter(), respan(g.stream(), names));
                n.set_span(g.span());
                TokenTree::Group(n)
            }
            other => other,
        })
        .collect()
}

/// Whether `a` (as emitted) and `b` (read back from its text) are the same token trees:
/// the same identifiers, punctuation, literals and delimited groups, in the same
/// nesting. A negative number literal reads back as `-` and the number, the same
/// expression unless a method call or field access follows it.
fn same_trees(a: TokenStream, b: TokenStream) -> bool {
    let a: Vec<TokenTree> = a.into_iter().collect();
    let mut b = b.into_iter();
    for (i, x) in a.iter().enumerate() {
        let Some(y) = b.next() else {
            return false;
        };
        let ok = match (x, &y) {
            (TokenTree::Ident(x), TokenTree::Ident(y)) => x == y,
            (TokenTree::Punct(x), TokenTree::Punct(y)) => x.as_char() == y.as_char(),
            (TokenTree::Literal(x), TokenTree::Literal(y)) => x.to_string() == y.to_string(),
            (TokenTree::Literal(x), TokenTree::Punct(minus)) if minus.as_char() == '-' => {
                let text = x.to_string();
                let then_dot =
                    matches!(a.get(i + 1), Some(TokenTree::Punct(p)) if p.as_char() == '.');
                let rest = b.next().map(|t| t.to_string());
                !then_dot && text.strip_prefix('-') == rest.as_deref()
            }
            (TokenTree::Group(x), TokenTree::Group(y)) => {
                x.delimiter() == y.delimiter()
                    && x.delimiter() != proc_macro2::Delimiter::None
                    && same_trees(x.stream(), y.stream())
            }
            _ => false,
        };
        if !ok {
            return false;
        }
    }
    b.next().is_none()
}

/// The process's peak resident memory in MiB (Linux `/proc/self/status`, VmHWM).
fn peak_memory_mib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024)
}
