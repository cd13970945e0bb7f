//! The CPU dispatch of each generated function (`dyngen::cpu`): `name` calls `__name`
//! with the CPU's multiply–adds and sin/cos, through an AVX2 and FMA copy where that
//! pays. An `Item` is one generated function; a `Dispatcher` emits them in order
//! and decides which have the copy.

use proc_macro2::{Ident, TokenStream, TokenTree};
use quote::{format_ident, quote};

/// A type in generated code, over the scalar `T`.
pub(super) type Ty<'a> = &'a TokenStream;

/// Fewest multiply–adds for which a body without `sin_cos_all` is dispatched.
const DISPATCH_MIN_FUSED: usize = 32;

/// Whether a body gains from its AVX2 and FMA copy. The copy is a function of its own
/// (a function compiled for other CPU features cannot be inlined into its caller), so
/// it costs a call and what inlining would have saved: a few nanoseconds, more than
/// the copy saves on the smallest bodies. It pays where `sin_cos_all` runs (its kernel
/// fuses about a dozen steps per group, and AVX2 takes four angles at once) or where
/// the body has at least [`DISPATCH_MIN_FUSED`] fused multiply–adds.
pub(super) fn worth_dispatching(body: &TokenStream) -> bool {
    // The calls `cpu.<method>(…)`, found in the tokens (their text form differs
    // between proc-macro2's and the compiler's printers).
    fn count(ts: TokenStream, fused: &mut usize, trig: &mut bool) {
        let toks: Vec<TokenTree> = ts.into_iter().collect();
        for (i, t) in toks.iter().enumerate() {
            match t {
                TokenTree::Group(g) => count(g.stream(), fused, trig),
                TokenTree::Ident(id) if id == "cpu" => {
                    let dot =
                        matches!(toks.get(i + 1), Some(TokenTree::Punct(p)) if p.as_char() == '.');
                    match toks.get(i + 2) {
                        Some(TokenTree::Ident(m)) if dot && m == "sin_cos_all" => *trig = true,
                        Some(TokenTree::Ident(m))
                            if dot && (m == "mul_add" || m == "mul_sub" || m == "neg_mul_add") =>
                        {
                            *fused += 1
                        }
                        _ => {}
                    }
                }
                _ => {}
            }
        }
    }
    let (mut fused, mut trig) = (0, false);
    count(body.clone(), &mut fused, &mut trig);
    trig || fused >= DISPATCH_MIN_FUSED
}

/// One generated function over any scalar `T`, as a row of the tables of
/// [`super::functions::items`] and [`super::derivatives::items`]: `name` with its doc,
/// arguments and return type around `body`, and what decides its AVX2 and FMA copy.
pub(super) struct Item<'a> {
    name: &'a str,
    doc: &'a str,
    args: &'a [(&'a str, Ty<'a>)],
    ret: Ty<'a>,
    body: &'a TokenStream,
    /// The other generated functions the body runs (with its `cpu`, or through their
    /// public, dispatched entry). Where one of them has a copy this one has one too, so
    /// `CPU_DISPATCHED` names every function whose results come from a copy.
    calls: &'a [&'a str],
    /// Where given, and no function of `calls` has a copy, whether this one has one,
    /// in place of its body's [`worth_dispatching`]: functions whose results are
    /// combined have a copy together or none.
    group: Option<bool>,
}

impl<'a> Item<'a> {
    /// `name(args) -> ret { body }`, calling no other generated function.
    pub(super) fn new(
        name: &'a str,
        doc: &'a str,
        args: &'a [(&'a str, Ty<'a>)],
        ret: Ty<'a>,
        body: &'a TokenStream,
    ) -> Self {
        Item {
            name,
            doc,
            args,
            ret,
            body,
            calls: &[],
            group: None,
        }
    }

    /// With the generated functions its body runs.
    pub(super) fn calls(self, calls: &'a [&'a str]) -> Self {
        Item { calls, ..self }
    }

    /// With its group's choice of a copy.
    pub(super) fn group(self, copy: bool) -> Self {
        Item {
            group: Some(copy),
            ..self
        }
    }
}

/// Emits [`Item`]s in order, each through [`dispatched`], and keeps the names of those
/// with a copy: an item's `calls` can only name items emitted before it.
pub(super) struct Dispatcher<'m> {
    model: &'m Ident,
    with_copy: Vec<String>,
}

impl<'m> Dispatcher<'m> {
    /// No item emitted yet.
    pub(super) fn new(model: &'m Ident) -> Self {
        Dispatcher {
            model,
            with_copy: Vec::new(),
        }
    }

    /// The items' tokens, in order.
    pub(super) fn emit(&mut self, items: &[Item]) -> TokenStream {
        let mut out = TokenStream::new();
        for item in items {
            let inherits = item
                .calls
                .iter()
                .any(|c| self.with_copy.iter().any(|w| w == c));
            let copy = inherits.then_some(true).or(item.group);
            let (tokens, worth) = dispatched(self.model, item, copy);
            if worth {
                self.with_copy.push(item.name.to_string());
            }
            out.extend(tokens);
        }
        out
    }

    /// The names of the items with a copy, in emission order (`CPU_DISPATCHED`).
    pub(super) fn dispatched(self) -> Vec<String> {
        self.with_copy
    }
}

/// The tokens of one generated function over any scalar `T`, and whether it has an
/// AVX2 and FMA copy: `copy`, or where that is `None`, [`worth_dispatching`].
///
/// `__name` holds the body, which takes its multiply–adds and sin/cos from a `cpu: C`
/// value (`dyngen::cpu`). `name` calls it with `Baseline`; with a copy, through
/// `dyngen::cpu::dispatch`, which calls it with `AvxFma` inside a function compiled for
/// AVX2 and FMA where the build's target lacks them, `T` is `f64` and the CPU has
/// them, and with `Baseline` otherwise.
fn dispatched(model: &Ident, item: &Item, copy: Option<bool>) -> (TokenStream, bool) {
    let Item {
        name,
        doc,
        args,
        ret,
        body,
        ..
    } = *item;
    let name_id = format_ident!("{}", name);
    let inner = format_ident!("__{}", name);
    let ids: Vec<Ident> = args.iter().map(|(a, _)| format_ident!("{}", a)).collect();
    let tys: Vec<&TokenStream> = args.iter().map(|(_, ty)| *ty).collect();
    let bound = quote!(::dyngen::nalgebra::RealField + Copy + 'static);
    let worth = copy.unwrap_or_else(|| worth_dispatching(body));
    let call = if worth {
        // A struct of the arguments whose `Body::run` is the body: `dispatch` runs it
        // inside its AVX2 and FMA function, so the generated code has no `unsafe`.
        quote! {
            struct Call<'a, T>(#(&'a #tys),*);
            impl<T: #bound> ::dyngen::cpu::Body for Call<'_, T> {
                type Scalar = T;
                type Out = #ret;
                #[inline(always)]
                fn run<C: ::dyngen::cpu::Cpu>(self, cpu: C) -> #ret {
                    let Call(#(#ids),*) = self;
                    #model::#inner(cpu, #(#ids),*)
                }
            }
            ::dyngen::cpu::dispatch(Call(#(#ids),*))
        }
    } else {
        quote!(Self::#inner(::dyngen::cpu::Baseline, #(#ids),*))
    };
    let tokens = quote! {
        #[doc = #doc]
        #[inline]
        pub fn #name_id<T: #bound>(#(#ids: &#tys),*) -> #ret {
            #call
        }
        #[doc(hidden)]
        #[inline(always)]
        pub fn #inner<T: #bound, C: ::dyngen::cpu::Cpu>(cpu: C, #(#ids: &#tys),*) -> #ret {
            #body
        }
    };
    (tokens, worth)
}
