//! Exposes a hash of the macro's sources as `DYNGEN_MACRO_SOURCE_HASH`, part of the key
//! of the derivation cache (`dyngen::cache`; dyngen's build script does the same for
//! the engine): changed expansion code must never serve what an older one emitted.

include!("../dyngen/source_hash.rs");

fn main() {
    println!("cargo:rerun-if-changed=../dyngen/source_hash.rs");
    println!(
        "cargo:rustc-env=DYNGEN_MACRO_SOURCE_HASH={:016x}",
        source_hash()
    );
}
