//! The formulas for people: every entry of M, c = C q̇, g and C in its readable form
//! ([`super::super::readable`]: collected by a_k, angle sums folded), as text and as
//! LaTeX, for the `*_FORMULAS` and `*_LATEX` constants and the functions' docs.

use super::super::{readable, Derivation, PolyData};

/// Each entry's text and LaTeX, row-major for the matrices.
pub(super) struct Formulas {
    pub m_text: Vec<String>,
    pub m_latex: Vec<String>,
    pub c_text: Vec<String>,
    pub c_latex: Vec<String>,
    pub g_text: Vec<String>,
    pub g_latex: Vec<String>,
    pub cm_text: Vec<String>,
    pub cm_latex: Vec<String>,
}

impl Formulas {
    /// Each entry's readable form once, rendered as text and as LaTeX (symmetric M
    /// entries once). Plain data, no Symbolica: the entries are shared out among
    /// threads (the Panda's 49 C entries take seconds).
    pub(super) fn render(d: &Derivation) -> Formulas {
        let n = d.joint_count();
        let lists: [(&[PolyData], bool); 4] = [
            (&d.mass, true),
            (&d.coriolis_vector, false),
            (&d.gravity, false),
            (&d.coriolis, false),
        ];
        let jobs: Vec<(usize, usize)> = lists
            .iter()
            .enumerate()
            .flat_map(|(l, (ps, symmetric))| {
                (0..ps.len())
                    .filter(move |i| !(*symmetric && i % n < i / n))
                    .map(move |i| (l, i))
            })
            .collect();
        let rendered = render_all(&jobs, |(l, i)| {
            let rd = readable::readable(d, &lists[l].0[i]);
            (
                readable::render(d, &rd, readable::Style::Text),
                readable::render(d, &rd, readable::Style::Latex),
            )
        });
        let mut formulas: [Vec<(String, String)>; 4] =
            std::array::from_fn(|l| vec![(String::new(), String::new()); lists[l].0.len()]);
        for ((l, i), f) in jobs.iter().zip(rendered) {
            formulas[*l][*i] = f;
        }
        // M's lower triangle from the upper one.
        for r in 0..n {
            for c in 0..r {
                formulas[0][r * n + c] = formulas[0][c * n + r].clone();
            }
        }
        let [m_f, c_f, g_f, cm_f] = formulas;
        let (m_text, m_latex) = m_f.into_iter().unzip();
        let (c_text, c_latex) = c_f.into_iter().unzip();
        let (g_text, g_latex) = g_f.into_iter().unzip();
        let (cm_text, cm_latex) = cm_f.into_iter().unzip();
        Formulas {
            m_text,
            m_latex,
            c_text,
            c_latex,
            g_text,
            g_latex,
            cm_text,
            cm_latex,
        }
    }

    /// The doc comment of `mass_matrix`: its definition and its entries.
    pub(super) fn mass_doc(&self, n: usize) -> String {
        format!(
            "The joint-space inertia matrix M(q) = ∂²T/∂q̇²:\n\n{}",
            doc_list("M", &self.m_text, n)
        )
    }

    /// The doc comment of `coriolis_vector`.
    pub(super) fn coriolis_vector_doc(&self) -> String {
        format!(
            "c(q, q̇) = C(q, q̇) q̇ (qd_i = q̇_i):\n\n{}",
            doc_list("c", &self.c_text, 1)
        )
    }

    /// The doc comment of `coriolis_matrix`.
    pub(super) fn coriolis_matrix_doc(&self, n: usize) -> String {
        format!(
            "C(q, q̇) from the Christoffel symbols: C_kj = Σ_i ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − \
             ∂M_ij/∂q_k) q̇_i, so Ṁ − 2C is skew-symmetric (qd_i = q̇_i):\n\n{}",
            doc_list("C", &self.cm_text, n)
        )
    }

    /// The doc comment of `gravity`.
    pub(super) fn gravity_doc(&self) -> String {
        format!(
            "g(q) = ∂U/∂q, the torques that hold the arm static:\n\n{}",
            doc_list("g", &self.g_text, 1)
        )
    }
}

/// A doc list `- M12 = \`…\`` of entries (`cols` > 1: a matrix, row-major); an entry
/// over 600 characters is cut, pointing at the full text in the constants.
fn doc_list(label: &str, texts: &[String], cols: usize) -> String {
    let mut s = String::new();
    for (i, t) in texts.iter().enumerate() {
        let idx = if cols > 1 {
            format!("{}{}", i / cols + 1, i % cols + 1)
        } else {
            format!("{}", i + 1)
        };
        let shown = if t.len() > 600 {
            format!(
                "{}… (full text in the `*_FORMULAS` constants)",
                &t[..t.char_indices().nth(600).map(|(b, _)| b).unwrap_or(t.len())]
            )
        } else {
            t.clone()
        };
        s.push_str(&format!("- {label}{idx} = `{shown}`\n"));
    }
    s
}

/// `f` over `jobs` on up to four threads (each takes the next job), results in order.
fn render_all<J: Copy + Sync, R: Send>(jobs: &[J], f: impl Fn(J) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let threads = std::thread::available_parallelism()
        .map_or(1, |p| p.get())
        .clamp(1, 4)
        .min(jobs.len().max(1));
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    let work = || loop {
        let k = next.fetch_add(1, Ordering::Relaxed);
        let Some(job) = jobs.get(k) else { break };
        let r = f(*job);
        out.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
    };
    std::thread::scope(|s| {
        for _ in 1..threads {
            s.spawn(work);
        }
        work();
    });
    out.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}
