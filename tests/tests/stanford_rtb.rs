//! The Stanford arm against values computed by an outside toolbox: Peter Corke's
//! Robotics Toolbox for Python 1.5.0 (`tests/data/stanford_rtb.json`, written by
//! `tests/data/rtb_stanford.py` with motor inertia, gearing and friction off).

use robots::stanford::{rtb_params, Stanford};
use serde_json::Value;

#[test]
fn matches_the_robotics_toolbox() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/stanford_rtb.json"
    ))
    .expect("fixture");
    let data: Value = serde_json::from_str(&text).expect("json");
    // The fixture's model is the one rtb_params() describes.
    let links = data["links"].as_array().expect("links");
    let p = rtb_params();
    assert_eq!(links.len(), 6);
    let masses = [p.m1, p.m2, p.m3, p.m4, p.m5, p.m6];
    for (l, m) in links.iter().zip(masses) {
        assert_eq!(l["m"].as_f64(), Some(m));
    }
    assert_eq!(links[0]["d"].as_f64(), Some(p.d1));
    assert_eq!(links[1]["d"].as_f64(), Some(p.d2));
    assert_eq!(links[2]["a"].as_f64(), Some(p.l3));
    assert_eq!(links[5]["d"].as_f64(), Some(p.d6));

    // Every state: τ, g, C q̇ and M, through the shared fixture check.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/stanford_rtb.json");
    let w = dyngen_tests::against_fixture::<Stanford, 6, { Stanford::K }>(path, &p);
    assert!(
        w.mass < 1e-9 && w.gravity < 1e-9 && w.coriolis < 1e-9 && w.tau < 1e-9,
        "{w:?}"
    );
}
