//! What a derivation produces, as plain data (no Symbolica types): the closed forms as
//! [`PolyData`], the chosen [`Programs`], and why a derivation failed ([`DeriveError`]).

use super::optimize::Program;
use super::ring;
use super::setup::{self, TailVar};
use super::spec::{Ratio, RobotSpec};
use crate::model::JointKind;

/// Why a derivation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum DeriveError {
    /// The description is inconsistent (normally caught earlier by the macro).
    Invalid(String),
    /// A quantity outgrew the budget.
    TooLarge(String),
    /// The Symbolica session could not run.
    Session(String),
    /// What the derivation would emit disagrees with [`crate::numeric`] on the same
    /// robot (the build-time check): no code is emitted.
    Unverified(String),
}

impl std::fmt::Display for DeriveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeriveError::Invalid(m) => write!(f, "invalid model: {m}"),
            DeriveError::TooLarge(m) => write!(f, "derivation stopped: {m}"),
            DeriveError::Session(m) => write!(f, "{m}"),
            DeriveError::Unverified(m) => write!(f, "the build-time check failed: {m}"),
        }
    }
}

impl std::error::Error for DeriveError {}

/// A monomial term with an exact coefficient: `coeff · Π var^pow`.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// The coefficient.
    pub coeff: Ratio,
    /// (variable index, power), increasing variable index.
    pub vars: Vec<(usize, u16)>,
}

/// A polynomial as plain data (terms in Symbolica's deterministic order).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PolyData {
    /// The terms.
    pub terms: Vec<Term>,
}

/// The result of a derivation, as plain data (no Symbolica types).
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The description it came from.
    pub spec: RobotSpec,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// User parameters in order (fields of the parameter struct).
    pub params: Vec<String>,
    /// Stage-1 tail variables (what the coefficient definitions are written in).
    pub tail: Vec<TailVar>,
    /// a_k in the tail variables (variable index = position in `tail`).
    pub coefficients: Vec<PolyData>,
    /// M(q), row-major; variables: see [`Derivation::var_name`].
    pub mass: Vec<PolyData>,
    /// C(q, q̇), row-major.
    pub coriolis: Vec<PolyData>,
    /// C(q, q̇) q̇.
    pub coriolis_vector: Vec<PolyData>,
    /// g(q).
    pub gravity: Vec<PolyData>,
    /// Joint friction F_v q̇ + F_c sign(q̇) (zero entries where not modelled).
    pub friction: Vec<PolyData>,
    /// τ = M q̈ + C q̇ + g + friction, linear in a: the regressor's source.
    pub tau: Vec<PolyData>,
    /// Kinetic energy ½ q̇ᵀ M q̇.
    pub kinetic: PolyData,
    /// Potential energy U (up to a constant: q-independent terms dropped).
    pub potential: PolyData,
    /// How many of the coefficients enter τ (the rest only enter U).
    pub k_dynamics: usize,
    /// Wall time of the derivation itself (inside the Symbolica session), seconds.
    pub seconds: f64,
    /// Optimised straight-line programs, one per generated function.
    pub(crate) programs: Programs,
}

/// The optimised programs of the generated functions (outputs in row-major order).
#[derive(Clone, Debug)]
pub struct Programs {
    /// M(q): N² outputs.
    pub mass: Program,
    /// C(q, q̇): N² outputs.
    pub coriolis: Program,
    /// C q̇: N outputs.
    pub coriolis_vector: Program,
    /// g(q): N outputs.
    pub gravity: Program,
    /// C q̇ + g: N outputs.
    pub nonlinear_effects: Program,
    /// τ without friction, in one of two forms.
    pub inverse_dynamics: InverseDynamics,
    /// The regressor Y without friction (N·K outputs, row-major), in the
    /// Newton–Euler form; `None` where that form does not apply.
    pub regressor: Option<Program>,
    /// M (N² outputs, row-major) then C q̇ + g (N outputs) in one program, for forward
    /// dynamics; `None` where the Newton–Euler form does not apply or where it is no
    /// smaller than `mass` and `nonlinear_effects` apart.
    pub forward: Option<Program>,
    /// The derivative programs, where the description asks for them
    /// (`derivatives: true`).
    pub derivatives: Option<DerivativePrograms>,
}

/// The program of τ without friction (inverse dynamics), by what its outputs are.
/// Friction is added by `emit` in both forms.
#[derive(Clone, Debug)]
pub enum InverseDynamics {
    /// The customised Newton–Euler form of [`super::newton_euler`]: the outputs are
    /// τ_1 … τ_N.
    Direct(Program),
    /// The expanded form: the outputs are M's upper triangle (row-major), then C q̇,
    /// then g, and `emit` assembles τ_i = Σ_j M_ij q̈_j + c_i + g_i.
    Parts(Program),
}

impl InverseDynamics {
    /// The program, whichever its form.
    pub fn program(&self) -> &Program {
        match self {
            InverseDynamics::Direct(p) | InverseDynamics::Parts(p) => p,
        }
    }
}

/// The programs of the derivative functions (outputs row-major; entry (i, j) of a
/// Jacobian is ∂y_i/∂x_j).
#[derive(Clone, Debug, Default)]
pub struct DerivativePrograms {
    /// ∂τ/∂q (N² outputs), ∂τ/∂q̇ (N²), then τ (N), all without friction.
    pub inverse: Program,
    /// ∂g/∂q (N² outputs), symmetric.
    pub gravity: Program,
}

impl Derivation {
    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.kinds.len()
    }
    /// Number of dynamic coefficients.
    pub fn coefficient_count(&self) -> usize {
        self.coefficients.len()
    }
    /// Index of a₁ among the stage-2 variables.
    pub fn a_start(&self) -> usize {
        ring::GROUPS.len() * self.joint_count()
    }
    /// Joint `j`'s offset absorbed into its angle (radians): its s_j, c_j are sin and
    /// cos of q_j + offset (`setup::absorbed_offset`); `None` for the other joints.
    pub fn absorbed_offset(&self, j: usize) -> Option<f64> {
        setup::absorbed_offset(&self.spec, j)
    }
    /// Name of a stage-2 variable: s1…, c1…, q1…, qd1…, qdd1…, sg1… (sign of q̇), a1….
    pub fn var_name(&self, v: usize) -> String {
        let n = self.joint_count();
        if v >= self.a_start() {
            return format!("a{}", v - self.a_start() + 1);
        }
        format!("{}{}", ring::GROUPS[v / n], v % n + 1)
    }
}
