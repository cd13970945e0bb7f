// The source hash of a crate, shared by the build scripts of `dyngen` and
// `dyngen-macros` (each `include!`s this file; it runs in the crate's directory).

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// FNV-1a (64 bits) over (path, length, contents) of every file under `src`, sorted;
/// tells Cargo to run the build script again when `src` changes.
fn source_hash() -> u64 {
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=build.rs");
    let mut list = Vec::new();
    files(Path::new("src"), &mut list);
    list.sort();
    // FNV-1a, 64 bits, over (path, length, contents) of every file.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |bytes: &[u8]| {
        for b in bytes {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for path in &list {
        let text = std::fs::read(path).unwrap_or_default();
        feed(path.to_string_lossy().as_bytes());
        feed(&(text.len() as u64).to_le_bytes());
        feed(&text);
    }
    h
}
