//! The one entry point to Symbolica.
//!
//! Without a licence key Symbolica allows one thread per OS user at a time; a second
//! one aborts the process. Cargo runs rustc processes in parallel, test harnesses run
//! threads in parallel, so every derivation goes through [`with_symbolica`]: it takes
//! an exclusive per-user lock on a file (held across processes), runs the work on a
//! fresh thread (which is what Symbolica counts), joins it, and only then releases the
//! lock. Symbolica's licence banner is left as it prints it.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Why a derivation could not run.
#[derive(Debug)]
pub enum SessionError {
    /// The lock file could not be opened or locked.
    Lock(std::io::Error),
    /// Another process held the allowance for longer than the timeout.
    Timeout {
        /// The timeout that ran out.
        waited: Duration,
        /// The process holding the lock, when it wrote its pid.
        holder: Option<u32>,
        /// The lock file.
        path: PathBuf,
    },
    /// The worker thread panicked (a bug in dyngen: please report it).
    Panicked(String),
    /// The worker thread could not be started.
    Spawn(std::io::Error),
    /// The work did not finish within the given time. The worker thread runs on
    /// (threads cannot be stopped from outside) and keeps the lock until it ends.
    OutOfTime(Duration),
}

impl std::fmt::Display for SessionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SessionError::Lock(e) => write!(f, "cannot take the Symbolica lock: {e}"),
            SessionError::Timeout {
                waited,
                holder,
                path,
            } => write!(
                f,
                "waited {} s for the Symbolica allowance (lock {}{}): another build, test or \
                 rust-analyzer {}is deriving a model. Let it finish and build again, or raise \
                 DYNGEN_LOCK_TIMEOUT (seconds; now {})",
                waited.as_secs_f64(),
                path.display(),
                holder
                    .map(|p| format!(", held by pid {p}"))
                    .unwrap_or_default(),
                holder.map(|p| format!("(pid {p}) ")).unwrap_or_default(),
                waited.as_secs_f64(),
            ),
            SessionError::Panicked(m) => write!(f, "the derivation panicked: {m}"),
            SessionError::Spawn(e) => write!(f, "cannot start the derivation thread: {e}"),
            SessionError::OutOfTime(t) => write!(
                f,
                "the derivation did not finish within {:.0} s",
                t.as_secs_f64()
            ),
        }
    }
}

impl std::error::Error for SessionError {}

/// The per-user lock file: `$TMPDIR/dyngen-symbolica-<uid>.lock`.
pub fn lock_path() -> PathBuf {
    let user = current_uid()
        .map(|u| u.to_string())
        .or_else(|| std::env::var("USER").ok())
        .unwrap_or_else(|| "user".into());
    std::env::temp_dir().join(format!("dyngen-symbolica-{user}.lock"))
}

#[cfg(unix)]
fn current_uid() -> Option<u32> {
    use std::os::unix::fs::MetadataExt;
    // /proc/self belongs to the process's effective user on Linux.
    std::fs::metadata("/proc/self").ok().map(|m| m.uid())
}

#[cfg(not(unix))]
fn current_uid() -> Option<u32> {
    None
}

/// `DYNGEN_LOCK_TIMEOUT` (seconds, fractions allowed), 600 when unset or unreadable.
fn timeout() -> Duration {
    std::env::var("DYNGEN_LOCK_TIMEOUT")
        .ok()
        .and_then(|s| s.trim().parse::<f64>().ok())
        .and_then(|s| Duration::try_from_secs_f64(s).ok())
        .unwrap_or(Duration::from_secs(600))
}

fn read_holder(file: &mut File) -> Option<u32> {
    let mut s = String::new();
    file.seek(SeekFrom::Start(0)).ok()?;
    file.read_to_string(&mut s).ok()?;
    s.trim().parse().ok()
}

/// Runs `work` on a fresh thread while holding the per-user Symbolica lock.
///
/// Waits for the lock (printing once, on stderr, who holds it) up to
/// `DYNGEN_LOCK_TIMEOUT` seconds (default 600).
pub fn with_symbolica<T, F>(work: F) -> Result<T, SessionError>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    with_symbolica_for(work, None)
}

/// [`with_symbolica`], giving up on the work after `limit`: then it returns
/// [`SessionError::OutOfTime`] at once, while the worker thread runs on and a watcher
/// thread keeps the lock until the worker has ended (so no second Symbolica thread can
/// start meanwhile, in this process or another).
pub fn with_symbolica_for<T, F>(work: F, limit: Option<Duration>) -> Result<T, SessionError>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    let file = acquire()?;
    let (tx, rx) = std::sync::mpsc::channel();
    let handle = match std::thread::Builder::new()
        .name("dyngen-symbolica".into())
        .stack_size(256 << 20)
        .spawn(move || {
            // The limit counts from here: the work gets all of it, however long the
            // thread took to start.
            let _ = tx.send(None);
            let _ = tx.send(Some(work()));
        }) {
        Ok(h) => h,
        Err(e) => {
            let _ = file.unlock();
            return Err(SessionError::Spawn(e));
        }
    };
    // The worker's start (`None`), then its result; both missing if it died.
    let started = rx.recv().is_ok();
    let received = match limit {
        Some(_) if !started => None,
        Some(limit) => match rx.recv_timeout(limit) {
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                // Hand the lock to a watcher that releases it once the worker is gone.
                let watcher = std::thread::Builder::new()
                    .name("dyngen-symbolica-watch".into())
                    .spawn(move || {
                        let _ = handle.join();
                        let _ = file.unlock();
                    });
                if let Err(e) = watcher {
                    // Cannot watch: wait for the worker here rather than free the lock early.
                    drop(e);
                    let _ = rx.recv();
                }
                return Err(SessionError::OutOfTime(limit));
            }
            other => other.ok().flatten(),
        },
        None => rx.recv().ok().flatten(),
    };
    // The worker has sent its result (or died); wait until the thread has ended.
    let joined = handle.join();
    let _ = file.unlock();
    match (received, joined) {
        (Some(v), _) => Ok(v),
        (None, Err(p)) => Err(SessionError::Panicked(
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into()),
        )),
        (None, Ok(())) => Err(SessionError::Panicked("the worker sent no result".into())),
    }
}

/// Takes the per-user lock, waiting up to [`timeout`], and records this process's pid
/// in it.
fn acquire() -> Result<File, SessionError> {
    let path = lock_path();
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(SessionError::Lock)?;
    let start = Instant::now();
    let limit = timeout();
    let mut told = false;
    loop {
        match file.try_lock() {
            Ok(()) => break,
            Err(std::fs::TryLockError::WouldBlock) => {
                if !told {
                    let holder = read_holder(&mut file);
                    eprintln!(
                        "dyngen: waiting for the Symbolica allowance ({}{}); giving up after {} s \
                         (DYNGEN_LOCK_TIMEOUT)",
                        path.display(),
                        holder
                            .map(|p| format!(", held by pid {p}"))
                            .unwrap_or_default(),
                        limit.as_secs_f64()
                    );
                    told = true;
                }
                if start.elapsed() >= limit {
                    return Err(SessionError::Timeout {
                        waited: limit,
                        holder: read_holder(&mut file),
                        path,
                    });
                }
                std::thread::sleep(Duration::from_millis(25));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(SessionError::Lock(e)),
        }
    }
    // Record who holds it, for the message above in other processes.
    let _ = file.set_len(0);
    let _ = file.seek(SeekFrom::Start(0));
    let _ = write!(file, "{}", std::process::id());
    let _ = file.flush();
    Ok(file)
}
