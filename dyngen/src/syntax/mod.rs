//! The `dynamics!` input language without Symbolica: parse ([`ast`], [`parse`]) →
//! validate ([`valid`]) → a plain [`spec::RobotSpec`] and the derivation's [`Limits`].
//! Both steps word their errors with [`diagnostics`]; neither imports the other.
//!
//! `dyngen-macros` runs exactly these steps on the macro's tokens before it derives;
//! [`parse_str`] runs them on text, for a command-line tool and for fuzzing. Nothing
//! here panics on any input: every mistake is an error with a span (in the macro) or a
//! line and column (from [`parse_str`], with feature `syntax`).
//!
//! Features: `parser` is this module; `syntax` adds line and column numbers to
//! [`parse_str`]'s errors (proc-macro2's `span-locations`). `symbolic` (the macro's
//! engine) uses `parser` only: `span-locations` in the macro's host build would change
//! proc-macro2 for Symbolica's host dependencies and rebuild Symbolica.

pub mod ast;
pub mod diagnostics;
pub mod parse;
pub mod spec;
pub mod valid;

pub use valid::{validate, validate_in, Limits, Validated, MAX_JOINTS};

use spec::RobotSpec;

/// A description read by [`parse_str`]: the robot, the derivation's limits, and what
/// the macro would name and document.
#[derive(Clone, Debug)]
pub struct Description {
    /// The robot as the derivation sees it.
    pub spec: RobotSpec,
    /// `budget: { ... }` as written (`None` fields keep the defaults).
    pub limits: Limits,
    /// Whether the model is `pub`.
    pub public: bool,
    /// The doc comments (`///` lines), one string per line, as written.
    pub docs: Vec<String>,
    /// The symbolic parameters in order: the fields of the generated `<Name>Params`.
    pub parameters: Vec<String>,
}

/// One error in a description, with where it is (1-based line and column, in
/// characters; 0 when unknown, i.e. without feature `syntax`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// What is wrong and what was expected.
    pub message: String,
    /// Line of the offending token's start.
    pub line: usize,
    /// Column of the offending token's start.
    pub column: usize,
    /// Line of the offending token's (or range's) end.
    pub end_line: usize,
    /// Column just past its end.
    pub end_column: usize,
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: {}", self.line, self.column, self.message)
        } else {
            write!(f, "{}", self.message)
        }
    }
}

/// Every error found in a description (at least one).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Errors(pub Vec<Error>);

impl std::fmt::Display for Errors {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "error: {e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Errors {}

impl From<syn::Error> for Errors {
    fn from(e: syn::Error) -> Self {
        Errors(
            e.into_iter()
                .map(|e| {
                    let (line, column, end_line, end_column) = location(&e);
                    Error {
                        message: e.to_string(),
                        line,
                        column,
                        end_line,
                        end_column,
                    }
                })
                .collect(),
        )
    }
}

#[cfg(feature = "syntax")]
fn location(e: &syn::Error) -> (usize, usize, usize, usize) {
    let span = e.span();
    let (s, t) = (span.start(), span.end());
    (s.line, s.column + 1, t.line, t.column + 1)
}

#[cfg(not(feature = "syntax"))]
fn location(_: &syn::Error) -> (usize, usize, usize, usize) {
    (0, 0, 0, 0)
}

/// Reads a description: the contents of `dynamics! { ... }`, i.e.
/// `[///docs] [pub] robot Name { ... }`.
///
/// ```
/// let d = dyngen::syntax::parse_str(
///     "robot Pendulum { joints: [revolute { theta: q1, d: 0, a: l, alpha: 0 }] }",
/// )
/// .unwrap();
/// assert_eq!(d.spec.name, "Pendulum");
/// assert!(d.parameters.contains(&"l".to_string()));
///
/// let e = dyngen::syntax::parse_str("robot R {\n  joints: [helical { }]\n}").unwrap_err();
/// assert!(e.0[0].message.starts_with("unknown joint kind `helical`"));
/// # #[cfg(feature = "syntax")]
/// assert_eq!((e.0[0].line, e.0[0].column), (2, 12));
/// ```
pub fn parse_str(text: &str) -> Result<Description, Errors> {
    parse_str_in(text, std::path::Path::new("."))
}

/// [`parse_str`] with a `urdf:` path relative to `dir` (a description file's directory).
pub fn parse_str_in(text: &str, dir: &std::path::Path) -> Result<Description, Errors> {
    let tokens: proc_macro2::TokenStream = text.parse().map_err(|e: proc_macro2::LexError| {
        Errors::from(syn::Error::new(
            e.span(),
            format!("cannot read the tokens: {e}"),
        ))
    })?;
    let robot = parse::parse_tokens(tokens)?;
    let v = validate_in(&robot, dir)?;
    let docs = robot
        .attrs
        .iter()
        .filter(|a| a.path().is_ident("doc"))
        .filter_map(|a| match &a.meta {
            syn::Meta::NameValue(nv) => match &nv.value {
                syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) => Some(s.value()),
                _ => None,
            },
            _ => None,
        })
        .collect();
    Ok(Description {
        parameters: v.spec.parameters(),
        spec: v.spec,
        limits: v.limits,
        public: matches!(robot.vis, syn::Visibility::Public(_)),
        docs,
    })
}
