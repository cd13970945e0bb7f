//! The derivation cache: what `dynamics!` emitted for an input, kept on disk so that
//! expanding the same block again (an incremental rebuild, rust-analyzer, `cargo
//! check` after `cargo build`) does not run the derivation again.
//!
//! An entry is found by a [`Key`]: the text of everything the emitted code depends on
//! (the validated description, the names, the budget, dyngen's version and a hash of
//! its sources and of the macro's, Symbolica's version, the `DYNGEN_*` settings that
//! change the emitter, and this file's [`FORMAT`]). An entry holds a header (magic,
//! format, the full key with its length and checksum, the body's length and checksum)
//! and the body; [`decode`] accepts it only when every one of these matches, so a
//! truncated, corrupted or colliding entry is ignored, never trusted.
//!
//! The directory is `$DYNGEN_CACHE_DIR`, else `$XDG_CACHE_HOME/dyngen`, else
//! `~/.cache/dyngen` (`%LOCALAPPDATA%\dyngen` on Windows). On Unix it is created with
//! mode 0700 and used only while it belongs to the current user and nobody else can
//! read or write it; entries are written 0600 (a temporary file, then an atomic
//! rename) and read only when they belong to the current user and are not readable or
//! writable by anyone else. `DYNGEN_CACHE=off` turns the cache off. Entries not used
//! for [`MAX_AGE_DAYS`] days are removed when a new entry is written; deleting the
//! directory is always safe.
//!
//! This module needs no Symbolica; `dyngen-macros` uses it around
//! `dyngen::symbolic::derive`.

use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

/// Version of the entry format and of the key's layout; raise it when either changes.
pub const FORMAT: u32 = 1;

/// The Symbolica version the engine is built with (the workspace pins `=3.0.0`; a unit
/// test checks the pin and `Cargo.lock` against this).
pub const SYMBOLICA_VERSION: &str = "3.0.0";

/// A hash of dyngen's own sources, computed by its build script.
pub const SOURCE_HASH: &str = env!("DYNGEN_SOURCE_HASH");

/// Unused entries older than this are removed when a new entry is written.
pub const MAX_AGE_DAYS: u64 = 30;

/// Largest entry read back (bigger files are ignored).
pub const MAX_ENTRY_BYTES: u64 = 1 << 30;

const MAGIC: &str = "dyngen-cache";
const EXTENSION: &str = "dgc";

/// `DYNGEN_*` variables that do not change the emitted code (everything else with
/// that prefix is part of the key, so a new emitter switch is covered by default).
const NOT_IN_KEY: &[&str] = &[
    "DYNGEN_CACHE",
    "DYNGEN_CACHE_DIR",
    "DYNGEN_TIMING",
    "DYNGEN_LOCK_TIMEOUT",
    "DYNGEN_UI",
    "DYNGEN_FUZZ_SEED",
    "DYNGEN_FUZZ_CASES",
    "DYNGEN_CPU",
];

/// FNV-1a, 64 bits: file names and checksums (stable across Rust versions, unlike
/// `std`'s hasher).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// What an entry is stored under: the full text of everything the output depends on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Key {
    text: String,
}

impl Key {
    /// A key from named parts only (no versions, no environment): the building block
    /// of [`Key::for_expansion`], and for tests.
    pub fn from_parts(parts: &[(&str, &str)]) -> Key {
        let mut text = String::new();
        for (name, value) in parts {
            // Length-prefixed, so no value can imitate another part.
            text.push_str(&format!("{name} {}\n{value}\n", value.len()));
        }
        Key { text }
    }

    /// The key of a macro expansion: `parts` (the description, names, budget, the
    /// macro's own source hash), then the format, dyngen's version and source hash,
    /// Symbolica's version and the `DYNGEN_*` environment that may change the emitter.
    pub fn for_expansion(parts: &[(&str, &str)]) -> Key {
        let mut env: Vec<(String, String)> = std::env::vars_os()
            .filter_map(|(k, v)| {
                let k = k.into_string().ok()?;
                (k.starts_with("DYNGEN_") && !NOT_IN_KEY.contains(&k.as_str()))
                    .then(|| (k, v.to_string_lossy().into_owned()))
            })
            .collect();
        env.sort();
        let env: String = env.iter().map(|(k, v)| format!("{k}={v:?};")).collect();
        let format = FORMAT.to_string();
        let mut all: Vec<(&str, &str)> = vec![
            ("format", &format),
            ("dyngen", env!("CARGO_PKG_VERSION")),
            ("dyngen-source", SOURCE_HASH),
            ("symbolica", SYMBOLICA_VERSION),
            ("env", &env),
        ];
        all.extend_from_slice(parts);
        Key::from_parts(&all)
    }

    /// The key's full text (stored in the entry and compared on reading).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The entry's file name: a hash of the key (a collision is only a miss, since
    /// the entry repeats the full key).
    pub fn file_name(&self) -> String {
        format!("{:016x}.{EXTENSION}", fnv1a64(self.text.as_bytes()))
    }
}

/// The bytes of an entry holding `body` under `key`.
pub fn encode(key: &Key, body: &str) -> Vec<u8> {
    let k = key.text.as_bytes();
    let b = body.as_bytes();
    let mut out = Vec::with_capacity(k.len() + b.len() + 128);
    out.extend_from_slice(format!("{MAGIC} {FORMAT}\n").as_bytes());
    out.extend_from_slice(format!("key {} {:016x}\n", k.len(), fnv1a64(k)).as_bytes());
    out.extend_from_slice(k);
    out.extend_from_slice(format!("\nbody {} {:016x}\n", b.len(), fnv1a64(b)).as_bytes());
    out.extend_from_slice(b);
    out.extend_from_slice(b"\nend\n");
    out
}

/// Reads one header line `"<word> <len> <16 hex>\n"` at the start of `bytes`.
fn header<'a>(bytes: &'a [u8], word: &str) -> Result<(usize, u64, &'a [u8]), String> {
    let nl = bytes
        .iter()
        .take(80)
        .position(|b| *b == b'\n')
        .ok_or_else(|| format!("no `{word}` header"))?;
    let line = std::str::from_utf8(&bytes[..nl]).map_err(|_| format!("bad `{word}` header"))?;
    let mut it = line.split(' ');
    let (Some(w), Some(len), Some(sum), None) = (it.next(), it.next(), it.next(), it.next()) else {
        return Err(format!("bad `{word}` header"));
    };
    // Exactly the form `encode` writes (no sign, no upper-case hex), so that no
    // damaged header can read as the same numbers.
    let digits = |s: &str, ok: fn(&u8) -> bool| !s.is_empty() && s.bytes().all(|b| ok(&b));
    if w != word
        || sum.len() != 16
        || !digits(len, u8::is_ascii_digit)
        || !digits(sum, |b| b.is_ascii_digit() || (b'a'..=b'f').contains(b))
    {
        return Err(format!("bad `{word}` header"));
    }
    let len: usize = len.parse().map_err(|_| format!("bad `{word}` length"))?;
    let sum = u64::from_str_radix(sum, 16).map_err(|_| format!("bad `{word}` checksum"))?;
    Ok((len, sum, &bytes[nl + 1..]))
}

/// Takes `len` bytes then the byte `end` from `bytes`.
fn field<'a>(
    bytes: &'a [u8],
    len: usize,
    end: u8,
    what: &str,
) -> Result<(&'a [u8], &'a [u8]), String> {
    if bytes.len() <= len || bytes[len] != end {
        return Err(format!("the {what} is truncated or has the wrong length"));
    }
    Ok((&bytes[..len], &bytes[len + 1..]))
}

/// The body of the entry `bytes` if, and only if, it is a complete, intact entry of
/// this format for exactly `key`; otherwise why not.
pub fn decode<'a>(bytes: &'a [u8], key: &Key) -> Result<&'a str, String> {
    let magic = format!("{MAGIC} {FORMAT}\n");
    let rest = bytes
        .strip_prefix(magic.as_bytes())
        .ok_or("not a dyngen cache entry of this format")?;
    let (klen, ksum, rest) = header(rest, "key")?;
    let (k, rest) = field(rest, klen, b'\n', "key")?;
    if fnv1a64(k) != ksum {
        return Err("the key's checksum does not match".into());
    }
    if k != key.text.as_bytes() {
        return Err("the entry was made for a different input".into());
    }
    let (blen, bsum, rest) = header(rest, "body")?;
    let (b, rest) = field(rest, blen, b'\n', "body")?;
    if rest != b"end\n" {
        return Err("the entry does not end where its header says".into());
    }
    if fnv1a64(b) != bsum {
        return Err("the body's checksum does not match".into());
    }
    std::str::from_utf8(b).map_err(|_| "the body is not UTF-8".into())
}

/// Checks that `meta` (of a directory or an entry) belongs to `uid` and that nobody
/// else may read or write it (`mode & 0o077 == 0`). Without Unix permissions (other
/// systems) there is nothing to check.
#[cfg(unix)]
pub fn check_private(meta: &std::fs::Metadata, uid: Option<u32>) -> Result<(), String> {
    use std::os::unix::fs::MetadataExt;
    if let Some(uid) = uid {
        if meta.uid() != uid {
            return Err(format!(
                "it belongs to user {}, not to this user ({uid})",
                meta.uid()
            ));
        }
    }
    let mode = meta.mode() & 0o7777;
    if mode & 0o077 != 0 {
        return Err(format!(
            "others may read or write it (mode {mode:04o}; owner-only is 0700 for the \
             directory, 0600 for entries)"
        ));
    }
    Ok(())
}

/// See the Unix version: nothing to check here.
#[cfg(not(unix))]
pub fn check_private(_meta: &std::fs::Metadata, _uid: Option<u32>) -> Result<(), String> {
    Ok(())
}

/// The user id files created by this process get: the owner of `/proc/self` where it
/// exists, else of a file created in `dir` for the purpose.
#[cfg(unix)]
fn current_uid(dir: &Path) -> Option<u32> {
    use std::os::unix::fs::MetadataExt;
    if let Ok(m) = std::fs::metadata("/proc/self") {
        return Some(m.uid());
    }
    let probe = dir.join(temp_name("uid"));
    let f = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .ok()?;
    let uid = f.metadata().ok().map(|m| m.uid());
    drop(f);
    let _ = std::fs::remove_file(&probe);
    uid
}

#[cfg(not(unix))]
fn current_uid(_dir: &Path) -> Option<u32> {
    None
}

fn temp_name(what: &str) -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    format!(
        ".{what}-{}-{nanos}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

/// The cache directory the environment asks for (`None`: no home directory known).
pub fn default_dir() -> Option<PathBuf> {
    let var = |name: &str| {
        std::env::var_os(name)
            .map(PathBuf::from)
            .filter(|p| p.is_absolute())
    };
    if let Some(d) = var("DYNGEN_CACHE_DIR") {
        return Some(d);
    }
    if let Some(d) = var("XDG_CACHE_HOME") {
        return Some(d.join("dyngen"));
    }
    if cfg!(windows) {
        if let Some(d) = var("LOCALAPPDATA") {
            return Some(d.join("dyngen"));
        }
    }
    var("HOME").map(|h| h.join(".cache").join("dyngen"))
}

/// Whether `DYNGEN_CACHE` turns the cache off (`off`, `0`, `false`, `no`).
pub fn disabled_by_env() -> bool {
    std::env::var("DYNGEN_CACHE").is_ok_and(|v| {
        matches!(
            v.trim().to_ascii_lowercase().as_str(),
            "off" | "0" | "false" | "no"
        )
    })
}

/// What looking up an entry found.
#[derive(Debug, PartialEq, Eq)]
pub enum Lookup {
    /// An intact entry for the key: its body.
    Hit(String),
    /// No entry.
    Miss,
    /// An entry that must not be used, and why (corrupted, truncated, for another
    /// input, not the user's own, readable by others, unreadable).
    Ignored(String),
}

/// An open cache directory.
#[derive(Debug, Clone)]
pub struct Cache {
    dir: PathBuf,
    uid: Option<u32>,
}

impl Cache {
    /// The cache the environment asks for: `Ok(None)` when `DYNGEN_CACHE=off` or no
    /// directory is known, an error saying why when the directory cannot be used.
    pub fn from_env() -> Result<Option<Cache>, String> {
        if disabled_by_env() {
            return Ok(None);
        }
        match default_dir() {
            Some(dir) => Cache::at(&dir).map(Some),
            None => Ok(None),
        }
    }

    /// Opens (creating it, mode 0700) the cache directory `dir`, which must be a
    /// directory of the current user that nobody else may read or write.
    pub fn at(dir: &Path) -> Result<Cache, String> {
        let fail = |why: String| format!("cannot use {} as the cache: {why}", dir.display());
        if !dir.is_dir() {
            if let Some(parent) = dir.parent() {
                std::fs::create_dir_all(parent).map_err(|e| fail(e.to_string()))?;
            }
            let mut b = std::fs::DirBuilder::new();
            #[cfg(unix)]
            std::os::unix::fs::DirBuilderExt::mode(&mut b, 0o700);
            match b.create(dir) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(fail(e.to_string())),
            }
        }
        let meta = std::fs::metadata(dir).map_err(|e| fail(e.to_string()))?;
        if !meta.is_dir() {
            return Err(fail("not a directory".into()));
        }
        let uid = current_uid(dir);
        check_private(&meta, uid).map_err(fail)?;
        Ok(Cache {
            dir: dir.to_path_buf(),
            uid,
        })
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the entry for `key` lives.
    pub fn path(&self, key: &Key) -> PathBuf {
        self.dir.join(key.file_name())
    }

    /// Looks up `key`. A hit marks the entry as used (its modification time).
    pub fn load(&self, key: &Key) -> Lookup {
        let path = self.path(key);
        let mut file = match File::open(&path) {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Lookup::Miss,
            Err(e) => return Lookup::Ignored(format!("cannot open it: {e}")),
        };
        // The open file's own metadata: what was checked is what is read.
        let meta = match file.metadata() {
            Ok(m) => m,
            Err(e) => return Lookup::Ignored(format!("cannot inspect it: {e}")),
        };
        if !meta.is_file() {
            return Lookup::Ignored("not a regular file".into());
        }
        if let Err(why) = check_private(&meta, self.uid) {
            return Lookup::Ignored(why);
        }
        if meta.len() > MAX_ENTRY_BYTES {
            return Lookup::Ignored(format!("too large ({} bytes)", meta.len()));
        }
        let mut bytes = Vec::with_capacity(meta.len() as usize);
        if let Err(e) = file.read_to_end(&mut bytes) {
            return Lookup::Ignored(format!("cannot read it: {e}"));
        }
        match decode(&bytes, key) {
            Ok(body) => {
                let _ = file.set_modified(SystemTime::now());
                Lookup::Hit(body.to_string())
            }
            Err(why) => Lookup::Ignored(why),
        }
    }

    /// Stores `body` under `key`: written to a new owner-only temporary file, then
    /// renamed over the entry (readers see the old entry or the new one, never half of
    /// one). Then removes entries unused for [`MAX_AGE_DAYS`] days.
    pub fn store(&self, key: &Key, body: &str) -> std::io::Result<PathBuf> {
        let path = self.path(key);
        let tmp = self.dir.join(temp_name("tmp"));
        let mut options = OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
        let written = options.open(&tmp).and_then(|mut f| {
            f.write_all(&encode(key, body))?;
            f.flush()
        });
        let renamed = written.and_then(|()| std::fs::rename(&tmp, &path));
        if let Err(e) = renamed {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        self.prune(Duration::from_secs(MAX_AGE_DAYS * 86_400));
        Ok(path)
    }

    /// Removes entries (and stray temporary files) not modified for `age`.
    pub fn prune(&self, age: Duration) {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return;
        };
        let now = SystemTime::now();
        for entry in entries.flatten() {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            let ours = name.ends_with(&format!(".{EXTENSION}")) || name.starts_with(".tmp-");
            if !ours {
                continue;
            }
            let old = entry
                .metadata()
                .ok()
                .filter(|m| m.is_file())
                .and_then(|m| m.modified().ok())
                .and_then(|t| now.duration_since(t).ok())
                .is_some_and(|d| d > age);
            if old {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(s: &str) -> Key {
        Key::from_parts(&[("spec", s), ("names", "Arm ArmParams")])
    }

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("dyngen-cache-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn fnv_matches_the_published_vectors() {
        // From the FNV reference (draft-eastlake-fnv): FNV-1a 64 of "" and "a".
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn keys_separate_their_parts() {
        let a = Key::from_parts(&[("x", "1\ny 1\n2")]);
        let b = Key::from_parts(&[("x", "1"), ("y", "2")]);
        assert_ne!(a, b);
        assert_ne!(key("a").file_name(), key("b").file_name());
        assert!(key("a").file_name().ends_with(".dgc"));
    }

    #[test]
    fn the_key_names_versions_and_emitter_settings() {
        let k = Key::for_expansion(&[("spec", "S")]);
        assert!(k
            .text()
            .contains(&format!("symbolica 5\n{SYMBOLICA_VERSION}\n")));
        assert!(k.text().contains(env!("CARGO_PKG_VERSION")));
        assert!(k.text().contains(SOURCE_HASH));
        assert_eq!(SOURCE_HASH.len(), 16);
        // Changing an emitter switch changes the key; the timing switch does not.
        // (Environment changes are process-wide: use names no other test reads.)
        std::env::set_var("DYNGEN_TEST_EMITTER_SWITCH", "x");
        let with = Key::for_expansion(&[("spec", "S")]);
        std::env::remove_var("DYNGEN_TEST_EMITTER_SWITCH");
        assert_ne!(with, k);
        assert!(with.text().contains("DYNGEN_TEST_EMITTER_SWITCH=\"x\""));
        assert!(!NOT_IN_KEY.contains(&"DYNGEN_EMITTER"));
        assert!(NOT_IN_KEY.contains(&"DYNGEN_TIMING"));
    }

    #[test]
    fn the_pinned_symbolica_version_is_the_one_in_the_key() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let manifest = std::fs::read_to_string(root.join("Cargo.toml")).expect("Cargo.toml");
        // The inline table's opening brace as `\u{7b}`: balanced in the source, so brace
        // counters (editors, line tools) do not run past this test.
        let pin = ["symbolica = \u{7b} version = \"=", SYMBOLICA_VERSION, "\""].concat();
        assert!(
            manifest.contains(&pin),
            "the workspace no longer pins symbolica ={SYMBOLICA_VERSION}: update \
             cache::SYMBOLICA_VERSION"
        );
        let lock = std::fs::read_to_string(root.join("Cargo.lock")).expect("Cargo.lock");
        assert!(
            lock.contains(&format!(
                "name = \"symbolica\"\nversion = \"{SYMBOLICA_VERSION}\""
            )),
            "Cargo.lock has another symbolica than {SYMBOLICA_VERSION}"
        );
    }

    #[test]
    fn entries_round_trip() {
        let k = key("arm");
        for body in ["", "pub struct Arm ;", "ä\n\nend\n", &"x".repeat(100_000)] {
            assert_eq!(decode(&encode(&k, body), &k), Ok(body));
        }
    }

    #[test]
    fn every_damaged_entry_is_rejected() {
        let k = key("arm");
        let body = "pub struct Arm ; impl Arm { pub const K : usize = 5 ; }";
        let good = encode(&k, body);
        // Every single flipped bit, anywhere.
        for i in 0..good.len() {
            for bit in 0..8 {
                let mut bad = good.clone();
                bad[i] ^= 1 << bit;
                assert!(
                    decode(&bad, &k).is_err(),
                    "flipping bit {bit} of byte {i} went unnoticed"
                );
            }
        }
        // Every truncation, and trailing bytes.
        for n in 0..good.len() {
            assert!(decode(&good[..n], &k).is_err(), "truncated to {n} bytes");
        }
        let mut long = good.clone();
        long.push(b'x');
        assert!(decode(&long, &k).is_err());
        // Another input's entry (as under a colliding file name).
        assert_eq!(
            decode(&encode(&key("other"), body), &k),
            Err("the entry was made for a different input".to_string())
        );
        // A consistent entry of another format version.
        let other = String::from_utf8(good.clone()).unwrap().replacen(
            &format!("{MAGIC} {FORMAT}"),
            &format!("{MAGIC} {}", FORMAT + 1),
            1,
        );
        assert!(decode(other.as_bytes(), &k).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn the_directory_and_entries_are_private() {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        let dir = scratch("private").join("nested").join("dyngen");
        let cache = Cache::at(&dir).expect("create the cache");
        assert_eq!(std::fs::metadata(&dir).unwrap().mode() & 0o777, 0o700);
        let k = key("arm");
        assert_eq!(cache.load(&k), Lookup::Miss);
        let path = cache.store(&k, "body").expect("store");
        assert_eq!(path, cache.path(&k));
        let meta = std::fs::metadata(&path).unwrap();
        assert_eq!(meta.mode() & 0o777, 0o600);
        assert_eq!(cache.load(&k), Lookup::Hit("body".into()));
        // Overwriting replaces the entry; no temporary file is left behind.
        cache.store(&k, "body 2").expect("store again");
        assert_eq!(cache.load(&k), Lookup::Hit("body 2".into()));
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec![k.file_name()]);

        // An entry others may read is ignored.
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o644)).unwrap();
        assert!(matches!(cache.load(&k), Lookup::Ignored(w) if w.contains("mode 0644")));
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        // So is one that belongs to another user (checked against a uid that is not
        // the file's).
        let other = meta.uid().wrapping_add(1);
        let foreign = Cache {
            dir: dir.clone(),
            uid: Some(other),
        };
        assert!(matches!(foreign.load(&k), Lookup::Ignored(w) if w.contains("belongs to user")));
        assert!(check_private(&meta, Some(other)).is_err());
        assert!(check_private(&meta, Some(meta.uid())).is_ok());
        // A corrupted entry is ignored.
        let mut bytes = std::fs::read(&path).unwrap();
        let n = bytes.len();
        bytes[n - 8] ^= 0x20;
        std::fs::write(&path, &bytes).unwrap();
        assert!(matches!(cache.load(&k), Lookup::Ignored(w) if w.contains("checksum")));
        // A directory in place of the entry is ignored.
        std::fs::remove_file(&path).unwrap();
        std::fs::create_dir(&path).unwrap();
        assert!(matches!(cache.load(&k), Lookup::Ignored(_)));
        std::fs::remove_dir(&path).unwrap();

        // A cache directory others may enter is refused, and so is a file.
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
        let e = Cache::at(&dir).unwrap_err();
        assert!(e.contains("mode 0755"), "{e}");
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
        let file = dir.join("plain-file");
        std::fs::write(&file, "x").unwrap();
        assert!(Cache::at(&file).unwrap_err().contains("not a directory"));
        let _ = std::fs::remove_dir_all(scratch("private"));
    }

    #[test]
    fn old_entries_are_pruned() {
        let dir = scratch("prune");
        let cache = Cache::at(&dir).expect("create the cache");
        let (old, new) = (key("old"), key("new"));
        cache.store(&old, "old").unwrap();
        let stray = dir.join("not-ours.txt");
        std::fs::write(&stray, "keep").unwrap();
        let past = SystemTime::now() - Duration::from_secs((MAX_AGE_DAYS + 1) * 86_400);
        File::options()
            .write(true)
            .open(cache.path(&old))
            .unwrap()
            .set_modified(past)
            .unwrap();
        File::options()
            .write(true)
            .open(&stray)
            .unwrap()
            .set_modified(past)
            .unwrap();
        cache.store(&new, "new").unwrap();
        assert_eq!(cache.load(&old), Lookup::Miss);
        assert_eq!(cache.load(&new), Lookup::Hit("new".into()));
        assert!(stray.exists(), "a file that is not an entry was removed");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_environment_chooses_the_directory_and_can_turn_it_off() {
        // Only this test touches these variables.
        let saved: Vec<_> = ["DYNGEN_CACHE", "DYNGEN_CACHE_DIR"]
            .iter()
            .map(|v| (*v, std::env::var_os(v)))
            .collect();
        let dir = scratch("env");
        std::env::set_var("DYNGEN_CACHE_DIR", &dir);
        std::env::remove_var("DYNGEN_CACHE");
        assert_eq!(default_dir(), Some(dir.clone()));
        let c = Cache::from_env().unwrap().expect("on");
        assert_eq!(c.dir(), dir);
        for off in ["off", "OFF", "0", "false", "no"] {
            std::env::set_var("DYNGEN_CACHE", off);
            assert!(Cache::from_env().unwrap().is_none(), "{off}");
        }
        std::env::set_var("DYNGEN_CACHE", "on");
        assert!(Cache::from_env().unwrap().is_some());
        // A relative directory is not used.
        std::env::set_var("DYNGEN_CACHE_DIR", "relative/dir");
        assert_ne!(default_dir(), Some(PathBuf::from("relative/dir")));
        for (v, val) in saved {
            match val {
                Some(x) => std::env::set_var(v, x),
                None => std::env::remove_var(v),
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
