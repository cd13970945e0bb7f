//! Exposes a hash of this crate's sources as `DYNGEN_SOURCE_HASH`, part of the key of
//! the derivation cache (`dyngen::cache`): a changed engine must never serve code
//! derived by an older one, even when the version number stays the same.

include!("source_hash.rs");

fn main() {
    println!("cargo:rerun-if-changed=source_hash.rs");
    println!("cargo:rustc-env=DYNGEN_SOURCE_HASH={:016x}", source_hash());
}
