//! The parameter struct: one `f64` field per symbolic value of the description (masses,
//! lengths, inertias, …), with `from_values` and `values` in `PARAMETER_NAMES` order.

use super::super::Derivation;
use super::Names;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// The parameter struct and its constructors.
pub(super) fn items(d: &Derivation, names: &Names) -> TokenStream {
    let Names {
        model, params, vis, ..
    } = names;
    let fields: Vec<Ident> = d.params.iter().map(|p| format_ident!("{}", p)).collect();
    let field_index: Vec<usize> = (0..d.params.len()).collect();
    let param_names: Vec<&String> = d.params.iter().collect();
    let np = d.params.len();
    let doc = format!(
        "Physical parameters of [`{}`], one per symbolic value in its description.",
        model
    );
    // A URDF robot's parameters default to the file's values (any others to 0).
    let (derive_default, default_impl) = if d.spec.defaults.is_empty() {
        (quote!(Default,), quote!())
    } else {
        let values = d.params.iter().map(|p| {
            let x = d
                .spec
                .defaults
                .iter()
                .find(|(n, _)| n == p)
                .map_or(0.0, |(_, x)| *x);
            proc_macro2::Literal::f64_suffixed(x)
        });
        (
            quote!(),
            quote! {
                impl ::core::default::Default for #params {
                    /// The values of the description's URDF file (0 for any other
                    /// parameter).
                    fn default() -> Self {
                        Self { #(#fields: #values),* }
                    }
                }
            },
        )
    };
    quote! {
        #default_impl
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, #derive_default PartialEq)]
        #[allow(non_snake_case)]
        #vis struct #params {
            #( #[doc = concat!("`", #param_names, "`")] pub #fields: f64, )*
        }

        #[allow(non_snake_case)]
        impl #params {
            /// Builds the parameters from values in the order of `PARAMETER_NAMES`.
            pub fn from_values(values: [f64; #np]) -> Self {
                // Indexed, not a `let [..] = values` pattern: a parameter named like a
                // constant or unit struct in scope (`None`, a user's `const`) would
                // turn that pattern refutable.
                Self { #(#fields: values[#field_index]),* }
            }
            /// The values in the order of `PARAMETER_NAMES`.
            pub fn values(&self) -> [f64; #np] {
                [#(self.#fields),*]
            }
        }
    }
}
