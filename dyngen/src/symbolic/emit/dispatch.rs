//! The CPU dispatch of each generated function (`dyngen::cpu`): `name` calls `__name`
//! with the CPU's multiply–adds and sin/cos, through an AVX2 and FMA copy where that
//! pays.

use proc_macro2::{Ident, TokenStream, TokenTree};
use quote::{format_ident, quote};

/// A type in generated code, over the scalar `T`.
pub(super) type Ty<'a> = &'a TokenStream;

/// Fewest multiply–adds for which a body without `sin_cos_all` is dispatched.
const DISPATCH_MIN_FUSED: usize = 32;

/// Whether a body gains from its AVX2 and FMA copy. That copy is a function of its own
/// (a function compiled for other CPU features cannot be inlined into its caller), so
/// it costs a call and what inlining would have saved: 3–6 ns measured on the
/// smallest arms, where the 3-joint cylindrical arm's forward dynamics took 17.5 ns
/// instead of 11. It pays where `sin_cos_all` runs (its kernel fuses about a dozen
/// steps per group, and AVX2 takes four angles at once; the planar 2R arm's τ went
/// from 17.4 to 14.8 ns) or the body has at least [`DISPATCH_MIN_FUSED`] fused
/// multiply–adds.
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

/// One generated function over any scalar `T`. `__name` holds the body, which takes
/// its multiply–adds and sin/cos from a `cpu: C` value (`dyngen::cpu`); `name` runs it
/// through `dyngen::cpu::dispatch` where the body is [`worth_dispatching`] (or
/// `copy` says otherwise: `Some(true)` where it calls a function that is, or belongs
/// to a group that is; `Some(false)` where its group is not), so with `AvxFma` inside
/// a function compiled for AVX2 and FMA when the build's target lacks them, `T` is
/// `f64` and the CPU has them, and with `Baseline` otherwise. Returns the tokens and
/// whether there is such a copy.
pub(super) fn dispatched(
    model: &Ident,
    name: &str,
    doc: &str,
    args: &[(&str, Ty)],
    ret: Ty,
    body: &TokenStream,
    copy: Option<bool>,
) -> (TokenStream, bool) {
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
